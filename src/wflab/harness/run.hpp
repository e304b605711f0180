#pragma once
/// @file One complete run of a case (STYLE §1, §12): plant, controller, estimator, the closed loop,
/// the greedy baseline for the metrics, the summary, and the result folder. `wflab run`, the
/// bench, and the Python package all call run_case(), so a run means the same thing everywhere.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "wflab/control/controller.hpp"
#include "wflab/estimation/settings.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/loads.hpp"
#include "wflab/harness/run_summary.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/flow_state.hpp"

namespace wflab::harness {

/// What to run. Everything in it has been validated by the caller (io/ or the CLI).
struct RunRequest {
  io::CaseConfig config;
  std::string case_file;            ///< the case's source, for the summary ("" if built in memory)
  std::string controller_name;      ///< registry name, or a user's name for a Python controller
  /// Open loop (`wflab run` without --controller): the inputs are applied as given (bounds widened to
  /// the plant's input ranges, C'_T in [0, 10], |yaw| <= 90 deg) and no greedy comparison is made.
  bool open_loop = false;
  bool compare_with_greedy = true;  ///< closed loop: run greedy from the same state for the metrics
  /// The estimator, its settings, the measurements and the wind preview (default: `perfect`,
  /// the plant's state and its inflow schedule, as in the paper).
  estimation::EstimatorSettings estimator;
  long steps = 0;                   ///< control periods (plant steps) to run, >= 1
  std::optional<model::FlowState> start_state;  ///< default: uniform flow (spec §5.1)
  /// q_{-1}, the inputs applied before t = 0, where a controller starts (ControlSetup::
  /// initial_commands); default: greedy's, C'_T 2 and yaw 0 (the spin-up's). One per turbine.
  std::optional<model::TurbineCommands> initial_commands;
  nlohmann::json controller_meta = nlohmann::json::object();  ///< RunSummary::Controller::provenance
  nlohmann::json run_meta = nlohmann::json::object();         ///< RunSummary::Run::provenance
  /// Measurement noise and actuator rate limits between controller and plant (default: none).
  Perturbations perturb;
  /// Model mismatch: the ModelParams the controller builds its own model from (default: the
  /// plant's, config.model). Same domain lengths and number of turbines as the plant; c_f, c_p,
  /// lm_slope, the inflow, the turbine positions and the grid resolution may differ (on another
  /// grid the estimator interpolates the plant's state onto it, Estimator::resample_to).
  std::optional<model::ModelParams> controller_model;
  LoadsOptions loads;               ///< how summary.loads is evaluated (m, N_eq, yaw dead band)
  long snapshot_every = 0;          ///< u, v every N steps into OUT/snapshots/ (needs out_dir)
  std::optional<std::filesystem::path> out_dir;   ///< result folder; none: nothing is written
  std::optional<std::filesystem::path> save_state;  ///< checkpoint of the final state
};

/// Everything a complete run produced.
struct RunResult {
  io::TimeseriesRecorder timeseries{1};  ///< the rows of timeseries.csv
  ClosedLoopRecord record;
  model::FlowState final_state;
  RunSummary summary;                    ///< summary.json (to_json(summary) is its document)
};

/// The rows of a run that failed numerically, for diagnosis; filled before the error is rethrown.
struct FailedRun {
  std::size_t steps_recorded = 0;
  std::optional<std::filesystem::path> steps_file;      ///< failed_run_steps_before_failure.csv
  std::optional<std::filesystem::path> snapshots_dir;   ///< failed_run_snapshots_before_failure/
  std::size_t snapshots = 0;
  std::string snapshots_error;  ///< why the snapshots could not be kept ("" if they were, or there were none)
};

/// Runs the request with `controller` (reset() here with the run's ControlSetup). Results go to
/// request.out_dir only after a complete run: timeseries.csv, fields.csv, summary.json and
/// snapshots/ (each atomically). On a NumericalError the steps before it go to
/// OUT/failed_run_steps_before_failure.csv (and the snapshots to
/// OUT/failed_run_snapshots_before_failure/), `failed` says so, and the error is rethrown; on any
/// other exception (e.g. from a Python controller) nothing is written and it is rethrown as is.
/// The greedy baseline of the metrics runs unperturbed (the farm as it is operated today).
/// With an estimator other than `perfect` the controller gets its estimate, and with
/// wind_preview persistence (their default) the controller's model has no inflow schedule: it
/// holds the inflow its estimate carries. summary.estimation records the estimator.
/// `progress` is called after every step of the run, then after every step of the greedy
/// baseline (k counting from 1 again), so a caller that checks for an interrupt there (the
/// Python package: Ctrl-C) can stop either; whatever it throws propagates, nothing is written.
/// summary.robustness records request.perturb and the controller model's differences; summary.loads
/// the run's DELs and actuator activity (compute_loads with request.loads).
/// @throws ConfigError if request.loads is invalid (before anything runs), the case has no turbine, the controller cannot serve the setup, the
///   controller model has other domain lengths or another number of turbines than the plant, or
///   the initial commands are not one per turbine.
RunResult run_case(const RunRequest& request, control::Controller& controller,
                   const ProgressCallback& progress = {}, FailedRun* failed = nullptr);

/// The most steps one run may have: 10⁹ (31 years at dt = 1 s; its records alone would need
/// tens of GB), far inside `long`.
inline constexpr long kMaxRunSteps = 1'000'000'000;

/// The number of steps of `duration_s` [s] with time step dt [s].
/// @throws ConfigError naming `key` unless duration_s is positive, finite and a whole number of
///   steps, at most kMaxRunSteps.
[[nodiscard]] long steps_for(double duration_s, double dt, const std::string& key);

/// The ControlSetup of a run of `config` starting at `start_time_s` (initial commands: the greedy
/// spin-up's C'_T = 2, yaw 0); open loop widens the bounds to the plant's input ranges.
[[nodiscard]] control::ControlSetup make_setup(const io::CaseConfig& config, double start_time_s, bool open_loop);

}  // namespace wflab::harness
