#include "wflab/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>
#include <streambuf>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"

namespace wflab {

namespace {

constexpr std::size_t kBufferBytes = 64 * 1024;
constexpr unsigned kMaxNameAttempts = 1000;

// Built by appending: GCC 12 gives a false -Wrestrict for "literal" + std::string&& (PR 105329).
std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q += p.string();
  q += '\'';
  return q;
}

[[noreturn]] void fail(const std::filesystem::path& target, const std::string& what, int err,
                       const std::string& hint = "") {
  std::string allowed = "cannot be written: " + what + ": " + std::system_category().message(err);
  if (!hint.empty()) allowed += " (" + hint + ")";
  throw IoError(target.string(), std::move(allowed));
}

/// Output buffered here and written with write(2), so that errors (ENOSPC, EIO) keep their
/// errno for the message instead of disappearing into an fstream's badbit.
class FdStreambuf final : public std::streambuf {
 public:
  explicit FdStreambuf(int fd) : fd_(fd), buffer_(kBufferBytes) { reset_put_area(); }
  /// errno of the first failed write, 0 if none.
  [[nodiscard]] int error() const noexcept { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }

  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n > epptr() - pptr()) {
      if (!flush_buffer()) return 0;
      // Large blocks bypass the buffer instead of being copied through it.
      if (n >= static_cast<std::streamsize>(buffer_.size())) return write_all(s, n) ? n : 0;
    }
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }

  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  void reset_put_area() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

  bool flush_buffer() {
    const std::streamsize n = pptr() - pbase();
    if (n > 0 && !write_all(pbase(), n)) return false;
    reset_put_area();
    return true;
  }

  bool write_all(const char* s, std::streamsize n) {
    // After one failure nothing more is written: the file would have a hole in the middle.
    if (error_ != 0) return false;
    while (n > 0) {
      const ssize_t w = ::write(fd_, s, static_cast<std::size_t>(n));
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      s += w;
      n -= w;
    }
    return true;
  }

  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

/// Makes the rename durable across a power loss. Best effort: when this fails the new content
/// is already complete under its name, so there is nothing a caller could do about it.
void fsync_directory(const std::filesystem::path& dir) noexcept {
  const std::string d = dir.empty() ? std::string(".") : dir.string();
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  (void)::close(fd);
}

}  // namespace

struct AtomicFileWriter::Impl {
  Impl(std::filesystem::path target_path, std::filesystem::path temp_path, int file)
      : target(std::move(target_path)), temp(std::move(temp_path)), fd(file), buf(file), os(&buf) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (open) discard();
  }

  /// Closes and removes the temporary file; the target is never touched.
  void discard() noexcept {
    if (fd >= 0) (void)::close(fd);
    fd = -1;
    (void)::unlink(temp.c_str());
    open = false;
  }

  std::filesystem::path target;
  std::filesystem::path temp;
  int fd;
  FdStreambuf buf;
  std::ostream os;
  bool open = true;
};

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& path) {
  if (!path.has_filename()) {
    throw ConfigError("output file", path.string(), "a file name (it ends in a folder separator)");
  }
  const std::filesystem::path dir = path.parent_path();
  std::string stem(1, '.');
  stem += path.filename().string();
  stem += ".tmp.";
  stem += std::to_string(::getpid());
  stem += '.';
  unsigned k = 0;
  while (k < kMaxNameAttempts) {
    const std::filesystem::path temp = dir / (stem + std::to_string(k));
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      impl_ = std::make_unique<Impl>(path, temp, fd);
      return;
    }
    if (errno == EINTR) continue;
    if (errno != EEXIST) {
      fail(path, "cannot create the temporary file " + quoted(temp), errno,
           "the folder must exist and be writable");
    }
    ++k;
  }
  fail(path, "no free temporary file name " + quoted(dir / (stem + "<k>")), EEXIST,
       "remove stale temporary files from the folder");
}

AtomicFileWriter::~AtomicFileWriter() = default;
AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&&) noexcept = default;
AtomicFileWriter& AtomicFileWriter::operator=(AtomicFileWriter&&) noexcept = default;

std::ostream& AtomicFileWriter::stream() {
  WFLAB_DEMAND(impl_ && impl_->open);
  return impl_->os;
}

const std::filesystem::path& AtomicFileWriter::path() const {
  WFLAB_DEMAND(impl_);
  return impl_->target;
}

void AtomicFileWriter::commit(Durability durability) {
  WFLAB_DEMAND(impl_ && impl_->open);
  Impl& w = *impl_;
  w.os.flush();
  if (!w.os || w.buf.error() != 0) {
    const int err = w.buf.error() != 0 ? w.buf.error() : EIO;
    w.discard();
    fail(w.target, "writing the temporary file " + quoted(w.temp) + " failed", err);
  }
  if (durability == Durability::power_loss && ::fsync(w.fd) != 0) {
    const int err = errno;
    w.discard();
    fail(w.target, "fsync of the temporary file " + quoted(w.temp) + " failed", err);
  }
  const int fd = std::exchange(w.fd, -1);
  if (::close(fd) != 0) {
    const int err = errno;
    w.discard();
    fail(w.target, "closing the temporary file " + quoted(w.temp) + " failed", err);
  }
  if (::rename(w.temp.c_str(), w.target.c_str()) != 0) {
    const int err = errno;
    w.discard();
    fail(w.target, "renaming the temporary file " + quoted(w.temp) + " over it failed", err);
  }
  w.open = false;
  if (durability == Durability::power_loss) fsync_directory(w.target.parent_path());
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents, Durability durability) {
  AtomicFileWriter writer(path);
  writer.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  writer.commit(durability);
}

}  // namespace wflab
