#pragma once
/// @file The resolved case configuration as JSON, for run summaries (STYLE §5: the resolved
/// configuration is written next to every result). Kept apart from case_config.hpp so that only
/// users of JSON include nlohmann/json.
#include <nlohmann/json.hpp>

#include "wflab/io/case_config.hpp"

namespace wflab::io {

/// The configuration with every default filled in, in the same layout and key names as the YAML
/// case file: {"name", "domain": {"length_x_m", ...}, ..., "farm": {"turbines": [{"x_m", "y_m"}]}}.
/// Keys inside an object come out sorted (nlohmann::json); a non-finite real (only possible in a
/// config that fails check_case) becomes null. Since JSON is YAML,
/// parse_case_yaml(case_to_json(c).dump(), ...) reads a valid config back to c.
[[nodiscard]] nlohmann::json case_to_json(const CaseConfig& config);

}  // namespace wflab::io
