#pragma once
/// @file Controller settings from YAML and `--set key=value` (STYLE §5: YAML stops in io/).
#include <string>
#include <vector>

#include "wflab/control/settings.hpp"

namespace wflab::io {

/// Reads a controller config file: a YAML map of the controller's keys, either at the top level
/// or under the controller's name (`sfo: {step_yaw_deg: 30}`); nested maps become dotted keys,
/// lists become comma-separated text. Keys are checked by the controller (unknown = error).
/// @throws ConfigError naming the file if it is missing, does not parse or is not a map.
[[nodiscard]] control::Settings load_controller_settings(const std::string& path, const std::string& controller);

/// Applies `--set key=value` overrides (a leading "<controller>." is optional).
/// @throws ConfigError naming the override if it has no '='.
void apply_overrides(control::Settings& settings, const std::vector<std::string>& overrides,
                     const std::string& controller);

}  // namespace wflab::io
