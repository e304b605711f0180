#pragma once
/// @file The closed-loop harness (STYLE §1, controllers.md §0.1): owns the plant, gives the
/// controller only Measurements, enforces the input bounds (and counts violations), times every
/// controller call, records every step.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/estimation/faults.hpp"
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

/// The ways a real farm differs from what its controller sees and commands (issue 13's robustness
/// dimensions), applied by the harness between controller and plant, never inside the plant.
/// The defaults perturb nothing: a run with them is bit-identical to one without.
struct Perturbations {
  /// Gaussian noise on every power the controller is given: P_meas = P (1 + sigma xi), xi ~ N(0, 1)
  /// drawn per turbine and step from a generator seeded with noise_seed (0 = no noise).
  double power_noise_rel_sigma = 0.0;
  std::uint64_t noise_seed = 1;
  /// Actuator rate limits on the applied commands: |yaw_k - yaw_{k-1}| <= yaw_rate_deg_s dt and
  /// |C'_T,k - C'_T,k-1| <= ct_rate_per_step (0 = no limit). The requested command is clipped
  /// onto the bounds first, then moved at most this far from the previously applied one.
  double yaw_rate_deg_s = 0.0;
  double ct_rate_per_step = 0.0;
  /// Faults (issue 23 item 5, harness/faults.hpp): sensor drop-outs, stuck sensors, turbine
  /// trips; times from the run's start. The recorder then needs the column "faults_active".
  std::vector<estimation::Fault> faults;

  [[nodiscard]] bool noisy() const { return power_noise_rel_sigma > 0.0; }
  [[nodiscard]] bool has_faults() const { return !faults.empty(); }
  [[nodiscard]] bool rate_limited() const { return yaw_rate_deg_s > 0.0 || ct_rate_per_step > 0.0; }
};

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
  /// With an active estimator (not `perfect`): per step, its wall time and the RMSE of its
  /// estimate of u and v against the plant [m/s]; the estimated inflow after the last step.
  std::vector<double> estimator_s;
  std::vector<double> est_rmse_u_ms, est_rmse_v_ms;
  double est_inflow_u_ms = 0.0, est_inflow_v_ms = 0.0;
  /// With faults: FaultInjector::describe() after the run (what happened when); else null.
  nlohmann::json faults;
  model::TurbineOutputs last;          ///< outputs of the last step
  model::TurbineCommands last_commands;
};

/// Runs `steps` control periods from `state` (advanced in place). At call k the controller gets
/// {P_{k-1}, q_{k-1}, X̂_k if it asks}, returns q_k, which is clipped onto setup.bounds; then the
/// plant steps. Before the first call P_{-1} = P(X_0, q_{-1}) with q_{-1} = setup.initial_commands.
/// The recorder gets the columns of io::TimeseriesRecorder plus update_s and the controller's
/// signals (construct it with extra_columns(controller)). `observer`, if given, is called after
/// each step, before `progress`. `perturb` adds measurement noise and actuator rate limits; the
/// recorder then needs extra_columns(controller, n, perturb) (the requested commands when a rate
/// limit is active, the measured total power when there is noise), and the controller is told
/// the *applied* commands (Measurements::applied) and the *noisy* powers. An active estimator
/// (prepared by the caller) measures the plant at the start of every step, assimilates after it,
/// and its estimate is what the controller gets; the recorder then needs
/// extra_columns(controller, n, perturb, estimator). perturb.faults act there too: a trip sets
/// the plant's C'_T of its turbine to 0 (the controller and the estimator are told the applied
/// 0), drop-outs and stuck sensors change what the estimator and the controller read
/// (harness/faults.hpp); the powers a controller is told stay finite.
/// @throws NumericalError from the plant, or if the controller returns a non-finite command.
/// @throws ConfigError if the controller returns the wrong number of commands.
/// @throws whatever `observer` throws (e.g. ConfigError when a snapshot cannot be written).
ClosedLoopRecord run_closed_loop(model::WindFarmModel& plant, model::FlowState& state,
                                 control::Controller& controller, Estimator& estimator,
                                 const control::ControlSetup& setup, long steps,
                                 io::TimeseriesRecorder& recorder, const ProgressCallback& progress = {},
                                 const StepObserver& observer = {}, const Perturbations& perturb = {});

/// The extra timeseries columns of a closed-loop run: "inflow_u_ms", "inflow_v_ms" (the inflow
/// the step used, spec §10), "update_s", then the controller's signals.
[[nodiscard]] std::vector<std::string> extra_columns(const control::Controller& controller);
/// extra_columns(controller), then with a rate limit "ct_req_1".."ct_req_N", "yaw_req_1_deg"..
/// (the commands the controller asked for, clipped onto the bounds, before the rate limit) and with
/// noise "P_measured_total_W" (row k: the noisy P_k the controller is given at the next call), with
/// faults "faults_active" (how many were active in step k).
[[nodiscard]] std::vector<std::string> extra_columns(const control::Controller& controller, std::size_t n_turbines,
                                                     const Perturbations& perturb);
/// extra_columns(controller, n, perturb), then the estimator's columns (Estimator::columns(),
/// after Estimator::prepare()): what a recorder of run_closed_loop needs.
[[nodiscard]] std::vector<std::string> extra_columns(const control::Controller& controller, std::size_t n_turbines,
                                                     const Perturbations& perturb, const Estimator& estimator);

}  // namespace wflab::harness
