// `wflab bench`: the paper's benchmark ([BENCH] §4, controllers.md §4–§6) through the CLI's own
// run command. One greedy spin-up from uniform flow, saved as a checkpoint; then every run of
// the plan, one after another (never concurrently, so the per-update times are clean), each from
// that checkpoint; then OUT/results.json and OUT/results.md from the runs' summary.json files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_ampc_design.hpp"
#include "bench_optimum.hpp"
#include "bench_report.hpp"
#include "commands.hpp"
#include "wflab/control/esc.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/number.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/bench_record.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/harness/run_summary.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/io/csv.hpp"
#include "wflab/io/output.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// One run of the benchmark: a controller with the paper's settings or one labelled change.
struct BenchRun {
  std::string label;         ///< also the output folder OUT/<label>/
  std::string controller;    ///< registered controller name
  std::string changes;       ///< what differs from the paper's setup, for the tables
  double duration_s;         ///< run length on the paper case [s] (controllers.md §4)
  std::vector<std::string> set;  ///< controller overrides (key=value)
  std::string paper_method;  ///< the paper's method this run reproduces ("" for a sensitivity run)
  bool by_default = true;    ///< false: runs only when named in --only (keeps `make bench` under 10 min)
  std::string group = "";    ///< --only GROUP runs every run of the group (e.g. ampc_study)
  /// The run diverges by design (a documented sensitivity row, docs/reproducing-the-paper.md): its
  /// numerical failure is its result, reported as such, and does not make `wflab bench` exit 3.
  bool diverges_by_design = false;
};

/// The group of the AMPC study (controllers.md §2.3a; issue 10): `wflab bench --only ampc_study`.
constexpr const char* kAmpcStudy = "ampc_study";
/// --only optimum (and the default bench): the model's steady optimum after the runs (bench_optimum.cpp).
constexpr const char* kOptimum = "optimum";

/// [AMPC-code]'s rule, every candidate of controllers.md §2.3a: one α (in C'_T units α_ν = 4 /
/// max|g̃_ν|, α_γ = α_ν / 16), the no-change freeze (dp_norm 0.002, no shift), the C'_T rate limit
/// 0.4 per step along the horizon, the relaxed first prediction step.
const std::vector<std::string> kAuthorRule = {"step_normalisation=shared", "init_step_ct=4",
                                              "dp_norm=0.002",            "freeze_rule=author",
                                              "ct_rate_limit_per_step=0.4", "prediction_first_step_relaxed=true"};
/// The spec's §2.3 proposal (controllers.md; the ampc_rti defaults before issue 24), every key that
/// differs from the defaults: separate α, δ_ν = 1, δ_γ = 10°, no freeze, no rate limit, unrelaxed
/// first step. The same as cases/controllers/ampc_rti_spec_delta.yaml (tests/cli/test_bench.cpp).
const std::vector<std::string> kSpecDelta = {"step_normalisation=separate", "init_step_ct=1", "init_step_yaw_deg=10",
                                             "dp_norm=0",                   "ct_rate_limit_per_step=0",
                                             "prediction_first_step_relaxed=false"};

/// The author's rule with the settings `flip` replaced (same key) or added.
std::vector<std::string> with(std::vector<std::string> set, const std::vector<std::string>& flip) {
  for (const auto& f : flip) {
    const std::string key = f.substr(0, f.find('='));
    const auto it = std::find_if(set.begin(), set.end(), [&](const std::string& s) { return s.substr(0, s.find('=')) == key; });
    if (it != set.end()) *it = f; else set.push_back(f);
  }
  return set;
}
std::vector<std::string> author_rule_with(const std::vector<std::string>& flip) { return with(kAuthorRule, flip); }
std::vector<std::string> spec_delta_with(const std::vector<std::string>& flip) { return with(kSpecDelta, flip); }

/// The AMPC design study's runs (issue 24 item 4; bench_ampc_design.hpp): 3000 s each from the
/// spin-up, on one thread (the target is R_max < 1 on one core), the author's rule without the
/// freeze (which stops any optimisation after two updates) as the base of every choice.
std::vector<BenchRun> ampc_design_plan() {
  const auto design = [](std::vector<std::string> flip) {
    flip.insert(flip.begin(), {"dp_norm=0", "threads=1"});
    return author_rule_with(flip);
  };
  const auto run = [](std::string label, std::string changes, std::vector<std::string> set, bool in_group = true) {
    return BenchRun{std::move(label), "ampc_rti", std::move(changes), 3000, std::move(set), "", false,
                    in_group ? kAmpcDesign : ""};
  };
  return {
      {kAmpcDesignSfo, "sfo", "SFO, paper settings, 10 000 s (the targets' reference: energy, final power)", 10000, {},
       "", false, kAmpcDesign},
      run(kAmpcDesignAuthor, "the author's rule (the bench's ampc_rti row), one thread", author_rule_with({"threads=1"})),
      run("ampc_design_steady_200_guess", "no freeze, w_T P_ss(q_N) with w_T = 200 s, first plan and shift fill from a local steady optimum",
          design({"terminal_weight=200", "initial_guess=steady_optimum", "shift_fill=initial_guess"})),
      // The same with a guess the flow reaches: SFO's cost J as the terminal cost and as the steady
      // objective of the guess, its optimum checked by 3000 time steps (docs/optimum.md: the power's
      // steady optima of the paper case are unreachable, J's are reached).
      run("ampc_design_j_200_guess_reachable",
          "no freeze, w_T (-P_ref J(q_N)) with w_T = 200 s, first plan and shift fill from the reachable local J optimum",
          design({"terminal_weight=200", "terminal_cost=sfo_cost", "initial_guess=steady_optimum",
                  "initial_guess_objective=sfo_cost", "initial_guess_verify_steps=3000", "shift_fill=initial_guess"})),
      // Not in the group (each takes about 45 min on this machine's loaded cores; the group is what
      // fits the time measured): named with --only.
      run("ampc_design_steady_200", "no freeze, terminal cost w_T P_ss(q_N), w_T = 200 s (= N_p)", design({"terminal_weight=200"}),
          false),
      run("ampc_design_steady_200_nc20", "no freeze, w_T = 200 s, N_c = 20 (inputs held from step 20 to 200)",
          design({"terminal_weight=200", "control_horizon_steps=20"}), false),
      run("ampc_design_no_freeze", "author's rule without the freeze (dp_norm = 0), nothing added", design({}), false),
      run("ampc_design_j_200_guess_reachable_it2", "ampc_design_j_200_guess_reachable with 2 gradient steps per update",
          design({"terminal_weight=200", "terminal_cost=sfo_cost", "initial_guess=steady_optimum",
                  "initial_guess_objective=sfo_cost", "initial_guess_verify_steps=3000", "shift_fill=initial_guess",
                  "iterations_per_update=2"}),
          false),
      run("ampc_design_j_200_guess_reachable_np400", "ampc_design_j_200_guess_reachable with N_p = N_c = 400",
          design({"terminal_weight=200", "terminal_cost=sfo_cost", "initial_guess=steady_optimum",
                  "initial_guess_objective=sfo_cost", "initial_guess_verify_steps=3000", "shift_fill=initial_guess",
                  "horizon_steps=400", "control_horizon_steps=400"}),
          false),
  };
}

/// The benchmark's runs, in the order they run. Run lengths: controllers.md §4.3 (greedy over
/// the longest horizon; ESC ×10 for 20 000 s as in §3.2's account of it).
std::vector<BenchRun> bench_plan() {
  std::ostringstream esc_x10;
  esc_x10 << 10.0 * control::EscConfig{}.gain_yaw;
  std::vector<BenchRun> plan = {
      {"greedy", "greedy", "baseline: C'_T = 2, yaw = 0", 40000, {}, ""},
      {"sfo", "sfo", "paper settings (controller defaults = cases/controllers/sfo.yaml)", 10000, {}, "SFO"},
      {"sfo_step_yaw_3", "sfo", "step_yaw_deg = 3 (the author's SOWFA value; default 10)", 10000, {"step_yaw_deg=3"}, ""},
      {"sfo_wfsim_linear", "sfo",
       "sensitivity = wfsim_linear (K without the terms WFSim's Linearversion drops; docs/optimum.md)", 10000,
       {"sensitivity=wfsim_linear"}, ""},
      {"esc", "esc", "paper settings (controller defaults = cases/controllers/esc.yaml)", 40000, {}, "ESC"},
      {"esc_gain_yaw_x10", "esc", "gain_yaw x10 = " + esc_x10.str() + " (controllers.md §3.2)", 20000,
       {"gain_yaw=" + esc_x10.str()}, ""},
      // The AMPC study's rule (README "AMPC study"): the first candidate, closest to the paper's Eq. (13)
      // first, that completes 1000 s without a fallback. Measured: separate α with δ_γ = 1° diverges
      // at 662 s, the author's rule with separate α needs 80 fallbacks; the author's rule has none.
      {"ampc_rti", "ampc_rti",
       "N_p = N_c = 200, N_r = 1, the author's rule (controllers.md §2.3a: shared α with δ_ν = 4, freeze at dp_norm "
       "0.002, C'_T rate limit 0.4, relaxed first step), chosen by the AMPC study; the controller's defaults",
       1000, {}, "AMPC-RTI"},
      {"ampc_rti_spec_delta", "ampc_rti",
       "sensitivity: the spec's §2.3 proposal, separate α with δ_ν = 1, δ_γ = 10° (diverges)", 1000,
       kSpecDelta, "", true, "", true},
      {"ampc_rti_fixed_step", "ampc_rti",
       "step_rule = fixed (0.05 C'_T, 0.5 deg per update; controllers.md §2.3's alternative, no line search)", 1000,
       spec_delta_with({"step_rule=fixed"}), "", false},
      // Beyond the paper (issue 10 item 4): a terminal reward, w_T = N_p = 200 steps (the steady power
      // of holding the last input counted for one more horizon), on the author's rule without the
      // freeze (which would stop the optimisation after two updates).
      {"ampc_rti_terminal", "ampc_rti",
       "author's rule without the freeze, plus a terminal reward w_T = 200 steps from SFO's steady sensitivity at "
       "the predicted terminal state (beyond the paper)",
       3000, author_rule_with({"dp_norm=0", "terminal_weight=200", "terminal_cost=first_order"}), "", false},
      // The AMPC study: every run 1000 s from the spin-up state, N_p = N_c = 200, N_r = 1 (defaults).
      {"ampc_study_author", "ampc_rti",
       "author's rule: shared α (δ_ν = 4, α_γ = α_ν/16), freeze (dp_norm 0.002), C'_T rate limit 0.4, relaxed first step",
       1000, kAuthorRule, "", false, kAmpcStudy},
      {"ampc_study_author_separate", "ampc_rti",
       "author's rule, separate α: δ_ν = 4, δ_γ = 1° (the author's unused alphai_phi)", 1000,
       author_rule_with({"step_normalisation=separate", "init_step_yaw_deg=1"}), "", false, kAmpcStudy},
      {"ampc_study_author_no_freeze", "ampc_rti", "author's rule without the freeze (dp_norm = 0)", 1000,
       author_rule_with({"dp_norm=0"}), "", false, kAmpcStudy},
      {"ampc_study_author_no_rate_limit", "ampc_rti", "author's rule without the C'_T rate limit", 1000,
       author_rule_with({"ct_rate_limit_per_step=0"}), "", false, kAmpcStudy},
      {"ampc_study_author_unrelaxed", "ampc_rti", "author's rule with unrelaxed first prediction steps", 1000,
       author_rule_with({"prediction_first_step_relaxed=false"}), "", false, kAmpcStudy},
      {"ampc_study_separate_yaw_1deg", "ampc_rti", "separate α, δ_ν = 1, δ_γ = 1° (no freeze, rate limit or relaxation)",
       1000, spec_delta_with({"init_step_yaw_deg=1"}), "", false, kAmpcStudy},
      {"ampc_study_spec_delta", "ampc_rti",
       "spec §2.3 proposal: separate α, δ_ν = 1, δ_γ = 10° (no freeze, rate limit or relaxation)", 1000,
       kSpecDelta, "", false, kAmpcStudy, true},
      {"ampc_study_sfo", "sfo", "SFO, paper settings, over the study's 1000 s (reference curve)", 1000, {}, "", false,
       kAmpcStudy},
  };
  for (auto& r : ampc_design_plan()) plan.push_back(std::move(r));
  // The AMPC design study's pick by its rule (docs/reproducing-the-paper.md, "AMPC design study"):
  // ampc_design_j_200_guess_reachable (3 of the 4 targets), measured in bench/out/ampc_design_c. Not in
  // `make bench` (66 min here).
  for (const auto& r : ampc_design_plan())
    if (r.label == "ampc_design_j_200_guess_reachable")
      plan.push_back({"ampc_rti_best", "ampc_rti", "the AMPC design study's pick (ampc_design_j_200_guess_reachable): " + r.changes,
                      3000, r.set, "", false});
  return plan;
}

std::string text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Steps of `duration_s`, or an issue if it is not a positive whole number of time steps.
long whole_steps(const std::string& key, double duration_s, double dt, std::vector<ConfigIssue>& issues) {
  const double n = duration_s / dt;
  const double r = std::round(n);
  if (!(duration_s > 0) || !std::isfinite(duration_s) || r < 1 || std::abs(n - r) > 1e-9 * std::max(1.0, n)) {
    issues.push_back({key, text(duration_s), "a positive duration in seconds that is a whole number of the case's time "
                                             "steps (dt_s = " + text(dt) + " s)"});
    return 0;
  }
  return static_cast<long>(r);
}

using io::csv::read_column;  // the one CSV reader (io/csv.hpp): IoError (read back) on a damaged cell

/// summary.json of a run folder the bench just wrote, read back as a typed record.
/// @throws IoError (read back) if it is missing, not valid JSON or not a run summary of this version.
harness::RunSummary read_summary(const fs::path& dir) {
  try {
    return harness::read_run_summary(dir / "summary.json");
  } catch (const ConfigError& e) {  // the bench's own output, damaged after it was written: not bad input
    throw IoError((dir / "summary.json").string(), e.what(), IoError::Operation::read_back);
  }
}

/// Per-update times of the steps a failed run kept (failed_run_steps_before_failure.csv): how fast
/// the controller was up to the failure. Null without the file or the column.
json before_failure(const fs::path& dir, double dt) {
  const auto t = read_column(dir / "failed_run_steps_before_failure.csv", "update_s");
  if (t.empty()) return nullptr;
  double cum = 0;
  for (double x : t) cum += x;
  std::vector<double> first(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(100, t.size())));
  return {{"steps", t.size()}, {"update_s_median", harness::median(t)}, {"update_s_mean", cum / static_cast<double>(t.size())},
          {"update_s_max", *std::max_element(t.begin(), t.end())}, {"update_s_median_first_100", harness::median(first)},
          {"r_max", harness::real_time_ratio_summary(t, dt).r_max}};
}

/// The AMPC study's numbers of one run (complete or failed) from its per-step CSV: the gain over
/// `p_greedy_w` of the step starting at 50, 100, 250 s after the start, max |yaw|, the fallbacks
/// (updates with base_failures 1: hold the last inputs, 2: greedy, 3: greedy without an
/// optimisation), the updates the freeze held, the per-update median and R_max.
json study_metrics(const fs::path& csv, double p_greedy_w, double dt, std::size_t n_turbines) {
  const auto p = read_column(csv, "P_total_W");
  const auto t = read_column(csv, "update_s");
  const auto failures = read_column(csv, "base_failures");
  const auto frozen = read_column(csv, "frozen");
  json gain_at = json::object();
  for (const double at : {50.0, 100.0, 250.0}) {
    const auto k = static_cast<std::size_t>(std::lround(at / dt));
    gain_at[text(at)] = k < p.size() ? json(100.0 * (p[k] - p_greedy_w) / p_greedy_w) : json();
  }
  double max_yaw = 0;
  for (std::size_t i = 1; i <= n_turbines; ++i)
    for (double y : read_column(csv, "yaw_" + std::to_string(i) + "_deg")) max_yaw = std::max(max_yaw, std::abs(y));
  long level[4] = {0, 0, 0, 0};
  for (double f : failures)
    if (f >= 1 && f <= 3) ++level[static_cast<int>(f)];
  long held = 0;
  for (double f : frozen) held += f > 0 ? 1 : 0;
  return {{"steps", p.size()},
          {"gain_at_pct", gain_at},
          {"max_abs_yaw_deg", max_yaw},
          {"fallbacks", {{"hold", level[1]}, {"greedy", level[2]}, {"greedy_unoptimised", level[3]}}},
          {"updates_frozen", held},
          {"update_s_median", t.empty() ? json() : json(harness::median(t))},
          {"R_max", t.empty() ? json() : json(harness::real_time_ratio_summary(t, dt).r_max)},
          {"P_greedy_W", p_greedy_w}};
}

/// The results.json record of a finished run, from its summary.json.
/// @throws IoError (read back) if summary.json is missing, malformed or not a run summary of this version.
harness::BenchRecord run_record(const BenchRun& run, double duration_s, const fs::path& dir, double wall_s) {
  return harness::BenchRecord::complete(run.label, run.controller, run.changes, run.set,
                                        run.paper_method.empty() ? std::nullopt : std::optional(run.paper_method),
                                        duration_s, dir.filename().string(), wall_s, read_summary(dir));
}

/// Fault injection for the tests (hidden option --debug-damage LABEL=WHAT): damages a finished
/// run's output the way a disk or another process could, before the bench reads it back.
/// "summary": summary.json cut to half its length; "timeseries": the P_total_W cell of the first
/// row of timeseries.csv emptied.
void damage_run_output(const fs::path& dir, const std::string& what) {
  if (what == "diverge") {
    // As a run that fails numerically leaves its folder: the steps before, no summary.
    fs::rename(dir / "timeseries.csv", dir / "failed_run_steps_before_failure.csv");
    fs::remove(dir / "summary.json");
    throw NumericalError(0, std::nan(""), "bench", "fault injected (--debug-damage LABEL=diverge)");
  }
  const fs::path file = dir / (what == "summary" ? "summary.json" : "timeseries.csv");
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (what == "summary") {
    text.resize(text.size() / 2);
  } else {
    const auto row = text.find('\n') + 1;         // the first data row
    const auto a = text.find(',', row) + 1;        // P_total_W, the second column
    text.erase(a, text.find(',', a) - a);
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

void print_line(bool quiet, const char* format, auto... args) {
  if (quiet) return;
  std::fprintf(stderr, format, args...);
  std::fflush(stderr);
}

/// The runs of the plan that this bench runs, in order, each with its length [s].
struct Selection {
  std::vector<BenchRun> runs;
  std::vector<double> durations_s;
};

/// --only: every label (or group) is one of the plan's (check_label adds an issue for one that is
/// not); the selected runs with their lengths scaled by --duration-scale (whole steps, at least one).
Selection select_runs(const BenchOptions& o, const std::vector<BenchRun>& plan, double dt,
                      const std::function<bool(const std::string&, const std::string&)>& check_label) {
  std::vector<std::string> groups;
  for (const auto& r : plan)
    if (!r.group.empty() && std::find(groups.begin(), groups.end(), r.group) == groups.end()) groups.push_back(r.group);
  groups.push_back(kOptimum);  // not a run: `wflab optimize` on the case after the runs
  for (const auto& l : o.only)
    if (std::find(groups.begin(), groups.end(), l) == groups.end()) check_label("--only", l);
  const auto named = [&](const BenchRun& r) {
    return std::find(o.only.begin(), o.only.end(), r.label) != o.only.end() ||
           (!r.group.empty() && std::find(o.only.begin(), o.only.end(), r.group) != o.only.end());
  };
  Selection sel;
  for (const auto& r : plan) {
    if (o.only.empty() ? !r.by_default : !named(r)) continue;
    sel.runs.push_back(r);
    sel.durations_s.push_back(std::max(1.0, std::round(r.duration_s * o.duration_scale / dt)) * dt);
  }
  return sel;
}

/// --duration LABEL=SECONDS: each a label of the plan and a whole number of steps; applied to the
/// selected run of that label. Adds an issue per bad override.
void apply_duration_overrides(const BenchOptions& o, double dt,
                              const std::function<bool(const std::string&, const std::string&)>& check_label,
                              Selection& sel, std::vector<ConfigIssue>& issues) {
  for (const auto& d : o.durations) {
    const auto eq = d.find('=');
    if (eq == std::string::npos) {
      issues.push_back({"--duration", d, "LABEL=SECONDS, e.g. sfo=2000"});
      continue;
    }
    const std::string label = d.substr(0, eq);
    if (!check_label("--duration", label)) continue;
    const auto parsed = parse_finite(d.substr(eq + 1));  // the one number rule (core/number.hpp)
    if (!parsed) {
      issues.push_back({"--duration " + label, d.substr(eq + 1), "a finite number of seconds"});
      continue;
    }
    const double seconds = *parsed;
    if (whole_steps("--duration " + label, seconds, dt, issues) == 0) continue;
    for (std::size_t i = 0; i < sel.runs.size(); ++i)
      if (sel.runs[i].label == label) sel.durations_s[i] = seconds;
  }
}

/// --debug-damage LABEL=WHAT names a run that runs and a damage damage_run_output() knows; the
/// selected controllers' settings build as run_command() will build them. Adds an issue per problem.
void check_damage_and_settings(const BenchOptions& o, const Selection& sel, std::vector<ConfigIssue>& issues) {
  for (const auto& d : o.debug_damage) {
    const auto eq = d.find('=');
    const std::string label = d.substr(0, eq);
    const bool ran = std::any_of(sel.runs.begin(), sel.runs.end(), [&](const BenchRun& r) { return r.label == label; });
    const std::string what = eq == std::string::npos ? "" : d.substr(eq + 1);
    if (eq == std::string::npos || !ran || (what != "summary" && what != "timeseries" && what != "diverge"))
      issues.push_back({"--debug-damage", d, "LABEL=summary, LABEL=timeseries or LABEL=diverge, LABEL one of the runs that run"});
  }
  for (const auto& r : sel.runs) {  // the controllers' settings, as run_command() will build them
    try {
      control::Settings settings(r.controller);
      io::apply_overrides(settings, r.set, r.controller);
      (void)control::make_controller(r.controller, settings);
    } catch (const ConfigError& e) {
      issues.insert(issues.end(), e.issues().begin(), e.issues().end());
    }
  }
}

/// Every option checked before anything runs or is written: the runs to run.
/// @throws ConfigError naming every bad option
Selection checked_selection(const BenchOptions& o, const io::CaseConfig& config) {
  const double dt = config.model.dt;
  std::vector<ConfigIssue> issues;
  if (config.model.turbines.empty())
    issues.push_back({"--case", o.case_file, "a case with at least one turbine (the bench runs controllers)"});
  if (!(o.duration_scale > 0) || !std::isfinite(o.duration_scale))
    issues.push_back({"--duration-scale", text(o.duration_scale), "a positive factor"});
  (void)whole_steps("--spinup", o.spinup_s, dt, issues);

  const std::vector<BenchRun> plan = bench_plan();
  std::vector<std::string> labels;
  for (const auto& r : plan) labels.push_back(r.label);
  const auto check_label = [&](const std::string& key, const std::string& label) {
    if (std::find(labels.begin(), labels.end(), label) != labels.end()) return true;
    const std::string hint = did_you_mean(label, labels);
    issues.push_back({key, label, "one of " + join_names(labels) + (key == "--only" ? " or a group (ampc_study, ampc_design)" : "") +
                                      (hint.empty() ? "" : "; " + hint)});
    return false;
  };
  Selection sel = select_runs(o, plan, dt, check_label);
  apply_duration_overrides(o, dt, check_label, sel, issues);
  check_damage_and_settings(o, sel, issues);
  if (!issues.empty()) throw ConfigError(issues);
  return sel;
}

/// results.json before the spin-up: the options, the machine and the build; not complete.
json results_before_runs(const BenchOptions& o) {
  const BuildInfo b = build_info();
  return {
      {"schema_version", harness::kBenchResultsVersion},
      {"bench",
       {{"case_file", o.case_file}, {"out_dir", o.out_dir}, {"spinup_s", o.spinup_s}, {"duration_scale", o.duration_scale},
        {"duration_overrides", o.durations}, {"only", o.only}, {"complete", false}, {"wall_s", 0.0},
        {"note", "runs one after another; each controller run also runs its greedy baseline of the same length from "
                 "the same state (for its metrics), included in its wall time"}}},
      {"machine", {{"cpu", cpu_model()}, {"logical_cores", logical_cores()}}},
      {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type}, {"compiler", b.compiler}}},
      {"spinup", nullptr},
      {"runs", json::array()},
  };
}

/// (a) The greedy spin-up from uniform flow (controllers.md §4.1) into OUT/spinup, its state saved
/// as `checkpoint`: results.json's "spinup". Its failure ends the bench (the exception passes).
json run_spinup(const BenchOptions& o, const fs::path& spin_dir, const fs::path& checkpoint, std::size_t total) {
  print_line(o.quiet, "[1/%zu] spinup: greedy from uniform flow (%g s) ...\n", total, o.spinup_s);
  fs::remove_all(spin_dir);
  RunOptions r;
  r.case_file = o.case_file;
  r.duration_s = o.spinup_s;
  r.out_dir = spin_dir.string();
  r.save_state = checkpoint.string();
  r.quiet = o.quiet;
  const Stopwatch w;
  run_command(r);
  const double wall_s = w.seconds();
  const auto p = read_column(spin_dir / "timeseries.csv", "P_total_W");
  if (p.empty())
    throw IoError((spin_dir / "timeseries.csv").string(), "no P_total_W column or no rows", IoError::Operation::read_back);
  const double p_end = p.back();
  const double p_before = p[p.size() > 100 ? p.size() - 101 : 0];
  const double end_time = read_summary(spin_dir).run.end_time_s;
  return {{"dir", "spinup"},
          {"end_time_s", end_time},
          {"checkpoint", "spinup/state.ckp"},
          {"duration_s", o.spinup_s},
          {"P_total_W", p_end},
          {"rel_change_last_100s", std::abs(p_end - p_before) / std::abs(p_end)},
          {"wall_s", wall_s}};
}

/// What every run of the plan starts from and is measured against.
struct RunContext {
  fs::path out;
  fs::path checkpoint;   ///< the spin-up's state
  double dt;             ///< the case's time step [s]
  double spinup_end_s;   ///< the spin-up's end time [s]: a failure time is counted from it
  /// The greedy power of the study's gains at given times: the spin-up's last step (steady to its
  /// rel_change_last_100s; each complete run's gain_pct uses its own greedy baseline instead).
  double p_greedy_w;
  std::size_t n_turbines;
};

/// How the runs went, for the last line and the exit code.
struct Tally {
  bool any_failed = false;  ///< a failure the plan does not expect
  bool any_io_failed = false;
  std::vector<std::string> diverged_by_design;
};

/// The row of a run that failed: what it kept for diagnosis, no results. Counted in `tally` as
/// expected (a numerical failure of a run that diverges by design) or not.
harness::BenchRecord failed_row(const BenchOptions& o, const BenchRun& run, double duration_s, const fs::path& dir,
                                std::size_t i, std::size_t total, double wall_s, const std::string& kind,
                                const std::string& error, std::optional<double> failed_at_s, Tally& tally) {
  const bool expected = kind == "numerical" && run.diverges_by_design;
  if (expected) {
    tally.diverged_by_design.push_back(run.label);
    print_line(o.quiet, "[%zu/%zu] %s diverged after %.1f s, as documented (a sensitivity row that diverges by design, "
               "docs/reproducing-the-paper.md): %s\n", i + 2, total, run.label.c_str(), wall_s, error.c_str());
  } else {
    tally.any_failed = true;
    print_line(o.quiet, "[%zu/%zu] %s FAILED after %.1f s: %s\n", i + 2, total, run.label.c_str(), wall_s, error.c_str());
  }
  harness::BenchRecord::Failed f{kind, error, failed_at_s, {}, nullptr, expected};
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) f.files_left.push_back(e.path().filename().string());
  std::sort(f.files_left.begin(), f.files_left.end());
  return harness::BenchRecord{run.label, run.controller, run.changes, run.set,
                              run.paper_method.empty() ? std::nullopt : std::optional(run.paper_method),
                              duration_s, run.label, wall_s, std::move(f), nullptr, json::object()};
}

/// (b) Run i of the selection, from the spin-up's state, into OUT/<label>: its results.json row. A
/// run that fails (numerically, or its output cannot be written or read back) is a failed row
/// with its error; the bench goes on.
json run_one(const BenchOptions& o, const BenchRun& run, double duration_s, std::size_t i, std::size_t total,
             const RunContext& ctx, Tally& tally) {
  const fs::path dir = ctx.out / run.label;
  print_line(o.quiet, "[%zu/%zu] %s (%g s) ...\n", i + 2, total, run.label.c_str(), duration_s);
  fs::remove_all(dir);  // no stale files from an earlier bench next to a failed run
  RunOptions r;
  r.case_file = o.case_file;
  r.duration_s = duration_s;
  r.out_dir = dir.string();
  r.load_state = ctx.checkpoint.string();
  r.controller = run.controller;
  r.set = run.set;
  r.quiet = o.quiet;
  // The u-field movie of the SFO run (issue 5): about 200 frames.
  if (run.label == "sfo") r.snapshot_every = std::max(1L, std::lround(duration_s / ctx.dt / 200.0));
  if (run.label == "ampc_rti" || run.label == "ampc_rti_spec_delta") r.snapshot_every = std::max(1L, std::lround(duration_s / ctx.dt / 50.0));  // its flow (Fig. 6)
  const Stopwatch w;
  try {
    run_command(r);
    for (const auto& d : o.debug_damage)
      if (d.substr(0, d.find('=')) == run.label) damage_run_output(dir, d.substr(d.find('=') + 1));
    harness::BenchRecord rec = run_record(run, duration_s, dir, w.seconds());
    const bool design = run.label.starts_with("ampc_design_");  // the design study's rows, in the group or named
    if (!run.group.empty() || design) rec.study = study_metrics(dir / "timeseries.csv", ctx.p_greedy_w, ctx.dt, ctx.n_turbines);
    if (design) rec.study["design"] = ampc_design_metrics(dir / "timeseries.csv", ctx.p_greedy_w, ctx.dt);
    const auto& m = std::get<harness::BenchRecord::Complete>(rec.outcome).metrics;
    print_line(o.quiet, "[%zu/%zu] %s done in %.1f s: gain %+.3f %%, update mean %.3g s\n", i + 2, total,
               run.label.c_str(), rec.wall_s, m ? m->gain_pct : NAN, m ? m->update_s_mean : NAN);
    return harness::to_json(rec);
  } catch (const NumericalError& e) {
    harness::BenchRecord row = failed_row(o, run, duration_s, dir, i, total, w.seconds(), "numerical", e.what(),
                                          e.time_s() - ctx.spinup_end_s, tally);
    auto& failure = std::get<harness::BenchRecord::Failed>(row.outcome);
    try {  // the steps the failed run kept, if they can be read
      failure.before_failure = before_failure(dir, ctx.dt);
      const bool design = run.label.starts_with("ampc_design_");
      if (!run.group.empty() || design)
        row.study = study_metrics(dir / "failed_run_steps_before_failure.csv", ctx.p_greedy_w, ctx.dt, ctx.n_turbines);
      if (design)
        row.study["design"] = ampc_design_metrics(dir / "failed_run_steps_before_failure.csv", ctx.p_greedy_w, ctx.dt);
    } catch (const IoError& kept) {
      failure.error += std::string("; its kept steps cannot be read: ") + kept.what();
    }
    return harness::to_json(row);
  } catch (const IoError& e) {
    tally.any_io_failed = true;
    return harness::to_json(failed_row(o, run, duration_s, dir, i, total, w.seconds(), "io", e.what(), std::nullopt, tally));
  }
}
}  // namespace

int bench_command(const BenchOptions& o) {
  const Stopwatch wall;
  const io::CaseConfig config = load_case(o.case_file);
  const Selection selected = checked_selection(o, config);  // every option, before anything runs or is written

  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw IoError(o.out_dir, "the output folder cannot be created (" + (ec ? ec.message() : std::string("not a folder")) + ")");

  json results = results_before_runs(o);
  const auto write_results = [&] {
    results["bench"]["wall_s"] = wall.seconds();
    // The report reads the rows back as typed records: a row the schema does not describe fails here.
    results["paper"] = compare_with_paper(harness::bench_records_from_results(results, (out / "results.json").string()));
    io::write_json(out / "results.json", results);
    write_file_atomically(out / "results.md", render_results_markdown(results));
  };

  const std::size_t total = selected.runs.size() + 1;
  const fs::path checkpoint = out / "spinup" / "state.ckp";
  results["spinup"] = run_spinup(o, out / "spinup", checkpoint, total);
  write_results();

  const RunContext ctx{out, checkpoint, config.model.dt, results["spinup"]["end_time_s"].get<double>(),
                       results["spinup"]["P_total_W"].get<double>(), config.model.turbines.size()};
  Tally tally;
  for (std::size_t i = 0; i < selected.runs.size(); ++i) {
    results["runs"].push_back(run_one(o, selected.runs[i], selected.durations_s[i], i, total, ctx, tally));
    write_results();
  }

  if (o.only.empty() || std::find(o.only.begin(), o.only.end(), kOptimum) != o.only.end()) {
    results["optimum"] = run_bench_optimum(o.case_file, out, results["runs"], o.quiet);
    write_results();
  }
  results["bench"]["complete"] = true;
  write_results();
  std::string as_documented;
  for (const auto& l : tally.diverged_by_design) as_documented += (as_documented.empty() ? "" : ", ") + l;
  if (!as_documented.empty()) as_documented = " (" + as_documented + " diverged, as documented)";
  print_line(o.quiet, "wflab bench: %zu runs in %.1f s%s%s -> %s\n", selected.runs.size(), wall.seconds(),
             tally.any_failed ? " (some FAILED, see results.md)" : "", as_documented.c_str(), (out / "results.md").c_str());
  // An I/O failure is not a result (make bench-ampc-study accepts 3, a diverged run): it wins. A run
  // that diverges by design is a result as documented: no exit 3 for it.
  return tally.any_io_failed ? 4 : tally.any_failed ? 3 : 0;
}

}  // namespace wflab::cli
