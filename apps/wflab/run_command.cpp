#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/snapshots.hpp"
#include "wflab/io/suggest.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::cli {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

long steps_for(double duration_s, double dt) {
  const double n = duration_s / dt;
  const double r = std::round(n);
  if (!(duration_s > 0) || !std::isfinite(duration_s) || r < 1 || std::abs(n - r) > 1e-9 * std::max(1.0, n)) {
    std::ostringstream os;
    os << "a positive duration in seconds that is a whole number of the case's time steps (dt_s = " << dt << " s)";
    std::ostringstream v;
    v << duration_s;
    throw ConfigError("--duration", v.str(), os.str());
  }
  return static_cast<long>(r);
}

nlohmann::json bounds_json(const control::Bounds& b) {
  return {{"ct_min", b.ct_min}, {"ct_max", b.ct_max}, {"yaw_min_deg", b.yaw_min * kRadToDeg},
          {"yaw_max_deg", b.yaw_max * kRadToDeg}};
}
}  // namespace

int run_command(const RunOptions& o) {
  // Everything the user gave is checked before anything is written.
  io::CaseConfig config = load_case(o.case_file);
  if (o.linear_solver) {
    const auto& names = model::linear_solver_names();
    const auto it = std::find(names.begin(), names.end(), *o.linear_solver);
    if (it == names.end()) {
      const std::string hint = io::did_you_mean(*o.linear_solver, names);
      throw ConfigError("--linear-solver", *o.linear_solver,
                        "one of " + io::join_names(names) + (hint.empty() ? "" : "; " + hint));
    }
    config.solver.linear_solver = static_cast<model::LinearSolverKind>(it - names.begin());
  }
  const long steps = steps_for(o.duration_s, config.model.dt);
  if (o.snapshot_every < 0)
    throw ConfigError("--snapshot-every", std::to_string(o.snapshot_every), "a number of steps N >= 0 (0 = no snapshots)");
  if (o.inputs && (o.ct || o.yaw_deg))
    throw ConfigError("--inputs", *o.inputs, "either --inputs FILE or constant --ct/--yaw, not both");

  // The controller: `fixed` with the --ct/--yaw/--inputs of a plain run, or the one named.
  const bool open_loop = !o.controller;
  const std::string controller_name = o.controller.value_or("fixed");
  if (!open_loop && controller_name != "fixed" && (o.ct || o.yaw_deg || o.inputs))
    throw ConfigError("--controller", controller_name, "--ct, --yaw and --inputs go with no --controller (or --controller fixed)");
  control::Settings settings = o.controller_config ? io::load_controller_settings(*o.controller_config, controller_name)
                                                   : control::Settings(controller_name);
  if (o.ct) settings.set("ct", *o.ct);
  if (o.yaw_deg) settings.set("yaw_deg", *o.yaw_deg);
  if (o.inputs) settings.set("inputs", *o.inputs);
  io::apply_overrides(settings, o.set, controller_name);
  auto controller = control::make_controller(controller_name, settings);
  harness::Estimator estimator(o.estimator);

  model::WindFarmModel plant(config.model, config.solver);
  const std::size_t n = plant.num_turbines();
  if (n == 0) throw ConfigError("--case", o.case_file, "a case with at least one turbine (wflab run records turbine data)");
  const std::uint64_t fingerprint = io::physics_fingerprint(config.model);
  model::FlowState state = o.load_state ? io::load_checkpoint(*o.load_state, plant.grid().nx(), plant.grid().ny(),
                                                              plant.grid().n(), fingerprint, "--load-state")
                                        : plant.initial_state();
  const model::FlowState start_state = state;

  control::ControlSetup setup;
  setup.n_turbines = n;
  if (open_loop) {  // a plain run applies its inputs as given (the plant's ranges are checked on input)
    setup.bounds = {0.0, 10.0, -90.0 * kDegToRad, 90.0 * kDegToRad};
  }
  setup.dt_s = config.model.dt;
  setup.start_time_s = state.time_s;
  setup.initial_commands = model::TurbineCommands::uniform(n, 2.0, 0.0);  // the greedy spin-up's inputs
  setup.model_params = config.model;
  setup.solver_options = config.solver;
  controller->reset(setup);

  const std::filesystem::path out_dir(o.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir))
    throw ConfigError("--out", o.out_dir, "a folder that exists or can be created (" + ec.message() + ")");

  io::TimeseriesRecorder recorder(n, harness::extra_columns(*controller));
  Progress progress(!o.quiet);
  const std::string label = "wflab run " + controller_name;
  const harness::ProgressCallback on_step = [&](long k, long total, const model::TurbineOutputs& out) {
    if (k % 16 != 0 && k != total) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, "P = %.4f MW", out.total_power() / 1e6);
    progress.update(label, k, total, buf);
  };
  // Snapshots go to a temporary folder during the run; commit() below, with the other results.
  std::optional<io::SnapshotWriter> snapshots;
  harness::StepObserver on_state;
  if (o.snapshot_every > 0) {
    snapshots.emplace(out_dir / "snapshots", plant.grid(), n, o.snapshot_every, steps);
    snapshots->observe(0, state, setup.initial_commands);
    on_state = [&](long k, const model::FlowState& s, const model::TurbineCommands& q) { snapshots->observe(k, s, q); };
  }
  const Stopwatch wall;
  harness::ClosedLoopRecord rec;
  try {
    rec = harness::run_closed_loop(plant, state, *controller, estimator, setup, steps, recorder, on_step, on_state);
  } catch (const NumericalError&) {
    // No results; the steps before the failure go to a file named as what it is, for diagnosis.
    progress.finish();
    const auto partial = out_dir / "failed_run_steps_before_failure.csv";
    recorder.write_csv(partial);
    if (!o.quiet) std::fprintf(stderr, "wflab run: the %zu steps before the failure: %s\n", recorder.n_rows(), partial.c_str());
    if (snapshots) {  // the flow on the way to the failure, for diagnosis
      const auto partial_snaps = out_dir / "failed_run_snapshots_before_failure";
      try {
        snapshots->commit(partial_snaps);
        if (!o.quiet) std::fprintf(stderr, "wflab run: %zu snapshots before the failure: %s\n", snapshots->size(), partial_snaps.c_str());
      } catch (const ConfigError&) {
        // The failure is what is reported; a folder that cannot be moved is left out.
      }
    }
    throw;
  }
  const double wall_s = wall.seconds();
  progress.finish();

  nlohmann::json metrics;
  if (!open_loop) {  // the greedy baseline: same length, same initial state
    control::Settings gs("greedy");
    auto greedy = control::make_controller("greedy", gs);
    greedy->reset(setup);
    model::WindFarmModel baseline_plant(config.model, config.solver);
    model::FlowState gstate = start_state;
    io::TimeseriesRecorder grec(n, harness::extra_columns(*greedy));
    harness::Estimator gest("perfect");
    const auto g = harness::run_closed_loop(baseline_plant, gstate, *greedy, gest, setup, steps, grec);
    const auto hint = controller->metrics_hint();
    harness::MetricsOptions mo;
    mo.dt_s = config.model.dt;
    mo.final_window_steps = hint.final_window_steps;
    mo.settle_average_steps = hint.settle_average_steps;
    mo.extra_final_windows = hint.extra_final_windows;
    metrics = harness::compute_metrics(rec.p_total_w, rec.update_s, g.p_total_w, mo).to_json();
    metrics["final_window_steps"] = mo.final_window_steps;
    metrics["settle_average_steps"] = mo.settle_average_steps;
  }

  // Results only after a complete run (a NumericalError above leaves no result files).
  recorder.write_csv(out_dir / "timeseries.csv");
  io::write_fields_csv(out_dir / "fields.csv", plant.grid(), state);
  if (snapshots) {
    snapshots->commit();
  } else if (std::filesystem::exists(out_dir / "snapshots" / "index.csv")) {
    std::filesystem::remove_all(out_dir / "snapshots", ec);  // an earlier run's: the folder holds this run only
  }
  if (o.save_state) io::save_checkpoint(*o.save_state, state, fingerprint);

  nlohmann::json at_bound_ct = rec.at_bound_ct, at_bound_yaw = rec.at_bound_yaw;
  nlohmann::json final_cmd = {{"ct_prime", rec.last_commands.ct_prime}, {"yaw_deg", nlohmann::json::array()}};
  for (double y : rec.last_commands.yaw) final_cmd["yaw_deg"].push_back(y * kRadToDeg);
  const BuildInfo b = build_info();
  double mean_step = 0, max_step = 0;
  for (double t : rec.plant_step_s) mean_step += t, max_step = std::max(max_step, t);
  mean_step /= static_cast<double>(rec.plant_step_s.size());
  nlohmann::json summary = {
      {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type}, {"compiler", b.compiler}}},
      {"machine", {{"cpu", cpu_model()}, {"logical_cores", logical_cores()}}},
      {"case_file", o.case_file},
      {"case", io::case_to_json(config)},
      {"run", {{"start_time_s", start_state.time_s}, {"end_time_s", state.time_s}, {"steps", steps}, {"duration_s", o.duration_s},
               {"load_state", o.load_state ? nlohmann::json(*o.load_state) : nlohmann::json()},
               {"save_state", o.save_state ? nlohmann::json(*o.save_state) : nlohmann::json()}}},
      {"controller", {{"name", controller_name}, {"config", controller->config_json()}, {"estimator", estimator.name()},
                      {"threads", controller->threads()}, {"bounds", bounds_json(setup.bounds)}, {"overrides", o.set},
                      {"config_file", o.controller_config ? nlohmann::json(*o.controller_config) : nlohmann::json()}}},
      {"solver_backend", std::string(plant.solver_name())},
      {"timing", {{"wall_s", wall_s}, {"median_step_s", harness::median(rec.plant_step_s)}, {"mean_step_s", mean_step},
                  {"max_step_s", max_step}, {"update_s_median", harness::median(rec.update_s)}}},
      {"bounds", {{"violations_ct", rec.violations_ct}, {"violations_yaw", rec.violations_yaw},
                  {"steps_at_bound_ct", at_bound_ct}, {"steps_at_bound_yaw", at_bound_yaw},
                  {"max_abs_yaw_deg", rec.max_abs_yaw_rad * kRadToDeg}}},
      {"final", {{"t_s", state.time_s}, {"P_total_W", rec.last.total_power()}, {"P_W", rec.last.power},
                 {"U_ms", rec.last.rotor_u}, {"commands", final_cmd}}},
  };
  if (!metrics.is_null()) summary["metrics"] = metrics;
  io::write_json(out_dir / "summary.json", summary);
  if (!o.quiet) {
    std::fprintf(stderr, "wflab run: %ld steps in %.2f s (median plant step %.3f ms), final P = %.6g W", steps, wall_s,
                 1e3 * harness::median(rec.plant_step_s), rec.last.total_power());
    if (!metrics.is_null()) std::fprintf(stderr, ", gain over greedy %.3f %%", metrics["gain_pct"].get<double>());
    std::fprintf(stderr, " -> %s\n", o.out_dir.c_str());
  }
  return 0;
}

}  // namespace wflab::cli
