#include "wflab/harness/run.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <numbers>

#include "wflab/control/registry.hpp"
#include "wflab/core/assert.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/number.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/run_folder.hpp"
#include "wflab/io/snapshots.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::harness {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// The greedy baseline of the same length from the same state, and the metrics against it.
RunSummary::Metrics metrics_against_greedy(const RunRequest& r, const model::FlowState& start,
                                           const control::ControlSetup& setup, const ClosedLoopRecord& rec,
                                           const control::Controller& controller, const ProgressCallback& progress) {
  control::Settings gs("greedy");  // greedy needs no model; setup.model_params may be the controller's
  auto greedy = control::make_controller("greedy", gs);
  greedy->reset(setup);
  model::WindFarmModel baseline_plant(r.config.model, r.config.solver);
  model::FlowState gstate = start;
  // The baseline is the farm as it is operated today, unperturbed, but the plant's own events
  // (a trip) happen to it too; sensor faults do not matter to greedy.
  Perturbations events;
  events.faults = r.perturb.faults;
  io::TimeseriesRecorder grec(setup.n_turbines, extra_columns(*greedy, setup.n_turbines, events));
  Estimator gest("perfect");
  const auto g = run_closed_loop(baseline_plant, gstate, *greedy, gest, setup, r.steps, grec, progress, {}, events);
  const auto hint = controller.metrics_hint();
  MetricsOptions mo;
  mo.dt_s = r.config.model.dt;
  mo.final_window_steps = hint.final_window_steps;
  mo.settle_average_steps = hint.settle_average_steps;
  mo.extra_final_windows = hint.extra_final_windows;
  RunSummary::Metrics metrics;
  metrics.against_greedy = compute_metrics(rec.p_total_w, rec.update_s, g.p_total_w, mo);
  metrics.energy_mwh = energy_mwh(rec.p_total_w, mo.dt_s);
  metrics.greedy_energy_mwh = energy_mwh(g.p_total_w, mo.dt_s);
  // over the whole run, not only the final window
  metrics.energy_gain_pct = 100.0 * (metrics.energy_mwh / metrics.greedy_energy_mwh - 1.0);
  metrics.final_window_steps = mo.final_window_steps;
  metrics.settle_average_steps = mo.settle_average_steps;
  const auto greedy_loads = compute_loads(grec, setup.initial_commands, setup.bounds, static_cast<double>(r.steps) * mo.dt_s, r.loads);
  metrics.greedy_del_thrust_n = greedy_loads.farm.del_thrust_n;
  metrics.greedy_del_moment_nm = greedy_loads.farm.del_moment_nm;
  return metrics;
}
}  // namespace

long steps_for(double duration_s, double dt, const std::string& key) {
  const double n = duration_s / dt;
  const double r = std::round(n);
  // r <= kMaxRunSteps also keeps the cast below defined (a double beyond long's range is UB).
  if (!(duration_s > 0) || !std::isfinite(duration_s) || r < 1 || !(r <= static_cast<double>(kMaxRunSteps)) ||
      std::abs(n - r) > 1e-9 * std::max(1.0, n)) {
    std::ostringstream os;
    os << "a positive duration in seconds that is a whole number of the case's time steps (dt_s = " << dt
       << " s), at most " << kMaxRunSteps << " steps";
    std::ostringstream v;
    v << duration_s;
    throw ConfigError(key, v.str(), os.str());
  }
  return static_cast<long>(r);
}

control::ControlSetup make_setup(const io::CaseConfig& config, double start_time_s, bool open_loop) {
  control::ControlSetup setup;
  setup.n_turbines = config.model.turbines.size();
  if (open_loop) setup.bounds = {0.0, 10.0, -90.0 * kDegToRad, 90.0 * kDegToRad};
  setup.dt_s = config.model.dt;
  setup.start_time_s = start_time_s;
  setup.initial_commands = model::TurbineCommands::uniform(setup.n_turbines, 2.0, 0.0);  // greedy spin-up's
  setup.model_params = config.model;
  setup.solver_options = config.solver;
  return setup;
}

RunResult run_case(const RunRequest& r, control::Controller& controller, const ProgressCallback& progress,
                   FailedRun* failed) {
  WFLAB_DEMAND(r.steps >= 1);
  validate(r.loads);
  model::WindFarmModel plant(r.config.model, r.config.solver);
  const std::size_t n = plant.num_turbines();
  if (n == 0)
    throw ConfigError("case", r.case_file.empty() ? r.config.name : r.case_file,
                      "a case with at least one turbine (a run records turbine data)");
  if (auto issues = io::check_faults(r.perturb.faults, n, r.estimator.name == "perfect" ? 0 : r.estimator.measurements.probes.size(),
                                     r.config.model.dt, "faults");
      !issues.empty())
    throw ConfigError(std::move(issues));
  Estimator estimator(r.estimator);
  RunResult res;
  res.final_state = r.start_state ? *r.start_state : plant.initial_state();
  model::FlowState& state = res.final_state;
  const model::FlowState start_state = state;
  control::ControlSetup setup = make_setup(r.config, state.time_s, r.open_loop);
  if (r.initial_commands) {
    if (r.initial_commands->ct_prime.size() != n || r.initial_commands->yaw.size() != n)
      throw ConfigError("initial commands", std::to_string(r.initial_commands->ct_prime.size()) + " C'_T, " +
                                                std::to_string(r.initial_commands->yaw.size()) + " yaw values",
                        std::to_string(n) + " of each (one per turbine)");
    setup.initial_commands = *r.initial_commands;
  }
  RunSummary::Robustness robustness{r.perturb.power_noise_rel_sigma, r.perturb.noise_seed, r.perturb.yaw_rate_deg_s,
                                    r.perturb.ct_rate_per_step, std::nullopt};
  if (r.controller_model) {
    const model::ModelParams& cm = *r.controller_model;
    const model::ModelParams& pm = r.config.model;
    if (cm.length_x != pm.length_x || cm.length_y != pm.length_y || cm.turbines.size() != pm.turbines.size())
      throw ConfigError("controller model", std::to_string(cm.length_x) + " x " + std::to_string(cm.length_y) + " m, " +
                                                std::to_string(cm.turbines.size()) + " turbines",
                        "the plant's domain lengths (" + std::to_string(pm.length_x) + " x " + std::to_string(pm.length_y) +
                            " m) and number of turbines (" + std::to_string(pm.turbines.size()) +
                            "): the estimator maps the plant's state onto the controller's grid");
    if (cm.nx != pm.nx || cm.ny != pm.ny) estimator.resample_to(pm, cm, r.config.solver);
    setup.model_params = cm;
    robustness.controller_model = RunSummary::ControllerModel{cm.force_scale, cm.power_scale, cm.lm_slope, cm.u_inf,
                                                              cm.v_inf, cm.nx, cm.ny, estimator.resamples(), cm == pm};
  }
  // The estimator on the controller's model (issue 23): its initial estimate, the plant's sensors.
  const model::ModelParams controller_params = setup.model_params;
  const estimation::WindPreview preview = r.estimator.preview();
  if (preview == estimation::WindPreview::persistence) {  // no schedule: the model holds its estimate's inflow
    setup.model_params.inflow_schedule = {};
    setup.model_params.any_inflow_direction = true;
  }
  {
    std::optional<model::FlowState> initial;
    if (r.estimator.initial_state == estimation::InitialEstimate::checkpoint) {
      const model::Grid cg(controller_params.length_x, controller_params.length_y, controller_params.nx, controller_params.ny);
      initial = io::load_checkpoint(r.estimator.initial_checkpoint, cg.nx(), cg.ny(), cg.n(),
                                    io::physics_fingerprint(controller_params), r.estimator.name + ".initial_state");
    }
    estimator.prepare(plant, state, controller_params, r.config.solver, initial);
  }
  controller.reset(setup);

  if (r.out_dir) io::begin_run_folder(*r.out_dir);  // an earlier run's summary.json goes first
  res.timeseries = io::TimeseriesRecorder(n, extra_columns(controller, n, r.perturb, estimator));
  // Snapshots go to a temporary folder during the run; commit() below, with the other results.
  // With an active estimator its estimate is kept at the same steps (on its own grid), for the
  // estimation figure (python/wflab/estimation_plots.py).
  std::optional<io::SnapshotWriter> snapshots, estimate_snapshots;
  StepObserver on_state;
  if (r.snapshot_every > 0 && r.out_dir) {
    snapshots.emplace(*r.out_dir / "snapshots", plant.grid(), n, r.snapshot_every, r.steps);
    snapshots->observe(0, state, setup.initial_commands);
    if (estimator.active()) {
      estimate_snapshots.emplace(*r.out_dir / "estimate_snapshots", estimator.grid(), n, r.snapshot_every, r.steps);
      estimate_snapshots->observe(0, estimator.estimate(state), setup.initial_commands);
    }
    on_state = [&](long k, const model::FlowState& s, const model::TurbineCommands& q) {
      snapshots->observe(k, s, q);
      if (estimate_snapshots) estimate_snapshots->observe(k, estimator.estimate(s), q);  // X̂_k beside X_k
    };
  }
  const Stopwatch wall;
  try {
    res.record = run_closed_loop(plant, state, controller, estimator, setup, r.steps, res.timeseries, progress, on_state,
                                 r.perturb);
  } catch (const NumericalError&) {
    // No results; the steps before the failure go to a file named as what it is, for diagnosis.
    if (failed) failed->steps_recorded = res.timeseries.n_rows();
    if (r.out_dir) {
      const auto partial = *r.out_dir / "failed_run_steps_before_failure.csv";
      res.timeseries.write_csv(partial);
      if (failed) failed->steps_file = partial;
      if (snapshots) {  // the flow on the way to the failure, for diagnosis
        const auto partial_snaps = *r.out_dir / "failed_run_snapshots_before_failure";
        try {
          snapshots->commit(partial_snaps);
          if (failed) failed->snapshots_dir = partial_snaps, failed->snapshots = snapshots->size();
        } catch (const IoError& e) {
          // The numerical failure is what is reported; the folder's problem is said, not dropped.
          if (failed) failed->snapshots_error = e.what();
        }
      }
    }
    throw;
  }
  const double wall_s = wall.seconds();
  const ClosedLoopRecord& rec = res.record;

  RunSummary& sum = res.summary;
  if (!r.open_loop && r.compare_with_greedy)
    sum.metrics = metrics_against_greedy(r, start_state, setup, rec, controller, progress);
  const BuildInfo b = build_info();
  double mean_step = 0, max_step = 0;
  for (double t : rec.plant_step_s) mean_step += t, max_step = std::max(max_step, t);
  mean_step /= static_cast<double>(rec.plant_step_s.size());
  sum.wflab = {b.version, b.git_commit, b.build_type, b.compiler};
  sum.machine = {cpu_model(), static_cast<long>(logical_cores())};
  sum.case_file = r.case_file;
  sum.case_doc = io::case_to_json(r.config);
  sum.run = {start_state.time_s, state.time_s, r.steps, static_cast<double>(r.steps) * r.config.model.dt, r.run_meta};
  sum.controller = {r.controller_name,
                    controller.config_json(),
                    estimator.name(),
                    static_cast<long>(controller.threads()),
                    {setup.bounds.ct_min, setup.bounds.ct_max, degrees_as_given(setup.bounds.yaw_min), degrees_as_given(setup.bounds.yaw_max)},
                    r.controller_meta};
  sum.controller.provenance["wind_preview"] = estimation::to_string(preview);
  sum.robustness = robustness;
  if (estimator.active()) {
    const auto quarter_mean = [](const std::vector<double>& v, bool last_quarter) {
      const std::size_t from = last_quarter ? v.size() - std::max<std::size_t>(1, v.size() / 4) : 0;
      double s = 0;
      for (std::size_t i = from; i < v.size(); ++i) s += v[i];
      return s / static_cast<double>(v.size() - from);
    };
    const auto d = estimator.describe();
    sum.estimation = RunSummary::Estimation{estimator.name(),
                                            estimation::to_string(preview),
                                            d.at("settings"),
                                            d.at("sensors"),
                                            quarter_mean(rec.est_rmse_u_ms, false),
                                            quarter_mean(rec.est_rmse_v_ms, false),
                                            quarter_mean(rec.est_rmse_u_ms, true),
                                            quarter_mean(rec.est_rmse_v_ms, true),
                                            rec.est_inflow_u_ms,
                                            rec.est_inflow_v_ms,
                                            median(rec.estimator_s)};
  }
  if (r.perturb.has_faults()) sum.faults = rec.faults;
  sum.solver_backend = std::string(plant.solver_name());
  sum.timing = {wall_s, median(rec.plant_step_s), mean_step, max_step, median(rec.update_s)};
  sum.bounds = {rec.violations_ct, rec.violations_yaw, {rec.at_bound_ct.begin(), rec.at_bound_ct.end()},
                {rec.at_bound_yaw.begin(), rec.at_bound_yaw.end()}, rec.max_abs_yaw_rad * kRadToDeg};
  sum.final_step = {state.time_s, rec.last.total_power(), rec.last.power, rec.last.rotor_u, rec.last_commands.ct_prime, {}};
  for (double y : rec.last_commands.yaw) sum.final_step.yaw_deg.push_back(y * kRadToDeg);
  sum.loads = compute_loads(res.timeseries, setup.initial_commands, setup.bounds, sum.run.duration_s, r.loads);

  // Results only after a complete run (a NumericalError above leaves no result files).
  if (r.out_dir) {
    res.timeseries.write_csv(*r.out_dir / "timeseries.csv");
    io::write_fields_csv(*r.out_dir / "fields.csv", plant.grid(), state);
    if (snapshots) snapshots->commit();
    if (estimate_snapshots) estimate_snapshots->commit();
  }
  if (r.save_state) io::save_checkpoint(*r.save_state, state, io::physics_fingerprint(r.config.model));
  if (r.out_dir) write_run_summary(*r.out_dir / io::kRunCompleteMark, res.summary);  // last: the folder is complete
  return res;
}

}  // namespace wflab::harness
