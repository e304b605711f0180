#pragma once
/// @file Open-loop turbine inputs over time, as the `fixed` controller applies them. io/ parses
/// schedule files and CLI text into it (io/input_schedule.hpp); controllers never see files.
#include <vector>

#include "wflab/model/turbine_commands.hpp"

namespace wflab::control {

/// Piecewise-constant inputs: row r holds from times_s[r] on (until the next row).
struct InputSchedule {
  std::vector<double> times_s;                   ///< strictly increasing [s]
  std::vector<model::TurbineCommands> commands;  ///< yaw in rad
  /// The commands that hold at time t_s (the last row with times_s <= t_s; the first row before it).
  /// @pre !times_s.empty()
  [[nodiscard]] const model::TurbineCommands& at(double t_s) const;
};

}  // namespace wflab::control
