#pragma once
/// @file Controller settings: a flat key -> text map filled by io/ from a YAML file and
/// `--set key=value` overrides (STYLE §5: nothing below io/ sees YAML). A controller reads its
/// typed fields from it; unknown keys, wrong types and out-of-range values are ConfigErrors
/// naming "controller.<key>", the value and what is allowed, all collected before throwing.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"

namespace wflab::control {

class Settings {
 public:
  Settings() = default;
  /// @param prefix the key path shown in messages, e.g. "sfo"
  explicit Settings(std::string prefix) : prefix_(std::move(prefix)) {}

  /// Sets (or overrides) a key; later calls win. Lists are comma-separated text.
  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  [[nodiscard]] bool has(const std::string& key) const { return values_.count(key) > 0; }
  [[nodiscard]] const std::map<std::string, std::string>& values() const { return values_; }

  /// Typed readers: return the value or the default; a malformed value is recorded as an issue.
  std::string get_string(const std::string& key, const std::string& fallback);
  double get_double(const std::string& key, double fallback);
  long get_int(const std::string& key, long fallback);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed);
  std::vector<double> get_double_list(const std::string& key, const std::vector<double>& fallback);

  /// Records a range problem found by the controller (key, value, allowed).
  void add_issue(const std::string& key, const std::string& value, const std::string& allowed);
  [[nodiscard]] std::string key_path(const std::string& key) const;

  /// Throws one ConfigError with every issue and every key that no reader asked for
  /// (with "did you mean"). Call at the end of a controller's configuration.
  void finish();

 private:
  std::string prefix_;
  std::map<std::string, std::string> values_;
  std::set<std::string> read_;
  std::vector<ConfigIssue> issues_;
};

}  // namespace wflab::control
