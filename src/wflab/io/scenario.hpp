#pragma once
/// @file Wind scenarios for the controllers (cases/scenarios/*.yaml): a time-varying inflow over a
/// run of given length, with times counted from the start of the run (the bench shifts them to
/// the end of its spin-up). The `inflow` section has the case file's schedule keys
/// (io/case_config.hpp, io/inflow_schedule.hpp):
///
///     name: speed_ramp
///     description: 8 -> 10 m/s over 600 s
///     duration_s: 2400
///     inflow:
///       schedule:
///         - {t_s: 0, u_ms: 8}
///         - {t_s: 600, u_ms: 8}
///         - {t_s: 1200, u_ms: 10}
///     faults:                      # optional (io/fault_config.hpp)
///       - {type: trip, turbine: 5, from_s: 600, to_s: 1200}
#include <string>
#include <vector>

#include "wflab/estimation/faults.hpp"

#include "wflab/model/inflow.hpp"

namespace wflab::io {

struct Scenario {
  std::string name;
  std::string description;
  double duration_s = 0.0;
  model::InflowSchedule inflow;  ///< times from the start of the run [s]
  std::vector<estimation::Fault> faults;  ///< times from the start of the run [s] (io/fault_config.hpp)

  /// The schedule with every time moved by `start_s` (a run that starts at t = start_s).
  [[nodiscard]] model::InflowSchedule inflow_from(double start_s) const {
    model::InflowSchedule s = inflow;
    for (auto& p : s.points) p.t_s += start_s;
    return s;
  }
};

/// Reads and checks a scenario file (strict, as a case file: unknown keys, types, the schedule's
/// rules, duration_s > 0, a non-empty schedule, the faults' rules). @throws ConfigError naming key, value, allowed.
[[nodiscard]] Scenario load_scenario_file(const std::string& path);

}  // namespace wflab::io
