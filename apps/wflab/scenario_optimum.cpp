// The quasi-static optimum of `wflab bench --scenario` (issue 25 item 4, docs/farms-and-wind.md):
// the steady optimum of the farm power and of SFO's cost J at waypoints of the scenario's wind
// (optim::track_optima, `wflab optimize`'s steady model and defaults), and how each run follows it.
#include "scenario_optimum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <thread>

#include "report_numbers.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/core/timer.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

const std::vector<optim::Objective> kObjectives{optim::Objective::power, optim::Objective::sfo_cost};

optim::MovingOptimumOptions moving_options(const BenchOptions& o, double duration_s) {
  const OptimizeOptions defaults;  // `wflab optimize`'s
  optim::MovingOptimumOptions m;
  m.duration_s = duration_s;
  m.every_s = o.optimum_every_s;
  m.times_s = o.optimum_at_s;
  m.optimizer.max_evaluations = static_cast<int>(defaults.max_evaluations);
  m.optimizer.verify_steps = defaults.verify_steps;
  return m;
}

using report_numbers::fmt;
using report_numbers::num;
}  // namespace

std::vector<ConfigIssue> check_scenario_optimum(const BenchOptions& o, double duration_s) {
  if (o.no_optimum) return {};
  try {
    (void)optim::waypoint_times(moving_options(o, duration_s));
  } catch (const ConfigError& e) {
    std::vector<ConfigIssue> issues;
    for (ConfigIssue i : e.issues()) {
      if (i.key == "every_s") i.key = "--optimum-every";
      else if (i.key.starts_with("times_s")) i.key = "--optimum-at" + i.key.substr(7);
      else if (i.key == "duration_s") continue;  // the scenario's own check reports it
      issues.push_back(std::move(i));
    }
    return issues;
  }
  return {};
}

std::optional<ScenarioOptimum> run_scenario_optimum(const io::CaseConfig& config, const io::Scenario& sc,
                                                    double duration_s, const BenchOptions& o, const fs::path& out) {
  if (o.no_optimum) return std::nullopt;
  const OptimizeOptions defaults;
  const Stopwatch wall;
  // SFO's cost weights: the bench's SFO run has the default settings.
  const control::Sfo sfo(control::SfoConfig{});
  optim::CostWeights weights;
  weights.p_ref_w = sfo.coefficients().p_ref_w;
  weights.mu = sfo.coefficients().mu;
  weights.mu_yaw = sfo.coefficients().mu_yaw;
  model::SteadyOptions steady;
  steady.max_time_steps = defaults.max_time_steps;
  model::ModelParams params = config.model;
  params.inflow_schedule = sc.inflow;  // times from the start of the scenario
  const int threads = static_cast<int>(std::clamp<long>(static_cast<long>(std::thread::hardware_concurrency()), 1, 2));
  optim::MovingOptimumOptions m = moving_options(o, duration_s);
  // One check thread: the second (the J chain's thread, once it ends, checking the power chain's
  // bisection points beside it; the results do not depend on it) was measured slower on the
  // shared machine (359.8 s against 347.0 s wall, docs/farms-and-wind.md "Time"), so it stays an
  // option (optim::OptimizerOptions::check_threads) until it wins a measurement.
  m.optimizer.check_threads = 1;
  if (!o.quiet)
    std::fprintf(stderr, "quasi-static optimum: %zu waypoints, power and sfo_cost on %d thread%s ...\n",
                 optim::waypoint_times(m).size(), threads, threads == 1 ? "" : "s");
  ScenarioOptimum res;
  try {
    res.optima = optim::track_optima(params, config.solver, kObjectives, weights, steady, m, threads);
  } catch (const NumericalError& e) {
    // The controllers' runs do not need it: recorded, and the bench goes on without it.
    res.summary = {{"status", "failed"}, {"error", e.what()}, {"wall_s", wall.seconds()}};
    io::write_json(out / "moving_optimum.json", res.summary);
    if (!o.quiet) std::fprintf(stderr, "quasi-static optimum: failed: %s\n", e.what());
    return res;
  }

  json doc = {{"definition",
               "At each waypoint t the inflow of the scenario at t is held and the case is optimised as `wflab optimize` "
               "does (its steady model, NLopt L-BFGS, --max-evaluations " + std::to_string(defaults.max_evaluations) +
                   ", --max-time-steps " + std::to_string(defaults.max_time_steps) + ", --verify-steps " +
                   std::to_string(defaults.verify_steps) +
                   "; the first waypoint from greedy, every later one from the previous optimum and its steady state; a "
                   "waypoint with the previous one's inflow takes its result). Inputs and steady power linear in time "
                   "between waypoints. The optimum's power is the steady power of its inputs at each moment's wind: a "
                   "bound, not a reachable trajectory (the flow needs minutes to follow; the optimum follows the wind at "
                   "once); a local optimum of the model (optimum.md)."},
              {"scenario", sc.name},
              {"duration_s", duration_s},
              {"every_s", m.times_s.empty() ? json(m.every_s) : json()},
              {"times_s", optim::waypoint_times(m)},
              {"sfo_cost_weights", {{"p_ref_w", weights.p_ref_w}, {"mu", weights.mu}, {"mu_yaw_per_rad2", weights.mu_yaw}}},
              {"threads", threads}};
  json summary = {{"status", "ok"}, {"file", "moving_optimum.json"}, {"waypoints", optim::waypoint_times(m).size()}, {"threads", threads}};
  const double dt = config.model.dt;
  const auto rows = static_cast<std::size_t>(std::llround(duration_s / dt));
  for (const optim::MovingOptimum& mo : res.optima) {
    const std::string name(optim::to_string(mo.objective));
    json wps = json::array();
    for (const optim::Waypoint& w : mo.waypoints) {
      json yaw = json::array();
      for (double g : w.q.yaw) yaw.push_back(g * kRadToDeg);
      wps.push_back({{"t_s", w.t_s},
                     {"inflow_u_ms", w.u},
                     {"inflow_v_ms", w.v},
                     {"ct", w.q.ct_prime},
                     {"yaw_deg", yaw},
                     {"farm_power_w", w.farm_power_w},
                     {"power_w", w.power_w},
                     {"cost", w.cost},
                     {"objective", w.objective},
                     {"kkt_residual", w.kkt},
                     {"reachable", w.reachable},
                     {"kind", w.kind},
                     {"start", w.start},
                     {"same_inflow_as_previous", w.same_inflow_as_previous},
                     {"warm_reference", w.warm_reference},
                     {"restarted_from_first_starts_because", w.restart.empty() ? json() : json(w.restart)},
                     {"evaluations", w.evaluations},
                     {"evaluations_without_steady_state", w.failed_evaluations},
                     {"seconds", w.seconds},
                     {"search_s", w.search_seconds},
                     {"failed_steady_solves_s", w.failed_solve_seconds},
                     {"reachability_s", w.reachability_seconds},
                     {"reachability_checks", w.reachability_checks},
                     {"reachability_checks_run", w.checks_run},
                     {"reachability_steps_at_fixed_point", w.skipped_time_steps}});
    }
    double energy = 0.0;
    for (std::size_t k = 0; k < rows; ++k) energy += mo.farm_power_at(static_cast<double>(k) * dt);
    const double energy_mwh = energy * dt / 3.6e9;
    doc[name] = {{"waypoints", wps}, {"energy_MWh", energy_mwh}, {"seconds", mo.seconds}, {"cpu_s", mo.cpu_seconds}};
    summary[name] = {{"energy_MWh", energy_mwh},
                     {"seconds", mo.seconds},
                     {"cpu_s", mo.cpu_seconds},
                     {"farm_power_w_first", mo.waypoints.front().farm_power_w},
                     {"farm_power_w_last", mo.waypoints.back().farm_power_w}};
  }
  doc["wall_s"] = summary["wall_s"] = wall.seconds();
  io::write_json(out / "moving_optimum.json", doc);
  res.summary = std::move(summary);
  if (!o.quiet)
    std::fprintf(stderr, "quasi-static optimum: %.1f s (power %.1f s, CPU %.1f s; sfo_cost %.1f s, CPU %.1f s) -> %s\n",
                 wall.seconds(), res.optima[0].seconds, res.optima[0].cpu_seconds, res.optima[1].seconds,
                 res.optima[1].cpu_seconds, (out / "moving_optimum.json").c_str());
  return res;
}

json tracking_json(const ScenarioOptimum& optimum, const io::TimeseriesRecorder& ts, double dt) {
  if (optimum.optima.empty()) return json();  // the optimum failed (its summary says why)
  const std::size_t n = ts.n_turbines(), rows = ts.n_rows();
  std::vector<double> p(rows);
  std::vector<std::vector<double>> ct(rows, std::vector<double>(n)), yaw(rows, std::vector<double>(n));
  for (std::size_t k = 0; k < rows; ++k) {
    const auto row = ts.row(k);
    p[k] = row[1];  // P_total_W
    for (std::size_t i = 0; i < n; ++i) {
      ct[k][i] = row[ts.ct_column(i)];
      yaw[k][i] = row[ts.yaw_column(i)];
    }
  }
  json j = json::object();
  for (const optim::MovingOptimum& mo : optimum.optima) {
    const optim::Tracking t = optim::tracking(mo, dt, p, ct, yaw);
    j[std::string(optim::to_string(mo.objective))] = {{"optimum_energy_MWh", t.optimum_energy_wh / 1e6},
                                                     {"energy_pct", t.energy_pct},
                                                     {"energy_pct_by_quarter", t.energy_pct_by_quarter},
                                                     {"power_rms_error_W", t.power_rms_error_w},
                                                     {"power_mean_error_W", t.power_mean_error_w},
                                                     {"ct_rms_error", t.ct_rms_error},
                                                     {"yaw_rms_error_deg", t.yaw_rms_error_deg},
                                                     {"yaw_max_error_deg", t.yaw_max_error_deg}};
  }
  return j;
}

std::string render_tracking_markdown(const json& results) {
  if (!results.contains("quasi_static_optimum") || !results["quasi_static_optimum"].is_object()) return "";
  const json& q = results["quasi_static_optimum"];
  std::ostringstream md;
  if (q.value("status", "") != "ok")
    return "\n## Against the quasi-static optimum\n\n**Failed**: " + q.value("error", std::string()) + "\n";
  md << "\n## Against the quasi-static optimum (`moving_optimum.json`)\n\n"
     << "The steady optimum of the farm power and of SFO's cost J at " << q.value("waypoints", 0)
     << " waypoints of the wind, each warm-started from the previous (`wflab optimize`'s steady model), linear in time "
        "between them ("
     << fmt("%.1f", num(q, "wall_s")) << " s on " << q.value("threads", 1) << " threads; CPU "
     << fmt("%.1f", num(q["power"], "cpu_s")) << " s for the power, " << fmt("%.1f", num(q["sfo_cost"], "cpu_s"))
     << " s for J). Its energy, "
     << fmt("%.4f", num(q["power"], "energy_MWh")) << " MWh (power optimum) and "
     << fmt("%.4f", num(q["sfo_cost"], "energy_MWh"))
     << " MWh (J optimum), is Σ P*(t) dt with P* the optimum's **steady** power at each moment's wind: a bound, not a "
        "reachable trajectory (the flow needs minutes to follow a change; the optimum follows the wind at once).\n\n"
     << "| run | energy vs power optimum [%] | by quarter [%] | vs J optimum [%] | power RMS error vs power optimum [MW] "
        "| C'_T RMS error vs J optimum | yaw RMS error vs J optimum [deg] | yaw RMS error vs power optimum [deg] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results["runs"]) {
    if (r.value("status", "") != "ok" || !r.contains("vs_quasi_static_optimum") || !r["vs_quasi_static_optimum"].is_object())
      continue;
    const json& pw = r["vs_quasi_static_optimum"]["power"];
    const json& jc = r["vs_quasi_static_optimum"]["sfo_cost"];
    std::string quarters;
    for (const auto& v : pw["energy_pct_by_quarter"]) quarters += (quarters.empty() ? "" : " / ") + fmt("%+.1f", v.get<double>());
    md << "| " << r.value("label", "") << " | " << fmt("%+.2f", num(pw, "energy_pct")) << " | " << quarters << " | "
       << fmt("%+.2f", num(jc, "energy_pct")) << " | " << fmt("%.3f", num(pw, "power_rms_error_W") / 1e6) << " | "
       << fmt("%.3f", num(jc, "ct_rms_error")) << " | " << fmt("%.2f", num(jc, "yaw_rms_error_deg")) << " | "
       << fmt("%.2f", num(pw, "yaw_rms_error_deg")) << " |\n";
  }
  md << "\nRMS errors over the scenario's steps and the turbines, against the optimum's interpolated inputs at the "
        "start of each step. The J optimum is a stationary local optimum at every waypoint; the power optimum is, on "
        "cases whose best steady states are not reached by the time stepping (the paper case, optimum.md), the last "
        "reachable point of each waypoint's path, which the next waypoint starts from: it depends on the waypoints "
        "passed before (see `kind` in moving_optimum.json).\n";
  return md.str();
}

}  // namespace wflab::cli
