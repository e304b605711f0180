#pragma once
/// @file Error types of wflab (STYLE §6): the library throws, only apps/ maps to exit codes:
/// ConfigError 2 (bad input), NumericalError 3, IoError 4 (an output cannot be written), anything
/// else 5 (an internal error).
#include <stdexcept>
#include <string>
#include <vector>

namespace wflab {

/// One problem with user input: where (key path), what was given, what is allowed.
struct ConfigIssue {
  std::string key;      ///< key path, e.g. "farm.turbines[4].x_m" or "--duration"
  std::string value;    ///< the offending value as the user wrote it ("" if missing)
  std::string allowed;  ///< what would have been accepted
  /// "key = value: allowed" as one line.
  [[nodiscard]] std::string to_string() const;
};

/// Bad user input (config file, CLI flag, input file). CLI exit code 2.
/// Carries every problem found, so a user can fix them all at once.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  ConfigError(std::string key, std::string value, std::string allowed);
  [[nodiscard]] const std::vector<ConfigIssue>& issues() const noexcept { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

/// Numerical failure (NaN/Inf, singular factorization, divergence). CLI exit code 3.
class NumericalError : public std::runtime_error {
 public:
  /// @param step 1-based step count at which it happened, @param time_s simulated time,
  /// @param where the component ("linear solve", "rotor velocity of turbine 3", ...).
  NumericalError(long step, double time_s, std::string where, std::string detail);
  [[nodiscard]] long step() const noexcept { return step_; }
  [[nodiscard]] double time_s() const noexcept { return time_s_; }
  [[nodiscard]] const std::string& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }

 private:
  long step_;
  double time_s_;
  std::string where_;
  std::string detail_;
};

/// An output that cannot be written (a folder that cannot be created, a full disk, no
/// permission), or one wflab wrote that cannot be read back (damaged after it was written: a
/// malformed summary.json, an empty CSV cell). CLI exit code 4. Bad *input* files (missing,
/// unreadable, malformed) are ConfigErrors.
class IoError : public std::runtime_error {
 public:
  /// What failed on the path.
  enum class Operation { write, read_back };
  /// @param path the file or folder, @param reason what failed and the system's message.
  IoError(std::string path, std::string reason, Operation op = Operation::write);
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  [[nodiscard]] Operation operation() const noexcept { return op_; }

 private:
  std::string path_;
  std::string reason_;
  Operation op_;
};

}  // namespace wflab
