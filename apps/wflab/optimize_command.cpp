// `wflab optimize`: the best steady inputs of a case (optim::optimize, docs/optimum.md), with
// OUT/optimum.json, OUT/fields.csv (the steady field at the optimum) and OUT/optimum.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "commands.hpp"
#include "commands_file.hpp"
#include "wflab/control/controller.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/harness/run_summary.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/optim/steady_optimizer.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

template <class E>
E parse_choice(const std::string& key, const std::string& value, const std::vector<std::string>& names) {
  const auto it = std::find(names.begin(), names.end(), value);
  if (it == names.end()) {
    const std::string hint = did_you_mean(value, names);
    throw ConfigError(key, value, "one of " + join_names(names) + (hint.empty() ? "" : "; " + hint));
  }
  return static_cast<E>(it - names.begin());
}

nlohmann::json json_number(double v) { return v; }

nlohmann::json commands_json(const model::TurbineCommands& q) {
  nlohmann::json yaw = nlohmann::json::array();
  for (double g : q.yaw) yaw.push_back(g * kRadToDeg);
  return {{"ct", q.ct_prime}, {"yaw_deg", yaw}};
}

// ∇f in the units a reader checks: per unit C'_T and per degree.
nlohmann::json gradient_json(const Eigen::VectorXd& g, std::size_t n) {
  std::vector<double> ct(n), yaw(n);
  for (std::size_t t = 0; t < n; ++t) {
    ct[t] = g[static_cast<Eigen::Index>(t)];
    yaw[t] = g[static_cast<Eigen::Index>(n + t)] * kDegToRad;
  }
  return {{"ct", ct}, {"yaw_deg", yaw}};
}

/// The options as the optimizer takes them, every one checked.
struct Checked {
  io::CaseConfig config;
  optim::Objective objective;
  optim::Algorithm algorithm;
  optim::CostWeights weights;
  nlohmann::json mu_yaw_per_deg2;  ///< SFO's weight as its settings give it (for optimum.json)
};

/// Everything the user gave, checked before anything runs or is written; SFO's cost weights are
/// the sfo controller's settings (defaults, --sfo-config, --set), read by the controller's own
/// reader so that they mean exactly what they mean there.
/// @throws ConfigError naming the first bad option
Checked checked_options(const OptimizeOptions& o) {
  io::CaseConfig config = load_case(o.case_file);
  if (config.model.turbines.empty()) throw ConfigError("--case", o.case_file, "a case with at least one turbine");
  if (!config.model.inflow_schedule.empty())
    throw ConfigError("--case", o.case_file, "a case with a constant inflow (no inflow.schedule): a steady state needs one");
  const auto objective = parse_choice<optim::Objective>("--objective", o.objective, {"power", "sfo_cost"});
  const auto algorithm = parse_choice<optim::Algorithm>("--algorithm", o.algorithm, {"lbfgs", "slsqp", "mma"});
  if (o.starts < 1 + static_cast<long>(o.start_files.size()) || o.starts > 1000)
    throw ConfigError("--starts", std::to_string(o.starts),
                      "a number of starts in [" + std::to_string(1 + o.start_files.size()) +
                          ", 1000] (greedy, each --start, then random ones)");
  if (o.verify_steps < 0) throw ConfigError("--verify-steps", std::to_string(o.verify_steps), "a number of steps >= 0");
  if (o.max_time_steps < 0) throw ConfigError("--max-time-steps", std::to_string(o.max_time_steps), "a number of steps >= 0");
  if (o.threads && (*o.threads < 1 || *o.threads > 256))
    throw ConfigError("--threads", std::to_string(*o.threads), "a number of threads in [1, 256]");
  if (o.max_evaluations < 2 || o.max_evaluations > 100000)
    throw ConfigError("--max-evaluations", std::to_string(o.max_evaluations), "an integer in [2, 100000]");
  control::Settings settings = o.sfo_config ? io::load_controller_settings(*o.sfo_config, "sfo") : control::Settings("sfo");
  io::apply_overrides(settings, o.set, "sfo");
  const control::Sfo sfo(settings);
  settings.finish();
  optim::CostWeights weights;
  weights.p_ref_w = sfo.coefficients().p_ref_w;
  weights.mu = sfo.coefficients().mu;
  weights.mu_yaw = sfo.coefficients().mu_yaw;
  return {std::move(config), objective, algorithm, weights, sfo.config_json()["mu_yaw_per_deg2"]};
}

/// The starts: greedy, each --start file's inputs, then seeded random ones in the bounds.
/// @throws ConfigError if a --start file cannot be read as n turbines' inputs
std::vector<optim::Start> starts_of(const OptimizeOptions& o, std::size_t n, const control::Bounds& bounds) {
  std::vector<optim::Start> starts;
  starts.push_back({"greedy", model::TurbineCommands::uniform(n, 2.0, 0.0)});
  for (const std::string& f : o.start_files) {
    NamedCommands c = read_commands_file("--start", f, n);
    starts.push_back({std::move(c.name), std::move(c.q)});
  }
  for (const optim::Start& s : optim::random_starts(static_cast<std::size_t>(o.starts) - starts.size(), o.seed, bounds,
                                                    starts.front().q))
    starts.push_back(s);
  return starts;
}

/// The wall times and counts summed over the starts (optimum.json's "timing").
struct Totals {
  std::vector<double> all_solves;  ///< every steady solve's wall time [s]
  long evaluations = 0;
  double search_s = 0, reachability_s = 0, steady_solves_s = 0, failed_solves_s = 0, gradients_s = 0, time_stepping_s = 0;
};

/// optimum.json's row of one start; its times are added to `totals`.
nlohmann::json start_json(const optim::StartResult& r, std::size_t n, Totals& totals) {
  totals.all_solves.insert(totals.all_solves.end(), r.solve_seconds.begin(), r.solve_seconds.end());
  totals.evaluations += r.evaluations;
  nlohmann::json j = {{"name", r.name},
                      {"initial", commands_json(r.initial)},
                      {"initial_farm_power_w", r.initial_farm_power_w},
                      {"initial_cost", r.initial_cost},
                      {"ok", r.ok},
                      {"nlopt_status", r.nlopt_status},
                      {"evaluations", r.evaluations},
                      {"evaluations_without_steady_state", r.failed_evaluations},
                      {"first_evaluation_failure", r.first_failure},
                      {"kkt_residual_initial", r.kkt_initial},
                      {"reachable", r.reachable},
                      {"time_stepped_farm_power_w", r.time_stepped_farm_power_w ? json_number(*r.time_stepped_farm_power_w) : nlohmann::json()},
                      {"reachability_note", r.verify_note}};
  if (r.ok) {
    j["best"] = commands_json(r.best);
    j["farm_power_w"] = r.farm_power_w;
    j["power_w"] = r.power_w;
    j["cost"] = r.cost;
    j["objective"] = r.objective;
    j["kkt_residual"] = r.kkt;
    j["gradient"] = gradient_json(r.gradient, n);
    j["reachability_checks"] = r.reachability_checks;
    if (r.has_reachable_best) {
      j["reachable_best"] = commands_json(r.reachable_best);
      j["reachable_best"]["farm_power_w"] = r.reachable_farm_power_w;
      j["reachable_best"]["cost"] = r.reachable_cost;
      j["reachable_best"]["objective"] = r.reachable_objective;
      j["reachable_best"]["kkt_residual"] = r.reachable_kkt;
    }
  } else {
    j["failure"] = r.failure;
  }
  // Wall times (the only entries that differ between two runs of the same command).
  double solves_s = 0.0;
  for (double t : r.solve_seconds) solves_s += t;
  j["timing"] = {{"seconds", r.seconds},
                 {"search_s", r.search_seconds},
                 {"reachability_s", r.reachability_seconds},
                 {"steady_solves_s", solves_s},
                 {"steady_solve_ms_median", 1e3 * harness::median(r.solve_seconds)},
                 {"failed_steady_solves_s", r.failed_solve_seconds},
                 {"gradients_s", r.gradient_seconds},
                 {"reachability_time_stepping_s", r.time_step_seconds}};
  totals.search_s += r.search_seconds;
  totals.reachability_s += r.reachability_seconds;
  totals.steady_solves_s += solves_s;
  totals.failed_solves_s += r.failed_solve_seconds;
  totals.gradients_s += r.gradient_seconds;
  totals.time_stepping_s += r.time_step_seconds;
  return j;
}

double max_abs_yaw_deg(const model::TurbineCommands& q) {
  double m = 0;
  for (double g : q.yaw) m = std::max(m, std::abs(g) * kRadToDeg);
  return m;
}

/// The optimum as optimum.json and the summary line give it: the best reachable point (written as
/// fields.csv) or, if none, the best steady state.
struct Best {
  const optim::Evaluation& e;
  bool have_reachable;
  const optim::StartResult& from;  ///< the start it came from
  double kkt;                      ///< its KKT residual in the objective's units
  double f_scale;                  ///< |objective| (1 if 0): kkt / f_scale is the relative residual
  double p_greedy_w;               ///< greedy's steady farm power [W]
  double gain_pct(double p) const { return p_greedy_w > 0 ? 100.0 * (p - p_greedy_w) / p_greedy_w : 0.0; }
};

Best best_of(const optim::OptimumResult& res, const optim::OptimizerOptions& opts) {
  const optim::Evaluation& e = res.best;
  const bool have_reachable = res.best_reachable_start.has_value();
  const optim::StartResult& from = have_reachable ? res.starts[*res.best_reachable_start] : res.starts[res.best_start];
  const double kkt = optim::kkt_residual(e.q, e.gradient, opts.bounds, opts.free);
  // The greedy start's first evaluation is greedy's steady state (starts[0] is greedy).
  return {e, have_reachable, from, kkt, std::abs(e.objective) > 0 ? std::abs(e.objective) : 1.0,
          res.starts.front().initial_farm_power_w};
}

/// optimum.json's "best" (the point of fields.csv) and "best_steady_state_any" (the best start's
/// own optimum, reachable or not).
nlohmann::json best_json(const Best& b, std::size_t n) {
  nlohmann::json j = commands_json(b.e.q);
  j.update({{"start", b.from.name},
            {"reachable", b.have_reachable},
            {"kind", !b.have_reachable  ? "best steady state; not reached by the time stepping"
                     : b.from.reachable ? "the start's local optimum (stationary: see kkt_residual)"
                                        : "the last reachable point of the start's path (where the reachable "
                                          "steady states end; not stationary)"},
            {"farm_power_w", b.e.farm_power_w},
            {"power_w", b.e.power_w},
            {"cost", b.e.cost},
            {"objective", b.e.objective},
            {"gain_over_greedy_pct", b.gain_pct(b.e.farm_power_w)},
            {"max_abs_yaw_deg", max_abs_yaw_deg(b.e.q)},
            {"kkt_residual", b.kkt},
            {"kkt_residual_relative", b.kkt / b.f_scale},
            {"gradient", gradient_json(b.e.gradient, n)},
            {"steady_residual", b.e.report.residual}});
  return j;
}

nlohmann::json best_any_json(const optim::StartResult& best, const Best& b) {
  nlohmann::json j = commands_json(best.best);
  j.update({{"start", best.name},
            {"reachable", best.reachable},
            {"reachability_note", best.verify_note},
            {"farm_power_w", best.farm_power_w},
            {"cost", best.cost},
            {"objective", best.objective},
            {"gain_over_greedy_pct", b.gain_pct(best.farm_power_w)},
            {"max_abs_yaw_deg", max_abs_yaw_deg(best.best)},
            {"kkt_residual", best.kkt}});
  return j;
}

/// optimum.json: the build, the case, the problem's definitions, greedy, the best point, every start, the times.
nlohmann::json optimum_document(const OptimizeOptions& o, const Checked& c, const optim::OptimumResult& res,
                                const optim::OptimizerOptions& opts, const Best& best, nlohmann::json starts,
                                const Totals& totals) {
  const std::size_t n = c.config.model.turbines.size();
  const BuildInfo b = build_info();
  const control::Bounds& bounds = opts.bounds;
  return {
      {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type}, {"compiler", b.compiler}}},
      {"case_file", o.case_file},
      {"case", io::case_to_json(c.config)},
      {"objective", o.objective},
      {"objective_definition", c.objective == optim::Objective::power
                                   ? "minimise -(farm power) [W] of the steady state"
                                   : "minimise J = ((P - P_ref)/P_ref)^2 + mu |ct|^2 + mu_yaw |yaw_deg|^2 of the steady state "
                                     "(controllers.md 1.1)"},
      {"sfo_cost_weights", {{"p_ref_w", c.weights.p_ref_w}, {"mu", c.weights.mu}, {"mu_yaw_per_deg2", c.mu_yaw_per_deg2}}},
      {"algorithm", o.algorithm},
      {"bounds", {{"ct_min", bounds.ct_min}, {"ct_max", bounds.ct_max}, {"yaw_min_deg", bounds.yaw_min * kRadToDeg},
                  {"yaw_max_deg", bounds.yaw_max * kRadToDeg}}},
      {"seed", o.seed},
      {"reachability_definition",
       "a point is reachable when time-stepping the model verify_steps steps from greedy's steady state with its inputs "
       "held neither diverges nor ends elsewhere (settled to 1e-6 over the last 100 steps, within 1e-4 of the steady power)"},
      {"verify_steps", o.verify_steps},
      {"kkt_residual_definition",
       "max over the inputs of |projected gradient of the objective| x (bound width), in the objective's units (W for power); "
       "at a bound only the component pointing into the box counts; _relative: divided by |objective|"},
      {"greedy", {{"farm_power_w", best.p_greedy_w}, {"cost", res.starts.front().initial_cost}, {"power_w", nlohmann::json()}}},
      {"best", best_json(best, n)},
      {"best_steady_state_any", best_any_json(res.starts[res.best_start], best)},
      {"starts", std::move(starts)},
      {"timing", {{"total_s", res.seconds},
                  {"threads", opts.threads},
                  {"starts_search_s", totals.search_s},
                  {"starts_reachability_s", totals.reachability_s},
                  {"steady_solves_s", totals.steady_solves_s},
                  {"failed_steady_solves_s", totals.failed_solves_s},
                  {"gradients_s", totals.gradients_s},
                  {"reachability_time_stepping_s", totals.time_stepping_s},
                  {"evaluations", totals.evaluations},
                  {"steady_solves", totals.all_solves.size()},
                  {"steady_solve_ms_median", 1e3 * harness::median(totals.all_solves)},
                  {"steady_solve_ms_max", totals.all_solves.empty() ? 0.0
                                                                    : 1e3 * *std::max_element(totals.all_solves.begin(),
                                                                                              totals.all_solves.end())}}},
  };
}

/// The summary line on stderr, each failed start and each start that ends where the time stepping
/// does not go, and a warning when no point is reachable.
void print_outcome(const OptimizeOptions& o, const optim::OptimumResult& res, const Best& b, const Totals& totals) {
  std::fprintf(stderr,
               "wflab optimize: %zu starts, %ld evaluations in %.2f s (median steady solve %.1f ms); best %s from %s: "
               "P = %.6g W (%+.2f %% over greedy), J = %.6g, KKT residual %.3g (relative %.3g) -> %s\n",
               res.starts.size(), totals.evaluations, res.seconds, 1e3 * harness::median(totals.all_solves),
               b.have_reachable ? "reachable point" : "(unreachable) steady state", b.from.name.c_str(), b.e.farm_power_w,
               b.gain_pct(b.e.farm_power_w), b.e.cost, b.kkt, b.kkt / b.f_scale, o.out_dir.c_str());
  for (const optim::StartResult& r : res.starts) {
    if (!r.ok) std::fprintf(stderr, "wflab optimize: start %s failed: %s\n", r.name.c_str(), r.failure.c_str());
    else if (r.verified && !r.reachable)
      std::fprintf(stderr, "wflab optimize: start %s ends at a steady state the time stepping does not reach (%s): P = %.6g W\n",
                   r.name.c_str(), r.verify_note.c_str(), r.farm_power_w);
  }
  if (!b.have_reachable)
    std::fprintf(stderr, "wflab optimize: warning: no reachable point found; the best steady state is not reachable\n");
}
}  // namespace

int optimize_command(const OptimizeOptions& o) {
  const Checked c = checked_options(o);  // everything the user gave, before anything runs or is written
  const std::size_t n = c.config.model.turbines.size();
  const control::Bounds bounds;  // the paper's (controllers.md §0), the controllers' bounds
  const std::vector<optim::Start> starts = starts_of(o, n, bounds);
  fs::create_directories(o.out_dir);

  model::SteadyOptions steady_options;  // a trial point whose pseudo-transient phase needs more is a barrier
  steady_options.max_time_steps = o.max_time_steps;
  optim::SteadyObjective steady(c.config.model, c.config.solver, c.objective, c.weights, steady_options);
  optim::OptimizerOptions opts;
  opts.algorithm = c.algorithm;
  opts.bounds = bounds;
  opts.max_evaluations = static_cast<int>(o.max_evaluations);
  opts.verify_steps = o.verify_steps;
  // Default: one thread per core, at most one per start (the result does not depend on it).
  const long cores = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  opts.threads = static_cast<int>(std::min(o.threads.value_or(cores), static_cast<long>(starts.size())));
  if (!o.quiet)
    std::fprintf(stderr, "wflab optimize: %zu starts on %d thread%s, objective %s, NLopt %s ...\n", starts.size(),
                 opts.threads, opts.threads == 1 ? "" : "s", o.objective.c_str(), o.algorithm.c_str());
  const optim::OptimumResult res = optim::optimize(steady, starts, opts);

  Totals totals;  // summed by start_json over the rows
  nlohmann::json per_start = nlohmann::json::array();
  for (const optim::StartResult& r : res.starts) per_start.push_back(start_json(r, n, totals));
  const Best best = best_of(res, opts);
  const nlohmann::json doc = optimum_document(o, c, res, opts, best, std::move(per_start), totals);
  io::write_fields_csv(fs::path(o.out_dir) / "fields.csv", steady.model().grid(), best.e.state);
  io::write_json(fs::path(o.out_dir) / "optimum.json", doc);
  if (!o.quiet) print_outcome(o, res, best, totals);
  if (!o.no_figure) {
    const int rc = run_plots_script({"--optimum", o.out_dir});
    if (rc != 0 && !o.quiet)
      std::fprintf(stderr, "wflab optimize: the figure was not drawn (plots.py exit %d); the results are written\n", rc);
  }
  return 0;
}

}  // namespace wflab::cli
