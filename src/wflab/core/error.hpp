#pragma once
/// @file Error types of wflab (STYLE §6): the library throws, only apps/ maps to exit codes.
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

}  // namespace wflab
