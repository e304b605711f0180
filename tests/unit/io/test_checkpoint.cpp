#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <string>

#include "wflab/core/error.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/grid.hpp"

namespace fs = std::filesystem;
using wflab::ConfigError;
using wflab::NumericalError;
using wflab::io::fingerprint_bytes;
using wflab::io::load_checkpoint;
using wflab::io::save_checkpoint;
using wflab::model::FlowState;
using wflab::model::Grid;

namespace {

constexpr int kNx = 8;
constexpr int kNy = 7;
constexpr std::uint64_t kFingerprint = 0x0123456789abcdefULL;
constexpr std::size_t kHeaderBytes = 48;

/// A state whose values are awkward for any text or rounding path: non-representable decimals,
/// -0.0, subnormals, huge and tiny magnitudes.
FlowState make_state() {
  const Grid g(700.0, 600.0, kNx, kNy);
  FlowState s;
  s.nx = kNx;
  s.ny = kNy;
  const auto cells = static_cast<std::size_t>(g.field_size());
  s.u.resize(cells);
  s.v.resize(cells);
  s.p.resize(cells);
  for (std::size_t k = 0; k < cells; ++k) {
    const double d = static_cast<double>(k);
    s.u[k] = 8.0 + 0.1 * d;
    s.v[k] = std::sin(d) / 3.0;
    s.p[k] = -1e-3 * d * d;
  }
  s.v[3] = -0.0;
  s.p[4] = std::numeric_limits<double>::denorm_min();
  s.p[5] = 1e300;
  s.x.resize(g.n());
  for (Eigen::Index k = 0; k < s.x.size(); ++k) s.x[k] = std::cos(static_cast<double>(k)) * 7.1;
  s.time_s = 0.1 + 0.2;  // 0.30000000000000004
  s.step = 3;
  return s;
}

int case_n() { return Grid(700.0, 600.0, kNx, kNy).n(); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void put_u64_le(std::string& bytes, std::size_t at, std::uint64_t v) {
  for (std::size_t b = 0; b < 8; ++b) bytes[at + b] = static_cast<char>((v >> (8 * b)) & 0xFFU);
}

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wflab_test_checkpoint_" + std::string(info->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = dir_ / "state.ckp";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Loading `file_` for the given case fails with a ConfigError whose key is --load-state, whose
  /// value is the file, and whose message names the file and contains every `reason` fragment.
  void expect_refused(std::initializer_list<std::string> reasons, int nx = kNx, int ny = kNy,
                      int n = case_n(), std::uint64_t fingerprint = kFingerprint) const {
    try {
      (void)load_checkpoint(file_, nx, ny, n, fingerprint);
      ADD_FAILURE() << "expected ConfigError";
    } catch (const ConfigError& e) {
      ASSERT_EQ(e.issues().size(), 1U);
      EXPECT_EQ(e.issues()[0].key, "--load-state");
      EXPECT_EQ(e.issues()[0].value, file_.string());
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file_.string()), std::string::npos) << msg;
      for (const auto& r : reasons) EXPECT_NE(msg.find(r), std::string::npos) << msg;
    }
  }

  fs::path dir_;
  fs::path file_;
};

}  // namespace

TEST(Fingerprint, IsFnv1a64) {
  EXPECT_EQ(fingerprint_bytes(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fingerprint_bytes("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fingerprint_bytes("foobar"), 0x85944171f73967e8ULL);
}

TEST_F(Checkpoint, RoundTripIsBitIdentical) {
  const FlowState s = make_state();
  save_checkpoint(file_, s, kFingerprint);
  const FlowState r = load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint);
  EXPECT_EQ(r.nx, s.nx);
  EXPECT_EQ(r.ny, s.ny);
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.v, s.v));
  EXPECT_TRUE(same_bits(r.p, s.p));
  ASSERT_EQ(r.x.size(), s.x.size());
  EXPECT_EQ(std::memcmp(r.x.data(), s.x.data(), static_cast<std::size_t>(s.x.size()) * 8), 0);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.time_s), std::bit_cast<std::uint64_t>(s.time_s));
  EXPECT_EQ(r.step, s.step);
  EXPECT_TRUE(std::signbit(r.v[3]));
}

TEST_F(Checkpoint, RoundTripKeepsTheEarlierSolutionsBitIdentically) {
  FlowState s = make_state();
  s.x_prev = s.x * -0.3;
  s.x_prev[1] = -0.0;
  s.x_prev2 = s.x * 0.7;
  save_checkpoint(file_, s, kFingerprint);
  FlowState r = load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint);
  const auto bytes = static_cast<std::size_t>(s.x.size()) * 8;
  ASSERT_EQ(r.x_prev.size(), s.x.size());
  ASSERT_EQ(r.x_prev2.size(), s.x.size());
  EXPECT_EQ(std::memcmp(r.x_prev.data(), s.x_prev.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(r.x_prev2.data(), s.x_prev2.data(), bytes), 0);
  EXPECT_TRUE(std::signbit(r.x_prev[1]));
  EXPECT_EQ(std::memcmp(r.x.data(), s.x.data(), bytes), 0);
  // With one earlier solution it loads with one, without any without any.
  s.x_prev2.resize(0);
  save_checkpoint(file_, s, kFingerprint);
  r = load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint);
  EXPECT_EQ(std::memcmp(r.x_prev.data(), s.x_prev.data(), bytes), 0);
  EXPECT_EQ(r.x_prev2.size(), 0);
  save_checkpoint(file_, make_state(), kFingerprint);
  r = load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint);
  EXPECT_EQ(r.x_prev.size(), 0);
  EXPECT_EQ(r.x_prev2.size(), 0);
}

TEST_F(Checkpoint, Version1FileStillLoadsWithoutAPreviousSolution) {
  // A version-1 file as 409da61 wrote it: version 1, no length of x_prev, no x_prev.
  FlowState s = make_state();
  s.x_prev = s.x;
  s.x_prev2 = s.x;
  save_checkpoint(file_, s, kFingerprint);
  std::string bytes = read_bytes(file_);
  const std::size_t x_end = kHeaderBytes + 8 * (3 * kNx * kNy + static_cast<std::size_t>(case_n()));
  bytes.resize(x_end);
  bytes[8] = 1;
  std::string sum(8, '\0');
  put_u64_le(sum, 0, fingerprint_bytes(bytes));
  write_bytes(file_, bytes + sum);
  const FlowState r = load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint);
  EXPECT_EQ(r.x_prev.size(), 0);
  EXPECT_EQ(r.x_prev2.size(), 0);
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.p, s.p));
  EXPECT_EQ(std::memcmp(r.x.data(), s.x.data(), static_cast<std::size_t>(s.x.size()) * 8), 0);
  EXPECT_EQ(r.step, s.step);
}

TEST_F(Checkpoint, MoreThanTwoEarlierSolutionsAreRefusedAsCorrupt) {
  FlowState s = make_state();
  s.x_prev = s.x;
  save_checkpoint(file_, s, kFingerprint);
  std::string bytes = read_bytes(file_);
  const std::size_t x_end = kHeaderBytes + 8 * (3 * kNx * kNy + static_cast<std::size_t>(case_n()));
  put_u64_le(bytes, x_end, 3);
  const std::size_t body = bytes.size() - 8;
  put_u64_le(bytes, body, fingerprint_bytes(std::string_view(bytes).substr(0, body)));
  write_bytes(file_, bytes);
  expect_refused({"corrupt", "announces 3 earlier solutions"});
}

TEST_F(Checkpoint, FileHasTheDocumentedLayoutAndNoTemporaryFile) {
  FlowState s = make_state();
  s.x_prev = s.x;
  s.x_prev2 = s.x;
  save_checkpoint(file_, s, kFingerprint);
  const std::string bytes = read_bytes(file_);
  const std::size_t cells = kNx * kNy;
  const auto n = static_cast<std::size_t>(case_n());
  EXPECT_EQ(bytes.size(), kHeaderBytes + 8 * (3 * cells + n) + 8 + 2 * 8 * n + 8);
  EXPECT_EQ(bytes.substr(0, 8), "WFLABCKP");
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x02\x00\x00\x00", 4));  // version 2, little-endian
  std::string len(8, '\0');
  put_u64_le(len, 0, 2);
  EXPECT_EQ(bytes.substr(kHeaderBytes + 8 * (3 * cells + n), 8), len);  // two earlier solutions
  EXPECT_EQ(bytes.substr(12, 4), std::string("\x08\x00\x00\x00", 4));
  EXPECT_EQ(bytes.substr(40, 8), std::string("\xef\xcd\xab\x89\x67\x45\x23\x01", 8));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1U);
}

TEST_F(Checkpoint, SaveReplacesAnOlderCheckpoint) {
  FlowState s = make_state();
  save_checkpoint(file_, s, kFingerprint);
  s.step = 4;
  s.time_s = 4.0;
  save_checkpoint(file_, s, kFingerprint);
  EXPECT_EQ(load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint).step, 4);
}

TEST_F(Checkpoint, MissingFileIsRefused) { expect_refused({"no such checkpoint file"}); }

TEST_F(Checkpoint, FolderIsRefused) {
  fs::create_directory(file_);
  expect_refused({"not a regular file"});
}

TEST_F(Checkpoint, FlippedByteInTheMiddleIsRefusedAsCorrupt) {
  save_checkpoint(file_, make_state(), kFingerprint);
  std::string bytes = read_bytes(file_);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_bytes(file_, bytes);
  expect_refused({"corrupt", "checksum mismatch"});
}

TEST_F(Checkpoint, FlippedChecksumByteIsRefusedAsCorrupt) {
  save_checkpoint(file_, make_state(), kFingerprint);
  std::string bytes = read_bytes(file_);
  bytes.back() = static_cast<char>(bytes.back() ^ 0x01);
  write_bytes(file_, bytes);
  expect_refused({"corrupt", "checksum mismatch"});
}

TEST_F(Checkpoint, TruncatedFileIsRefusedWithExpectedAndActualSize) {
  save_checkpoint(file_, make_state(), kFingerprint);
  const std::string bytes = read_bytes(file_);
  write_bytes(file_, bytes.substr(0, bytes.size() - 100));
  expect_refused({"truncated", std::to_string(bytes.size()) + " bytes",
                  "the file has " + std::to_string(bytes.size() - 100)});
}

TEST_F(Checkpoint, FileCutInsideTheHeaderIsRefusedAsTruncated) {
  save_checkpoint(file_, make_state(), kFingerprint);
  write_bytes(file_, read_bytes(file_).substr(0, 20));
  expect_refused({"truncated", "the file has 20 bytes"});
  write_bytes(file_, "WFLA");
  expect_refused({"truncated", "the file has 4 bytes"});
}

TEST_F(Checkpoint, TrailingBytesAreRefused) {
  save_checkpoint(file_, make_state(), kFingerprint);
  write_bytes(file_, read_bytes(file_) + "extra");
  expect_refused({"trailing bytes"});
}

TEST_F(Checkpoint, WrongMagicIsRefusedAsNotACheckpoint) {
  save_checkpoint(file_, make_state(), kFingerprint);
  std::string bytes = read_bytes(file_);
  bytes.replace(0, 8, "WFLABCKQ");
  write_bytes(file_, bytes);
  expect_refused({"not a wflab checkpoint"});
}

TEST_F(Checkpoint, TextFileIsRefusedAsNotACheckpoint) {
  write_bytes(file_, "t_s,P_total_W\n0,1\n");
  expect_refused({"not a wflab checkpoint"});
  write_bytes(file_, "");
  expect_refused({"not a wflab checkpoint", "0 bytes"});
}

TEST_F(Checkpoint, OtherFormatVersionIsRefused) {
  save_checkpoint(file_, make_state(), kFingerprint);
  std::string bytes = read_bytes(file_);
  bytes[8] = 3;
  write_bytes(file_, bytes);
  expect_refused({"format version 3 is not supported", "reads versions 1 and 2"});
}

TEST_F(Checkpoint, OtherGridIsRefused) {
  save_checkpoint(file_, make_state(), kFingerprint);
  expect_refused({"checkpoint is for a 8x7 grid, the case has 50x25"}, 50, 25, 3239);
}

TEST_F(Checkpoint, OtherLengthOfXIsRefused) {
  save_checkpoint(file_, make_state(), kFingerprint);
  expect_refused({std::to_string(case_n()) + " unknowns", "the case has " +
                  std::to_string(case_n() + 1)}, kNx, kNy, case_n() + 1);
}

TEST_F(Checkpoint, OtherCaseFingerprintIsRefused) {
  save_checkpoint(file_, make_state(), kFingerprint);
  expect_refused({"made for a different case", "0x0123456789abcdef", "0x0000000000000001"}, kNx,
                 kNy, case_n(), 1);
}

TEST_F(Checkpoint, NonFiniteValueIsRefusedEvenWithAValidChecksum) {
  save_checkpoint(file_, make_state(), kFingerprint);
  std::string bytes = read_bytes(file_);
  // v follows u; entry 5 of v is (i=1, J=6).
  const std::size_t at = kHeaderBytes + 8 * (kNx * kNy + 5);
  put_u64_le(bytes, at, std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()));
  const std::size_t body = bytes.size() - 8;
  put_u64_le(bytes, body, fingerprint_bytes(std::string_view(bytes).substr(0, body)));
  write_bytes(file_, bytes);
  expect_refused({"non-finite", "v[i=1][J=6] = nan"});
}

TEST_F(Checkpoint, KeyNamesTheOptionThatGaveTheFile) {
  try {
    (void)load_checkpoint(file_, kNx, kNy, case_n(), kFingerprint, "initial_state.file");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().at(0).key, "initial_state.file");
  }
}

TEST_F(Checkpoint, SaveRefusesANonFiniteState) {
  FlowState s = make_state();
  s.x[2] = std::numeric_limits<double>::infinity();
  try {
    save_checkpoint(file_, s, kFingerprint);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x[2] = inf"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(file_));
}

TEST_F(Checkpoint, SaveIntoMissingFolderIsAnIoError) {
  const fs::path target = dir_ / "missing" / "state.ckp";
  try {
    save_checkpoint(target, make_state(), kFingerprint);
    FAIL() << "expected IoError";
  } catch (const wflab::IoError& e) {
    EXPECT_EQ(e.path(), target.string());
  }
}
