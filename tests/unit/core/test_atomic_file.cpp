#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "wflab/core/atomic_file.hpp"
#include "wflab/core/error.hpp"

namespace fs = std::filesystem;
using wflab::AtomicFileWriter;
using wflab::ConfigError;
using wflab::IoError;
using wflab::write_file_atomically;

namespace {

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wflab_test_atomic_file_" + std::string(info->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Names of everything in the folder, so a leftover temporary file shows up.
  [[nodiscard]] std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    return names;
  }

  fs::path dir_;
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_F(AtomicFile, WritesContentAndLeavesNoTemporaryFile) {
  const fs::path target = dir_ / "out.csv";
  write_file_atomically(target, "a,b\n1,2\n");
  EXPECT_EQ(read(target), "a,b\n1,2\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, ReplacesExistingContent) {
  const fs::path target = dir_ / "out.txt";
  write_file_atomically(target, "old content that is longer than the new one");
  write_file_atomically(target, "new");
  EXPECT_EQ(read(target), "new");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFile, WithoutTheFsyncsItStillReplacesTheContentWhole) {
  // Durability::process_kill (a sweep's results while it runs) skips only the fsyncs: the same
  // temporary file and rename, so the target holds the old or the new content, never a mix.
  const fs::path target = dir_ / "results.json";
  write_file_atomically(target, "old content that is longer than the new one");
  write_file_atomically(target, "new", wflab::Durability::process_kill);
  EXPECT_EQ(read(target), "new");
  AtomicFileWriter w(target);
  w.stream() << "streamed";
  w.commit(wflab::Durability::process_kill);
  EXPECT_EQ(read(target), "streamed");
  EXPECT_EQ(entries(), std::vector<std::string>{"results.json"});
}

TEST_F(AtomicFile, WritesBinaryAndEmptyContent) {
  const std::string binary("a\0b\r\n\xff", 6);
  write_file_atomically(dir_ / "bin", binary);
  EXPECT_EQ(read(dir_ / "bin"), binary);
  write_file_atomically(dir_ / "empty", "");
  EXPECT_TRUE(fs::exists(dir_ / "empty"));
  EXPECT_EQ(fs::file_size(dir_ / "empty"), 0U);
}

TEST_F(AtomicFile, MissingFolderIsAnIoErrorNamingPathAndOsError) {
  const fs::path target = dir_ / "no_such_folder" / "out.csv";
  try {
    write_file_atomically(target, "x");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), target.string());
    const std::string msg = e.what();
    EXPECT_NE(msg.find(target.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, FolderThatIsAFileIsAnIoError) {
  write_file_atomically(dir_ / "plain", "x");
  const fs::path target = dir_ / "plain" / "out.csv";
  try {
    write_file_atomically(target, "x");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(target.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"plain"});
}

TEST_F(AtomicFile, TargetThatIsAFolderIsAnIoErrorAndRemovesTheTemporaryFile) {
  fs::create_directory(dir_ / "sub");
  try {
    write_file_atomically(dir_ / "sub", "x");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find((dir_ / "sub").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("renaming"), std::string::npos) << msg;
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"sub"});
  EXPECT_TRUE(fs::is_empty(dir_ / "sub"));
}

TEST_F(AtomicFile, PathEndingInSeparatorIsConfigError) {
  EXPECT_THROW(write_file_atomically(dir_.string() + "/", "x"), ConfigError);
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, WriterCommitsStreamedContentLargerThanItsBuffer) {
  const fs::path target = dir_ / "big.txt";
  std::ostringstream expected;
  {
    AtomicFileWriter w(target);
    for (int k = 0; k < 100000; ++k) {
      w.stream() << k << '\n';
      expected << k << '\n';
    }
    const std::string block(200000, 'z');  // bigger than the buffer: bypasses it
    w.stream() << block;
    expected << block;
    EXPECT_FALSE(fs::exists(target)) << "visible before commit";
    w.commit();
  }
  EXPECT_EQ(read(target), expected.str());
  EXPECT_EQ(entries(), std::vector<std::string>{"big.txt"});
}

TEST_F(AtomicFile, WriterDestroyedWithoutCommitLeavesNoTargetAndNoTemporaryFile) {
  const fs::path target = dir_ / "out.csv";
  {
    AtomicFileWriter w(target);
    w.stream() << "half a file";
    EXPECT_EQ(entries().size(), 1U) << "the temporary file exists while writing";
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, WriterDestroyedWithoutCommitKeepsTheOldContent) {
  const fs::path target = dir_ / "out.csv";
  write_file_atomically(target, "old");
  {
    AtomicFileWriter w(target);
    w.stream() << "new but abandoned";
  }
  EXPECT_EQ(read(target), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, ConcurrentWritersUseDistinctTemporaryFiles) {
  const fs::path target = dir_ / "out.csv";
  AtomicFileWriter a(target);
  AtomicFileWriter b(target);
  a.stream() << "from a";
  b.stream() << "from b";
  EXPECT_EQ(entries().size(), 2U);
  a.commit();
  b.commit();
  EXPECT_EQ(read(target), "from b");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, MovedWriterCommitsOnce) {
  const fs::path target = dir_ / "out.csv";
  AtomicFileWriter a(target);
  a.stream() << "moved";
  AtomicFileWriter b(std::move(a));
  b.commit();
  EXPECT_EQ(read(target), "moved");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"});
}
