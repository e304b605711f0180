// `wflab bench --scenario NAME`: the controllers through a wind scenario (cases/scenarios/):
// a greedy spin-up at the case's constant inflow, then greedy, SFO, ESC and AMPC-RTI one after
// another from it, each a normal run folder under OUT/<label>/ with the scenario's inflow
// (moved to start at the end of the spin-up); OUT/scenario_results.{json,md} with the energy
// over the scenario against greedy, the gain in each quarter, and SFO's recovery after the wind
// stops changing; with the quasi-static optimum (scenario_optimum.cpp) each run's energy and
// tracking error against it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "scenario_optimum.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct ScenarioRun {
  std::string label;
  std::string controller;
  std::vector<std::string> set;
};

// The controllers of the paper with the bench's settings (the default `make bench` rows).
std::vector<ScenarioRun> scenario_plan() {
  return {{"greedy", "greedy", {}}, {"sfo", "sfo", {}}, {"esc", "esc", {}}, {"ampc_rti", "ampc_rti", {}}};
}

std::string scenario_path(const std::string& name, const std::string& case_file) {
  if (name.find('/') != std::string::npos || name.ends_with(".yaml")) return name;
  return (fs::path(case_file).parent_path() / "scenarios" / (name + ".yaml")).string();
}

std::vector<double> column(const io::TimeseriesRecorder& rec, const std::string& name) {
  const auto names = rec.column_names();
  const auto c = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  std::vector<double> v(rec.n_rows());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = rec.row(k)[c];
  return v;
}

double sum(const std::vector<double>& v, std::size_t a, std::size_t b) {
  double s = 0;
  for (std::size_t k = a; k < b; ++k) s += v[k];
  return s;
}

std::string fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "—";
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}
}  // namespace

int scenario_bench_command(const BenchOptions& o) {
  const Stopwatch wall;
  const io::CaseConfig config = load_case(o.case_file);
  const std::string spath = scenario_path(*o.scenario, o.case_file);
  const io::Scenario sc = io::load_scenario_file(spath);
  const double dt = config.model.dt;
  std::vector<ConfigIssue> issues;
  if (config.model.turbines.empty()) issues.push_back({"--case", o.case_file, "a case with at least one turbine"});
  for (const auto& d : o.debug_damage) issues.push_back({"--debug-damage", d, "only without --scenario"});
  if (!config.model.inflow_schedule.empty())
    issues.push_back({"--case", o.case_file, "a case with a constant inflow (the scenario brings the schedule)"});
  long spin_steps = 0, steps = 0;
  try {
    spin_steps = harness::steps_for(o.spinup_s, dt, "--spinup");
    steps = harness::steps_for(std::max(1.0, std::round(sc.duration_s * o.duration_scale / dt)) * dt, dt, "duration_s");
  } catch (const ConfigError& e) {
    issues.insert(issues.end(), e.issues().begin(), e.issues().end());
  }
  std::vector<ScenarioRun> plan;
  std::vector<std::string> labels;
  for (const auto& r : scenario_plan()) labels.push_back(r.label);
  for (const auto& l : o.only)
    if (std::find(labels.begin(), labels.end(), l) == labels.end()) {
      const std::string hint = did_you_mean(l, labels);
      issues.push_back({"--only", l, "with --scenario one of " + join_names(labels) + (hint.empty() ? "" : "; " + hint)});
    }
  for (const auto& r : scenario_plan())
    if (r.label == "greedy" || o.only.empty() || std::find(o.only.begin(), o.only.end(), r.label) != o.only.end())
      plan.push_back(r);  // greedy always: it is the reference
  if (!o.durations.empty()) issues.push_back({"--duration", o.durations.front(), "not with --scenario (the scenario sets the length; --duration-scale scales it)"});
  for (auto& i : check_scenario_optimum(o, static_cast<double>(steps) * dt)) issues.push_back(std::move(i));
  if (!issues.empty()) throw ConfigError(issues);

  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw IoError(o.out_dir, "the output folder cannot be created (" + (ec ? ec.message() : std::string("not a folder")) + ")");

  // (a) the greedy spin-up at the case's constant inflow.
  const std::size_t total = plan.size() + 1;
  if (!o.quiet) std::fprintf(stderr, "[1/%zu] spinup: greedy from uniform flow (%g s) ...\n", total, o.spinup_s);
  model::FlowState start;
  {
    harness::RunRequest req;
    req.config = config;
    req.case_file = o.case_file;
    req.controller_name = "greedy";
    req.compare_with_greedy = false;
    req.steps = spin_steps;
    req.out_dir = out / "spinup";
    req.save_state = out / "spinup" / "state.ckp";
    control::Settings s("greedy");
    auto g = control::make_controller("greedy", s);
    start = harness::run_case(req, *g).final_state;
  }

  // (b) the quasi-static optimum along the scenario's wind (scenario_optimum.cpp).
  const auto optimum = run_scenario_optimum(config, sc, static_cast<double>(steps) * dt, o, out);

  // (c) every controller through the scenario, from the spin-up's state.
  io::CaseConfig scenario_case = config;
  scenario_case.model.inflow_schedule = sc.inflow_from(start.time_s);
  json runs = json::array();
  std::vector<double> greedy_p;
  const double t_change_end = sc.inflow.points.back().t_s;  // after it the wind holds
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& r = plan[i];
    if (!o.quiet)
      std::fprintf(stderr, "[%zu/%zu] %s: %s through %s (%ld s) ...\n", i + 2, total, r.label.c_str(), r.controller.c_str(),
                   sc.name.c_str(), steps);
    control::Settings s(r.controller);
    io::apply_overrides(s, r.set, r.controller);
    auto c = control::make_controller(r.controller, s);
    harness::RunRequest req;
    req.config = scenario_case;
    req.case_file = o.case_file;
    req.controller_name = r.controller;
    req.compare_with_greedy = false;  // greedy is its own run here, once
    req.steps = steps;
    req.start_state = start;
    req.perturb.faults = sc.faults;  // the scenario's events (a trip), the same for every controller
    req.out_dir = out / r.label;
    req.run_meta = {{"scenario", sc.name}, {"scenario_file", spath}, {"load_state", (out / "spinup" / "state.ckp").string()}};
    json row = {{"label", r.label}, {"controller", r.controller}, {"overrides", r.set}};
    const Stopwatch rw;
    try {
      const auto res = harness::run_case(req, *c);
      const auto p = column(res.timeseries, "P_total_W");
      const auto upd = column(res.timeseries, "update_s");
      if (r.label == "greedy") greedy_p = p;
      row["status"] = "ok";
      row["energy_MWh"] = harness::energy_mwh(p, dt);
      row["update_s_median"] = harness::median(upd);
      row["R_max"] = harness::real_time_ratio_summary(upd, dt).r_max;
      row["P_last_step_W"] = p.back();
      row["max_abs_yaw_deg"] = res.summary.bounds.max_abs_yaw_deg;
      row["loads"] = harness::to_json(*res.summary.loads);
      if (optimum) row["vs_quasi_static_optimum"] = tracking_json(*optimum, res.timeseries, dt);
      if (!greedy_p.empty()) {
        const double eg = sum(greedy_p, 0, greedy_p.size());
        row["energy_gain_pct"] = 100.0 * (sum(p, 0, p.size()) / eg - 1.0);
        json quarters = json::array();
        for (int q = 0; q < 4; ++q) {
          const std::size_t a = p.size() * static_cast<std::size_t>(q) / 4, b = p.size() * static_cast<std::size_t>(q + 1) / 4;
          quarters.push_back(100.0 * (sum(p, a, b) / sum(greedy_p, a, b) - 1.0));
        }
        row["gain_pct_by_quarter"] = quarters;
        // Recovery: from the end of the wind change, the time until the gain over greedy (100 s means)
        // stays within 2 percentage points of its value over the last 100 s.
        const std::size_t w = std::min<std::size_t>(100, p.size());
        const double final_gain = 100.0 * (sum(p, p.size() - w, p.size()) / sum(greedy_p, p.size() - w, p.size()) - 1.0);
        const auto from = static_cast<std::size_t>(std::clamp(t_change_end / dt, 0.0, static_cast<double>(p.size())));
        std::size_t settled = p.size();
        for (std::size_t k = p.size(); k-- > from + w;) {
          const double g = 100.0 * (sum(p, k - w, k) / sum(greedy_p, k - w, k) - 1.0);
          if (std::abs(g - final_gain) > 2.0) break;
          settled = k - w;
        }
        row["final_gain_pct"] = final_gain;
        const bool reference = r.label == "greedy";  // its gain over itself is 0 throughout
        row["recovery_after_change_s"] =
            !reference && settled < p.size() ? json(static_cast<double>(settled - from) * dt) : json();
      }
    } catch (const NumericalError& e) {
      row["status"] = "failed";
      row["error"] = e.what();
    }
    row["wall_s"] = rw.seconds();
    runs.push_back(row);
  }

  const BuildInfo b = build_info();
  json results = {{"scenario", {{"name", sc.name}, {"description", sc.description}, {"file", spath}, {"duration_s", static_cast<double>(steps) * dt},
                                {"starts_at_s", start.time_s}, {"wind_holds_after_s", t_change_end}}},
                  {"case_file", o.case_file}, {"spinup_s", o.spinup_s},
                  {"machine", {{"cpu", cpu_model()}, {"logical_cores", logical_cores()}}},
                  {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type}}},
                  {"runs", runs}, {"wall_s", wall.seconds()}};
  if (optimum) results["quasi_static_optimum"] = optimum->summary;
  io::write_json(out / "scenario_results.json", results);
  std::ostringstream md;
  md << "# Scenario `" << sc.name << "`: " << sc.description << "\n\n"
     << "Case `" << o.case_file << "`, greedy spin-up " << o.spinup_s << " s, then " << static_cast<double>(steps) * dt
     << " s of the scenario (the wind holds after " << t_change_end << " s). wflab " << b.version << " (" << b.git_commit
     << "), " << cpu_model() << ". Command: `wflab bench --case " << o.case_file << " --scenario " << *o.scenario << "`.\n\n"
     << "| run | energy [MWh] | vs greedy | gain 1st / 2nd / 3rd / 4th quarter [%] | final gain [%] | recovery after the change [s] | max yaw [deg] "
        "| farm DEL thrust [kN] | farm DEL moment [MN m] | yaw travel [deg] | yaw reversals | yaw duty [%] | C'_T travel "
        "| update median [s] | R_max |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    if (r["status"] != "ok") {
      md << "| " << r["label"].get<std::string>() << " | failed: " << r["error"].get<std::string>() << " |||||||\n";
      continue;
    }
    std::string q;
    if (r.contains("gain_pct_by_quarter"))
      for (std::size_t i = 0; i < 4; ++i) q += (i ? " / " : "") + fmt(r["gain_pct_by_quarter"][i].get<double>(), 3);
    md << "| " << r["label"].get<std::string>() << " | " << fmt(r["energy_MWh"].get<double>(), 5) << " | "
       << (r.contains("energy_gain_pct") ? fmt(r["energy_gain_pct"].get<double>(), 3) + " %" : "") << " | " << q << " | "
       << (r.contains("final_gain_pct") ? fmt(r["final_gain_pct"].get<double>(), 3) : "") << " | "
       << (r.contains("recovery_after_change_s") && !r["recovery_after_change_s"].is_null() ? fmt(r["recovery_after_change_s"].get<double>())
                                                                                              : "—")
       << " | " << fmt(r["max_abs_yaw_deg"].get<double>(), 3) << " | ";
    const json& lf = r["loads"]["farm"];
    md << fmt(lf["del_thrust_N"].get<double>() / 1e3, 4) << " | " << fmt(lf["del_moment_Nm"].get<double>() / 1e6, 4) << " | "
       << fmt(lf["yaw_travel_deg"].get<double>(), 4) << " | " << lf["yaw_reversals"].get<long>() << " | "
       << fmt(100 * lf["yaw_duty"].get<double>(), 3) << " | " << fmt(lf["ct_travel"].get<double>(), 3) << " | "
       << fmt(r["update_s_median"].get<double>(), 3) << " | "
       << fmt(r["R_max"].get<double>(), 3) << " |\n";
  }
  md << "\nEnergy: Σ P_total·dt over the scenario. Quarters: the scenario in four equal parts, energy against greedy's "
        "in the same part. Recovery: from the end of the wind change, the time until the gain over greedy (100 s means) "
        "stays within 2 percentage points of its last-100-s value (— if never, or for greedy itself). Loads: farm "
        "totals of summary.json's loads (docs/outputs.md): DELs of the thrust and of the tower-base moment proxy by rainflow "
        "counting, m = 4, N_eq = the scenario's length in seconds; yaw travel Σ|Δγ|; yaw duty: share of steps moving more "
        "than 0.01 deg.\n";
  md << render_tracking_markdown(results);
  write_file_atomically(out / "scenario_results.md", md.str());
  if (!o.quiet) std::fprintf(stderr, "wflab bench --scenario %s: %.1f s -> %s\n", sc.name.c_str(), wall.seconds(), (out / "scenario_results.md").c_str());
  for (const auto& r : runs)
    if (r["status"] != "ok") return 3;
  return 0;
}

}  // namespace wflab::cli
