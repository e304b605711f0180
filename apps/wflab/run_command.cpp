#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/open_loop.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/input_schedule.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/suggest.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::cli {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

long steps_for(double duration_s, double dt) {
  const double n = duration_s / dt;
  const double r = std::round(n);
  if (!(duration_s > 0) || !std::isfinite(duration_s) || r < 1 || std::abs(n - r) > 1e-9 * std::max(1.0, n)) {
    std::ostringstream os;
    os << "a positive duration in seconds that is a whole number of the case's time steps (dt_s = " << dt
       << " s)";
    std::ostringstream v;
    v << duration_s;
    throw ConfigError("--duration", v.str(), os.str());
  }
  return static_cast<long>(r);
}

nlohmann::json commands_json(const model::TurbineCommands& c) {
  nlohmann::json yaw = nlohmann::json::array();
  for (double y : c.yaw) yaw.push_back(y * kRadToDeg);
  return {{"ct_prime", c.ct_prime}, {"yaw_deg", yaw}};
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
  if (o.inputs && (o.ct || o.yaw_deg))
    throw ConfigError("--inputs", *o.inputs, "either --inputs FILE or constant --ct/--yaw, not both");

  model::WindFarmModel model(config.model, config.solver);
  const std::size_t n = model.num_turbines();
  const std::uint64_t fingerprint = io::physics_fingerprint(config.model);
  model::FlowState state = o.load_state
                               ? io::load_checkpoint(*o.load_state, model.grid().nx(), model.grid().ny(),
                                                     model.grid().n(), fingerprint, "--load-state")
                               : model.initial_state();
  const double start_time = state.time_s;
  const io::InputSchedule inputs = o.inputs ? io::read_input_schedule(*o.inputs, n, start_time)
                                            : io::constant_inputs(o.ct.value_or("2"), o.yaw_deg.value_or("0"), n);

  const std::filesystem::path out_dir(o.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir))
    throw ConfigError("--out", o.out_dir, "a folder that exists or can be created (" + ec.message() + ")");

  io::TimeseriesRecorder recorder(std::max<std::size_t>(n, 1));
  harness::RunTiming timing;
  Progress progress(!o.quiet);
  const harness::ProgressCallback on_step = [&](long k, long total, const model::TurbineOutputs& out) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "P = %.4f MW", out.total_power() / 1e6);
    progress.update("wflab run", k, total, buf);
  };
  model::TurbineOutputs last;
  if (n == 0) {  // no turbines: nothing to record per turbine, still advance the flow
    model::TurbineCommands none;
    for (long k = 1; k <= steps; ++k) model.step(state, none);
  } else {
    last = harness::run_open_loop(model, state, inputs, steps, recorder, timing, on_step);
  }
  progress.finish();

  // Results only after a complete run (a NumericalError above leaves no result files).
  if (n > 0) recorder.write_csv(out_dir / "timeseries.csv");
  io::write_fields_csv(out_dir / "fields.csv", model.grid(), state);
  if (o.save_state) io::save_checkpoint(*o.save_state, state, fingerprint);

  const BuildInfo b = build_info();
  nlohmann::json inputs_json;
  if (o.inputs) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < inputs.times_s.size(); ++r) {
      auto row = commands_json(inputs.commands[r]);
      row["t_s"] = inputs.times_s[r];
      rows.push_back(row);
    }
    inputs_json = {{"kind", "schedule"}, {"file", *o.inputs}, {"rows", rows}};
  } else {
    inputs_json = commands_json(inputs.commands.front());
    inputs_json["kind"] = "constant";
  }
  double mean_step = 0, max_step = 0;
  for (double t : timing.step_s) mean_step += t, max_step = std::max(max_step, t);
  if (!timing.step_s.empty()) mean_step /= static_cast<double>(timing.step_s.size());
  nlohmann::json summary = {
      {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type},
                 {"compiler", b.compiler}}},
      {"machine", {{"cpu", cpu_model()}, {"logical_cores", logical_cores()}}},
      {"case_file", o.case_file},
      {"case", io::case_to_json(config)},
      {"run", {{"start_time_s", start_time}, {"end_time_s", state.time_s}, {"steps", steps},
               {"duration_s", o.duration_s}, {"inputs", inputs_json},
               {"load_state", o.load_state ? nlohmann::json(*o.load_state) : nlohmann::json()},
               {"save_state", o.save_state ? nlohmann::json(*o.save_state) : nlohmann::json()}}},
      {"solver_backend", std::string(model.solver_name())},
      {"timing", {{"wall_s", timing.total_s}, {"median_step_s", timing.median_step_s()},
                  {"mean_step_s", mean_step}, {"max_step_s", max_step}}},
      {"final", {{"t_s", state.time_s}, {"P_total_W", last.total_power()}, {"P_W", last.power},
                 {"U_ms", last.rotor_u}}},
  };
  io::write_json(out_dir / "summary.json", summary);
  if (!o.quiet) {
    std::fprintf(stderr, "wflab run: %ld steps in %.2f s (median %.3f ms/step), final P = %.6g W -> %s\n",
                 steps, timing.total_s, 1e3 * timing.median_step_s(), last.total_power(), o.out_dir.c_str());
  }
  return 0;
}

}  // namespace wflab::cli
