#pragma once
/// @file The strict YAML reader of case and scenario files (internal to io/): every key known
/// (unknown ones with a "did you mean"), every value of the right kind, each problem with its key
/// path and the text as written. The values' own rules are case_checker.hpp's.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/io/case_checker.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/scenario.hpp"

namespace wflab::io::detail {

/// A case file's tree as read: the values (defaults where a key is missing or unusable), the
/// problems found, and what the reader learnt for the value checks.
struct CaseRead {
  CaseConfig config;
  std::vector<ConfigIssue> issues;
  Provenance provenance;
};
/// Reads the tree of a case file (after resolve_layout); `source` names the file in messages and
/// gives the default name. @throws YAML::Exception if yaml-cpp fails on the tree
[[nodiscard]] CaseRead read_case_tree(const YAML::Node& root, const std::string& source);

/// A scenario file's tree as read (io/scenario.hpp): its inflow section is a case file's schedule.
struct ScenarioRead {
  Scenario scenario;
  std::vector<ConfigIssue> issues;
};
[[nodiscard]] ScenarioRead read_scenario_tree(const YAML::Node& root, const std::string& source);

/// A node as the user wrote it, for messages (a mapping or list in flow style, cut at 60 characters).
[[nodiscard]] std::string as_written(const YAML::Node& n);
/// "a list", "a mapping", "nothing", "a string" or "a scalar".
[[nodiscard]] std::string kind_of(const YAML::Node& n);

}  // namespace wflab::io::detail
