#include "wflab/io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <system_error>

#include "wflab/core/assert.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/core/error.hpp"

namespace wflab::io {

namespace {

constexpr std::array<char, 8> kMagic = {'W', 'F', 'L', 'A', 'B', 'C', 'K', 'P'};
constexpr std::size_t kVersionOffset = 8;
constexpr std::size_t kHeaderBytes = 48;
constexpr std::size_t kChecksumBytes = 8;
// Largest number of doubles a header may announce: keeps the size arithmetic below from
// overflowing on a corrupt header (and is far beyond any grid that fits in memory).
constexpr std::uint64_t kMaxDoubles = std::uint64_t{1} << 40;

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kFnvPrime;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// ---- little-endian encoding, independent of the host byte order ----

void put_u64(std::string& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFFU));
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFFU));
}
void put_f64(std::string& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }
void put_f64s(std::string& out, std::span<const double> values) {
  for (const double v : values) put_f64(out, v);
}

std::uint64_t get_u64(std::string_view in, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t b = 0; b < 8; ++b) {
    v |= std::uint64_t{static_cast<unsigned char>(in[at + b])} << (8 * b);
  }
  return v;
}
std::uint32_t get_u32(std::string_view in, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t b = 0; b < 4; ++b) {
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[at + b])) << (8 * b);
  }
  return v;
}
double get_f64(std::string_view in, std::size_t at) {
  return std::bit_cast<double>(get_u64(in, at));
}

/// Where the first non-finite value of a field array is, as "u[i=3][J=2] = nan", if any.
std::optional<std::string> first_non_finite_field(const char* name, const std::vector<double>& f,
                                                  int ny) {
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!std::isfinite(f[k])) {
      const auto ny_u = static_cast<std::size_t>(ny);
      return std::string(name) + "[i=" + std::to_string(k / ny_u + 1) +
             "][J=" + std::to_string(k % ny_u + 1) + "] = " + number(f[k]);
    }
  }
  return std::nullopt;
}

std::optional<std::string> first_non_finite(const model::FlowState& s) {
  if (!std::isfinite(s.time_s)) return "time_s = " + number(s.time_s);
  if (auto w = first_non_finite_field("u", s.u, s.ny)) return w;
  if (auto w = first_non_finite_field("v", s.v, s.ny)) return w;
  if (auto w = first_non_finite_field("p", s.p, s.ny)) return w;
  for (Eigen::Index k = 0; k < s.x.size(); ++k) {
    if (!std::isfinite(s.x[k])) return "x[" + std::to_string(k) + "] = " + number(s.x[k]);
  }
  for (Eigen::Index k = 0; k < s.x_prev.size(); ++k) {
    if (!std::isfinite(s.x_prev[k])) return "x_prev[" + std::to_string(k) + "] = " + number(s.x_prev[k]);
  }
  for (Eigen::Index k = 0; k < s.x_prev2.size(); ++k) {
    if (!std::isfinite(s.x_prev2[k])) return "x_prev2[" + std::to_string(k) + "] = " + number(s.x_prev2[k]);
  }
  return std::nullopt;
}

/// The whole file, or a ConfigError saying why it cannot be read.
std::string read_whole_file(const std::filesystem::path& path, std::string_view key) {
  const auto refuse = [&](const std::string& why) {
    return ConfigError(std::string(key), path.string(), why);
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw refuse("no such checkpoint file");
    throw refuse("cannot open the checkpoint file: " + std::system_category().message(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    (void)::close(fd);
    throw refuse("is not a regular file (expected a checkpoint file)");
  }
  std::string data(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t r = ::read(fd, data.data() + got, data.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int err = errno;
      (void)::close(fd);
      throw refuse("reading the checkpoint file failed: " + std::system_category().message(err));
    }
    if (r == 0) break;  // shrank while reading: the size check below reports it
    got += static_cast<std::size_t>(r);
  }
  (void)::close(fd);
  data.resize(got);
  return data;
}

}  // namespace

std::uint64_t fingerprint_bytes(std::string_view bytes) noexcept { return fnv1a(bytes); }

void save_checkpoint(const std::filesystem::path& path, const model::FlowState& state,
                     std::uint64_t case_fingerprint) {
  WFLAB_DEMAND(state.nx > 0 && state.ny > 0);
  const auto cells = static_cast<std::size_t>(state.nx) * static_cast<std::size_t>(state.ny);
  WFLAB_DEMAND(state.u.size() == cells && state.v.size() == cells && state.p.size() == cells);
  WFLAB_DEMAND(state.x.size() <= std::numeric_limits<std::uint32_t>::max());
  if (auto where = first_non_finite(state)) {
    throw NumericalError(state.step, state.time_s, "checkpoint save",
                         "the state holds a non-finite value (" + *where + "); not saved to '" +
                             path.string() + "'");
  }

  // The earlier solutions the state knows, of the length of x: none, x_prev, or x_prev and x_prev2.
  const Eigen::Index len = state.x.size();
  const std::size_t earlier = len == 0 || state.x_prev.size() != len ? 0 : state.x_prev2.size() == len ? 2 : 1;
  const auto n = static_cast<std::size_t>(len);
  std::string out;
  out.reserve(kHeaderBytes + 8 * (3 * cells + n) + 8 + 8 * earlier * n + kChecksumBytes);
  out.append(kMagic.data(), kMagic.size());
  put_u32(out, kCheckpointFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(state.nx));
  put_u32(out, static_cast<std::uint32_t>(state.ny));
  put_u32(out, static_cast<std::uint32_t>(state.x.size()));
  put_f64(out, state.time_s);
  put_u64(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(state.step)));
  put_u64(out, case_fingerprint);
  WFLAB_DEMAND(out.size() == kHeaderBytes);
  put_f64s(out, state.u);
  put_f64s(out, state.v);
  put_f64s(out, state.p);
  put_f64s(out, std::span<const double>(state.x.data(), static_cast<std::size_t>(state.x.size())));
  put_u64(out, earlier);
  if (earlier >= 1) put_f64s(out, std::span<const double>(state.x_prev.data(), n));
  if (earlier >= 2) put_f64s(out, std::span<const double>(state.x_prev2.data(), n));
  put_u64(out, fnv1a(out));
  write_file_atomically(path, out);
}

model::FlowState load_checkpoint(const std::filesystem::path& path, int expected_nx,
                                 int expected_ny, int expected_n,
                                 std::uint64_t expected_fingerprint, std::string_view key) {
  const auto refuse = [&](const std::string& why) {
    return ConfigError(std::string(key), path.string(), why);
  };
  const std::string data = read_whole_file(path, key);
  const std::string_view in(data);

  // Structure first (magic, version, size), then integrity (checksum), then meaning (grid,
  // case, values): a corrupt header must be reported as corrupt, not as "another grid".
  const std::string_view magic(kMagic.data(), kMagic.size());
  if (in.size() < magic.size()) {
    if (magic.starts_with(in) && !in.empty()) {
      throw refuse("truncated checkpoint: the file has " + std::to_string(in.size()) +
                   " bytes, a checkpoint has at least " +
                   std::to_string(kHeaderBytes + kChecksumBytes));
    }
    throw refuse("not a wflab checkpoint (the file has " + std::to_string(in.size()) +
                 " bytes and does not start with \"WFLABCKP\")");
  }
  if (!in.starts_with(magic)) {
    throw refuse("not a wflab checkpoint (the file does not start with \"WFLABCKP\")");
  }
  if (in.size() < kVersionOffset + 4) {
    throw refuse("truncated checkpoint: the file has " + std::to_string(in.size()) +
                 " bytes, a checkpoint has at least " +
                 std::to_string(kHeaderBytes + kChecksumBytes));
  }
  const std::uint32_t version = get_u32(in, kVersionOffset);
  if (version != kCheckpointFormatVersion && version != 1) {
    throw refuse("checkpoint format version " + std::to_string(version) +
                 " is not supported (this wflab reads versions 1 and " +
                 std::to_string(kCheckpointFormatVersion) + ")");
  }
  if (in.size() < kHeaderBytes + kChecksumBytes) {
    throw refuse("truncated checkpoint: the file has " + std::to_string(in.size()) +
                 " bytes, less than the " + std::to_string(kHeaderBytes + kChecksumBytes) +
                 " bytes of header and checksum");
  }
  const std::uint32_t nx = get_u32(in, 12);
  const std::uint32_t ny = get_u32(in, 16);
  const std::uint32_t n = get_u32(in, 20);
  const std::uint64_t cells = std::uint64_t{nx} * ny;
  if (nx == 0 || ny == 0 || cells > kMaxDoubles ||
      nx > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      ny > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      n > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
    throw refuse("corrupt checkpoint: impossible grid " + std::to_string(nx) + "x" +
                 std::to_string(ny) + " with n = " + std::to_string(n) + " in the header");
  }
  // Version 2: after x the number of earlier solutions (0, 1 or 2), then x_prev and x_prev2.
  std::uint64_t earlier = 0;
  const std::uint64_t x_end = kHeaderBytes + 8 * (3 * cells + n);
  if (version >= 2) {
    if (in.size() < x_end + 8 + kChecksumBytes) {
      throw refuse("truncated checkpoint: a version-2 checkpoint of a " + std::to_string(nx) + "x" +
                   std::to_string(ny) + " grid with n = " + std::to_string(n) + " has at least " +
                   std::to_string(x_end + 8 + kChecksumBytes) + " bytes, the file has " +
                   std::to_string(in.size()) + " bytes");
    }
    earlier = get_u64(in, static_cast<std::size_t>(x_end));
    if (earlier > 2) {
      throw refuse("corrupt checkpoint: it announces " + std::to_string(earlier) +
                   " earlier solutions, at most 2 are stored");
    }
  }
  const std::uint64_t expected_size =
      x_end + (version >= 2 ? 8 + 8 * earlier * n : 0) + kChecksumBytes;
  if (in.size() != expected_size) {
    const std::string sizes = "a checkpoint of a " + std::to_string(nx) + "x" +
                              std::to_string(ny) + " grid with n = " + std::to_string(n) +
                              " has " + std::to_string(expected_size) + " bytes, the file has " +
                              std::to_string(in.size()) + " bytes";
    if (in.size() < expected_size) throw refuse("truncated checkpoint: " + sizes);
    throw refuse("corrupt checkpoint (trailing bytes): " + sizes);
  }
  const std::size_t body = in.size() - kChecksumBytes;
  const std::uint64_t stored = get_u64(in, body);
  const std::uint64_t computed = fnv1a(in.substr(0, body));
  if (stored != computed) {
    throw refuse("corrupt checkpoint: checksum mismatch (stored " + hex(stored) +
                 ", computed " + hex(computed) + ")");
  }

  if (static_cast<int>(nx) != expected_nx || static_cast<int>(ny) != expected_ny) {
    throw refuse("checkpoint is for a " + std::to_string(nx) + "x" + std::to_string(ny) +
                 " grid, the case has " + std::to_string(expected_nx) + "x" +
                 std::to_string(expected_ny));
  }
  if (static_cast<int>(n) != expected_n) {
    throw refuse("checkpoint has " + std::to_string(n) + " unknowns in X, the case has " +
                 std::to_string(expected_n));
  }
  const std::uint64_t fingerprint = get_u64(in, 40);
  if (fingerprint != expected_fingerprint) {
    throw refuse("checkpoint was made for a different case (case fingerprint " +
                 hex(fingerprint) + ", this case has " + hex(expected_fingerprint) +
                 "): the physics parameters, grid or turbine layout differ");
  }

  model::FlowState s;
  s.nx = static_cast<int>(nx);
  s.ny = static_cast<int>(ny);
  s.time_s = get_f64(in, 24);
  s.step = static_cast<long>(static_cast<std::int64_t>(get_u64(in, 32)));
  std::size_t at = kHeaderBytes;
  const auto read_doubles = [&](std::size_t count, double* dst) {
    for (std::size_t k = 0; k < count; ++k, at += 8) dst[k] = get_f64(in, at);
  };
  const auto cells_z = static_cast<std::size_t>(cells);
  s.u.resize(cells_z);
  s.v.resize(cells_z);
  s.p.resize(cells_z);
  s.x.resize(static_cast<Eigen::Index>(n));
  read_doubles(cells_z, s.u.data());
  read_doubles(cells_z, s.v.data());
  read_doubles(cells_z, s.p.data());
  read_doubles(n, s.x.data());
  if (version >= 2) {
    at += 8;  // the number of earlier solutions, read above
    if (earlier >= 1) {
      s.x_prev.resize(static_cast<Eigen::Index>(n));
      read_doubles(n, s.x_prev.data());
    }
    if (earlier >= 2) {
      s.x_prev2.resize(static_cast<Eigen::Index>(n));
      read_doubles(n, s.x_prev2.data());
    }
  }
  WFLAB_DEMAND(at == body);

  if (auto where = first_non_finite(s)) {
    throw refuse("checkpoint holds a non-finite value: " + *where);
  }
  if (s.step < 0) throw refuse("checkpoint has a negative step count " + std::to_string(s.step));
  return s;
}

}  // namespace wflab::io
