#include "wflab/core/error.hpp"

#include <sstream>

namespace wflab {

std::string ConfigIssue::to_string() const {
  std::ostringstream os;
  os << key;
  if (!value.empty()) os << " = " << value;
  os << ": " << allowed;
  return os.str();
}

namespace {
std::string join_issues(const std::vector<ConfigIssue>& issues) {
  std::ostringstream os;
  if (issues.size() == 1) {
    os << issues.front().to_string();
  } else {
    os << issues.size() << " problems:";
    for (const auto& i : issues) os << "\n  - " << i.to_string();
  }
  return os.str();
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

ConfigError::ConfigError(std::string key, std::string value, std::string allowed)
    : ConfigError(std::vector<ConfigIssue>{{std::move(key), std::move(value), std::move(allowed)}}) {}

namespace {
std::string numerical_message(long step, double time_s, const std::string& where,
                              const std::string& detail) {
  std::ostringstream os;
  os << "numerical failure at step " << step << " (t = " << time_s << " s) in " << where << ": "
     << detail;
  return os.str();
}
}  // namespace

IoError::IoError(std::string path, std::string reason, Operation op)
    : std::runtime_error((op == Operation::write ? "cannot write '" : "cannot read back '") + path + "': " + reason),
      path_(std::move(path)),
      reason_(std::move(reason)),
      op_(op) {}

NumericalError::NumericalError(long step, double time_s, std::string where, std::string detail)
    : std::runtime_error(numerical_message(step, time_s, where, detail)),
      step_(step),
      time_s_(time_s),
      where_(std::move(where)),
      detail_(std::move(detail)) {}

}  // namespace wflab
