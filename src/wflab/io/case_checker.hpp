#pragma once
/// @file The rules on a case's typed values (internal to io/): ranges, the grid and the farm's
/// geometry, the solver's choices. check_case() runs them on any CaseConfig; the YAML reader
/// (case_reader.hpp) runs them with what it learnt of the file, so messages quote the user's
/// spelling and skip keys already reported.
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/case_schema.hpp"

namespace wflab::io::detail {

// What the YAML reader learnt besides the values: each scalar's text as written (so messages
// quote the user's spelling), and the keys whose value could not be used (missing, wrong type,
// duplicate). The value checks skip those: the problem is reported already, and the default
// standing in for it must not be judged.
struct Provenance {
  std::map<std::string, std::string> written;
  std::set<std::string> unusable;
};

/// Every problem of the values of `c` (none: an empty list). `prov`: what the YAML reader learnt
/// of the file (nullptr for a case built in code).
[[nodiscard]] std::vector<ConfigIssue> check_case_values(const CaseConfig& c, const Provenance* prov);

/// The value of any row of the schema as the YAML writer spells it.
[[nodiscard]] std::string value_text(const CaseConfig& c, const FieldSpec& f);

/// "farm.turbines[t]": the key path of turbine t (counted from 0).
[[nodiscard]] std::string turbine_path(std::size_t t);

}  // namespace wflab::io::detail
