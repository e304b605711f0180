#pragma once
/// @file The explicit list of controllers (STYLE §4): name -> factory. An unknown name is a
/// ConfigError that lists every registered name.
#include <memory>
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/control/settings.hpp"

namespace wflab::control {

/// Every registered controller name, in registry order.
[[nodiscard]] std::vector<std::string> controller_names();

/// Builds the controller `name` from its settings (keys without the "name." prefix).
/// @param key what named the controller, for the message of an unknown name ("--controller" on the CLI)
/// @throws ConfigError for an unknown name (listing all) or bad settings (key, value, allowed).
[[nodiscard]] std::unique_ptr<Controller> make_controller(const std::string& name, Settings settings,
                                                          const std::string& key = "controller");

}  // namespace wflab::control
