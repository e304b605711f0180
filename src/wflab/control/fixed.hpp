#pragma once
/// @file Open-loop inputs as a controller: constants or a schedule (the inputs of `wflab run`).
#include <optional>
#include <string>

#include "wflab/control/controller.hpp"
#include "wflab/control/settings.hpp"
#include "wflab/io/input_schedule.hpp"

namespace wflab::control {

struct FixedConfig {
  std::string ct = "2";       ///< C'_T of every turbine, or a comma list (one per turbine)
  std::string yaw_deg = "0";  ///< yaw [deg], same forms
  std::string inputs;         ///< schedule CSV (t_s,CT_1..CT_N,yaw_1_deg..yaw_N_deg); overrides ct/yaw_deg
};

class Fixed final : public Controller {
 public:
  explicit Fixed(Settings& settings);
  /// From a schedule that io/ (or the Python package) already parsed and checked; `description`
  /// is written as the config's "inputs" (e.g. "python: 3 rows").
  Fixed(io::InputSchedule schedule, std::string description);
  [[nodiscard]] std::string_view name() const override { return "fixed"; }
  /// @throws ConfigError if the lists or the schedule do not fit the number of turbines.
  void reset(const ControlSetup& setup) override;
  /// The schedule row that holds at m.t_s (the start of the step the command is for).
  model::TurbineCommands update(const Measurements& m) override;
  [[nodiscard]] nlohmann::json config_json() const override;

 private:
  FixedConfig config_;
  io::InputSchedule schedule_;
  bool given_schedule_ = false;  // constructed from a typed schedule: reset() does not parse
};

}  // namespace wflab::control
