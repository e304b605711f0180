#pragma once
/// @file The closed-loop harness (STYLE §1, controllers.md §0.1): owns the plant, gives the
/// controller only Measurements, enforces the input bounds (and counts violations), times every
/// controller call, records every step.
#include <functional>
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::harness {

/// Called after every step with (k, steps, outputs of step k).
using ProgressCallback = std::function<void(long, long, const model::TurbineOutputs&)>;

/// Called after every step with (k, the plant state at t_k, the commands q_k applied over step k,
/// already clipped onto the bounds). For recording (e.g. field snapshots); it sees the plant state
/// read-only, and a controller never does.
using StepObserver = std::function<void(long, const model::FlowState&, const model::TurbineCommands&)>;

/// Everything recorded by a run, per step k = 1..K (row k: the step from t_{k-1} to t_k).
struct ClosedLoopRecord {
  std::vector<double> t_s;             ///< end time of step k
  std::vector<double> p_total_w;       ///< P_k (from the state at the start of step k)
  std::vector<double> update_s;        ///< wall time of the controller's update() for q_k
  std::vector<double> plant_step_s;    ///< wall time of the plant step
  long violations_ct = 0;              ///< commands the harness had to clip (C'_T entries)
  long violations_yaw = 0;
  std::vector<long> at_bound_ct;       ///< per turbine: steps with C'_T on a bound
  std::vector<long> at_bound_yaw;      ///< per turbine: steps with yaw on a bound
  double max_abs_yaw_rad = 0.0;
  model::TurbineOutputs last;          ///< outputs of the last step
  model::TurbineCommands last_commands;
};

/// Runs `steps` control periods from `state` (advanced in place). At call k the controller gets
/// {P_{k-1}, q_{k-1}, X̂_k if it asks}, returns q_k, which is clipped onto setup.bounds; then the
/// plant steps. Before the first call P_{-1} = P(X_0, q_{-1}) with q_{-1} = setup.initial_commands.
/// The recorder gets the columns of io::TimeseriesRecorder plus update_s and the controller's
/// signals (construct it with extra_columns(controller)). `observer`, if given, is called after
/// each step, before `progress`.
/// @throws NumericalError from the plant, or if the controller returns a non-finite command.
/// @throws ConfigError if the controller returns the wrong number of commands.
/// @throws whatever `observer` throws (e.g. ConfigError when a snapshot cannot be written).
ClosedLoopRecord run_closed_loop(model::WindFarmModel& plant, model::FlowState& state,
                                 control::Controller& controller, Estimator& estimator,
                                 const control::ControlSetup& setup, long steps,
                                 io::TimeseriesRecorder& recorder, const ProgressCallback& progress = {},
                                 const StepObserver& observer = {});

/// The extra timeseries columns of a closed-loop run: "inflow_u_ms", "inflow_v_ms" (the inflow
/// the step used, spec §10), "update_s", then the controller's signals.
[[nodiscard]] std::vector<std::string> extra_columns(const control::Controller& controller);

}  // namespace wflab::harness
