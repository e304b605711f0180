#pragma once
/// @file Open-loop inputs as a controller: constants or a schedule (the inputs of `wflab run`).
/// It gets its schedule typed (control::InputSchedule, parsed by io/), or constant C'_T and yaw
/// lists from its settings; it never reads files.
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/control/input_schedule.hpp"
#include "wflab/control/settings.hpp"

namespace wflab::control {

struct FixedConfig {
  std::vector<double> ct{2.0};       ///< C'_T of every turbine, or one per turbine
  std::vector<double> yaw_deg{0.0};  ///< yaw [deg], same forms
};

class Fixed final : public Controller {
 public:
  /// Constant inputs from the settings `ct` and `yaw_deg` (a number or one per turbine).
  explicit Fixed(Settings& settings);
  /// From a schedule that io/ (or the Python package) already parsed and checked; `description`
  /// is written as the config's "inputs" (the schedule file, or "python: 3 rows").
  Fixed(InputSchedule schedule, std::string description);
  [[nodiscard]] std::string_view name() const override { return "fixed"; }
  /// @throws ConfigError if the lists or the schedule do not fit the number of turbines, or a
  /// constant is outside the plant's ranges (C'_T in [0, 10], |yaw| < 90 deg).
  void reset(const ControlSetup& setup) override;
  /// The schedule row that holds at m.t_s (the start of the step the command is for).
  model::TurbineCommands update(const Measurements& m) override;
  [[nodiscard]] nlohmann::json config_json() const override;

 private:
  FixedConfig config_;
  std::string inputs_;  // the schedule's description ("" for constants)
  InputSchedule schedule_;
  bool given_schedule_ = false;  // constructed from a typed schedule: reset() only checks it
};

}  // namespace wflab::control
