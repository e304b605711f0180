#pragma once
/// Test support: the issues a case text is refused with, and a lookup by key (and value).
#include <optional>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"

namespace wflab::test_support {

/// Every issue parse_case_yaml reports for `text` (empty if it is accepted).
inline std::vector<ConfigIssue> case_issues(const std::string& text) {
  try {
    (void)io::parse_case_yaml(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

/// True if an issue has this key (and, if given, this value as written).
inline bool has_issue(const std::vector<ConfigIssue>& issues, const std::string& key,
                      const std::optional<std::string>& value = std::nullopt) {
  for (const auto& i : issues)
    if (i.key == key && (!value || i.value == *value)) return true;
  return false;
}

}  // namespace wflab::test_support
