#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "commands_file.hpp"
#include "progress.hpp"
#include "wflab/control/fixed.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/io/estimator_config.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/input_schedule.hpp"
#include "wflab/io/inflow_schedule.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/snapshots.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::cli {

int run_command(const RunOptions& o) {
  // Everything the user gave is checked before anything is written.
  io::CaseConfig config = load_case(o.case_file);
  if (o.inflow) config.model.inflow_schedule = io::read_inflow_csv(*o.inflow, "--inflow");
  if (const std::string w = io::inflow_overridden_by_schedule(config.model, o.inflow ? "--inflow " + *o.inflow : "inflow.schedule");
      !w.empty() && !o.quiet)
    std::fprintf(stderr, "wflab run: warning: %s\n", w.c_str());
  if (o.linear_solver) {
    const auto& names = solver::linear_solver_names();
    const auto it = std::find(names.begin(), names.end(), *o.linear_solver);
    if (it == names.end()) {
      const std::string hint = did_you_mean(*o.linear_solver, names);
      throw ConfigError("--linear-solver", *o.linear_solver,
                        "one of " + join_names(names) + (hint.empty() ? "" : "; " + hint));
    }
    config.solver.linear_solver = static_cast<solver::LinearSolverKind>(it - names.begin());
  }
  const long steps = harness::steps_for(o.duration_s, config.model.dt, "--duration");
  if (o.snapshot_every < 0)
    throw ConfigError("--snapshot-every", std::to_string(o.snapshot_every), "a number of steps N >= 0 (0 = no snapshots)");
  harness::validate(o.loads, {"--wohler-exponent", "--del-cycles", "--yaw-dead-band"});
  if (o.inputs && (o.ct || o.yaw_deg))
    throw ConfigError("--inputs", *o.inputs, "either --inputs FILE or constant --ct/--yaw, not both");

  // The controller: `fixed` with the --ct/--yaw/--inputs of a plain run, or the one named.
  const bool open_loop = !o.controller;
  const std::string controller_name = o.controller.value_or("fixed");
  if (!open_loop && controller_name != "fixed" && (o.ct || o.yaw_deg || o.inputs))
    throw ConfigError("--controller", controller_name, "--ct, --yaw and --inputs go with no --controller (or --controller fixed)");
  if (config.model.turbines.empty())
    throw ConfigError("--case", o.case_file, "a case with at least one turbine (wflab run records turbine data)");
  std::optional<model::FlowState> start_state;
  if (o.load_state) {
    const model::Grid grid(config.model.length_x, config.model.length_y, config.model.nx, config.model.ny);
    start_state = io::load_checkpoint(*o.load_state, grid.nx(), grid.ny(), grid.n(), io::physics_fingerprint(config.model),
                                      "--load-state");
  }
  // --inputs, --ct and --yaw are parsed here (io/) into the typed schedule `fixed` applies.
  std::unique_ptr<control::Controller> controller;
  const std::size_t n = config.model.turbines.size();
  if (o.inputs || o.ct || o.yaw_deg) {
    if (o.controller_config || !o.set.empty())
      throw ConfigError("--set", o.set.empty() ? *o.controller_config : o.set.front(),
                        "no controller settings with --ct, --yaw or --inputs (they are the inputs)");
    control::InputSchedule schedule = o.inputs ? io::read_input_schedule(*o.inputs, n, start_state ? start_state->time_s : 0.0)
                                               : io::constant_inputs(o.ct.value_or("2"), o.yaw_deg.value_or("0"), n);
    controller = std::make_unique<control::Fixed>(std::move(schedule), o.inputs.value_or("constant --ct/--yaw"));
  } else {
    control::Settings settings = o.controller_config ? io::load_controller_settings(*o.controller_config, controller_name)
                                                     : control::Settings(controller_name);
    io::apply_overrides(settings, o.set, controller_name);
    controller = control::make_controller(controller_name, settings, "--controller");
  }
  // The estimator's settings (an unknown name or key fails before anything runs).
  estimation::EstimatorSettings estimator = o.estimator_config ? io::load_estimator_settings(*o.estimator_config, o.estimator)
                                                               : io::estimator_settings_from_json({}, o.estimator, "--estimator");
  if (o.wind_preview) {
    const auto& wp = estimation::wind_preview_names();
    const auto it = std::find(wp.begin(), wp.end(), *o.wind_preview);
    if (it == wp.end()) {
      const std::string hint = did_you_mean(*o.wind_preview, wp);
      throw ConfigError("--wind-preview", *o.wind_preview, "one of " + join_names(wp) + (hint.empty() ? "" : "; " + hint));
    }
    estimator.wind_preview = static_cast<estimation::WindPreview>(it - wp.begin());
  }
  if (auto issues = io::check_estimator_settings(estimator, config.model); !issues.empty()) throw ConfigError(std::move(issues));

  std::optional<NamedCommands> initial;
  if (o.initial_commands) initial = read_commands_file("--initial-commands", *o.initial_commands, n);

  harness::RunRequest req;
  if (o.faults) req.perturb.faults = io::load_faults_file(*o.faults);
  if (initial) req.initial_commands = initial->q;
  req.config = config;
  req.case_file = o.case_file;
  req.controller_name = controller_name;
  req.open_loop = open_loop;
  req.estimator = std::move(estimator);
  req.steps = steps;
  req.start_state = std::move(start_state);
  req.controller_meta = {{"overrides", o.set},
                         {"config_file", o.controller_config ? nlohmann::json(*o.controller_config) : nlohmann::json()},
                         {"estimator_config", o.estimator_config ? nlohmann::json(*o.estimator_config) : nlohmann::json()}};
  req.run_meta = {{"duration_s", o.duration_s},
                  {"load_state", o.load_state ? nlohmann::json(*o.load_state) : nlohmann::json()},
                  {"initial_commands", o.initial_commands ? nlohmann::json(*o.initial_commands) : nlohmann::json()},
                  {"save_state", o.save_state ? nlohmann::json(*o.save_state) : nlohmann::json()},
                  {"faults", o.faults ? nlohmann::json(*o.faults) : nlohmann::json()}};
  req.snapshot_every = o.snapshot_every;
  req.loads = o.loads;
  req.out_dir = std::filesystem::path(o.out_dir);
  if (o.save_state) req.save_state = std::filesystem::path(*o.save_state);

  Progress progress(!o.quiet);
  const std::string label = "wflab run " + controller_name;
  if (o.debug_internal_error_at_step < 0)
    throw ConfigError("--debug-internal-error-at-step", std::to_string(o.debug_internal_error_at_step),
                      "a step K >= 1 (0 = none)");
  long last_k = 0;
  bool baseline = false;
  const harness::ProgressCallback on_step = [&](long k, long total, const model::TurbineOutputs& out) {
    // Fault injection (docs/testing.md): an exception that is none of wflab's error kinds, thrown
    // from inside the library's run loop, as a broken invariant would be.
    if (k == o.debug_internal_error_at_step)
      throw std::logic_error("fault injected after step " + std::to_string(k) + " (--debug-internal-error-at-step)");
    if (k < last_k) baseline = true;  // run_case goes on with the greedy baseline, k from 1 again
    last_k = k;
    if (k % 16 != 0 && k != total) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, "P = %.4f MW", out.total_power() / 1e6);
    progress.update(baseline ? "wflab run: greedy baseline" : label, k, total, buf);
  };
  harness::FailedRun failed;
  harness::RunResult res;
  try {
    res = harness::run_case(req, *controller, on_step, &failed);
  } catch (const NumericalError&) {
    progress.finish();
    if (!o.quiet && failed.steps_file)
      std::fprintf(stderr, "wflab run: the %zu steps before the failure: %s\n", failed.steps_recorded, failed.steps_file->c_str());
    if (!o.quiet && failed.snapshots_dir)
      std::fprintf(stderr, "wflab run: %zu snapshots before the failure: %s\n", failed.snapshots, failed.snapshots_dir->c_str());
    if (!failed.snapshots_error.empty())
      std::fprintf(stderr, "wflab run: the snapshots before the failure could not be kept: %s\n", failed.snapshots_error.c_str());
    throw;
  }
  progress.finish();
  const harness::RunSummary& summary = res.summary;
  if (!o.quiet) {
    // The names of summary.json: P_last_step_W is one step's power, P_final_W the final window's mean.
    std::fprintf(stderr, "wflab run: %ld steps in %.2f s (median plant step %.3f ms), P at the last step %.6g W", steps,
                 summary.timing.wall_s, 1e3 * summary.timing.median_step_s, summary.final_step.p_total_w);
    if (const auto& m = summary.metrics)
      std::fprintf(stderr, ", P_final (mean of the last %ld steps) %.6g W, gain over greedy in that window %.3f %%",
                   std::min(m->final_window_steps, steps), m->against_greedy.p_final_w, m->against_greedy.gain_pct);
    std::fprintf(stderr, " -> %s\n", o.out_dir.c_str());
  }
  return 0;
}

}  // namespace wflab::cli
