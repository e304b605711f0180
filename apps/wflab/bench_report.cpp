#include "bench_report.hpp"

#include "bench_ampc_design.hpp"
#include "bench_optimum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

namespace wflab::cli {

namespace {
using nlohmann::json;

// [BENCH] §4.2 (controllers.md §6): MATLAB R2023b, Apple M2 Pro, one core.
constexpr std::array<PaperTiming, 3> kPaperTimings{{
    {"ESC", 0.007, -1.0},
    {"SFO", 0.28, 1927.0},
    {"AMPC-RTI", 20.76, 2054.1},
}};
constexpr double kPaperSfoMaxYawDeg = 21.6;  // [BENCH] §4.1, Fig. 3 text
constexpr const char* kPaperHardware = "Apple M2 Pro, 16 GB, one core, MATLAB R2023b";
constexpr const char* kMainBand = "2%";  // the settling band of controllers.md §5's proposal

// Missing values are NaN here and null in JSON (JSON has no NaN).
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double number(const json& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return kMissing;
  return j[key].get<double>();
}

bool have(double v) { return std::isfinite(v); }

json to_json(double v) { return have(v) ? json(v) : json(); }

using harness::BenchRecord;

// The metrics of the complete run that reproduces the paper's `method`, or nullptr.
struct MethodRun {
  const BenchRecord* record = nullptr;
  const harness::RunMetrics* metrics = nullptr;
  explicit operator bool() const { return metrics != nullptr; }
};
MethodRun run_of_method(const std::vector<BenchRecord>& runs, const std::string& method) {
  for (const auto& r : runs)
    if (r.paper_method == method && r.ok())
      if (const auto& m = std::get<BenchRecord::Complete>(r.outcome).metrics) return {&r, &*m};
  return {};
}

const harness::Settling* band_of(const MethodRun& run, const std::string& band) {
  if (!run) return nullptr;
  for (const auto& b : run.metrics->settling)
    if (b.band == band) return &b;
  return nullptr;
}


std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Three significant digits, or "—" for a missing value.
std::string sig3(double v) { return have(v) ? fmt("%.3g", v) : "—"; }
std::string fixed(double v, int decimals) {
  if (!have(v)) return "—";
  char format[16];
  std::snprintf(format, sizeof format, "%%.%df", decimals);
  return fmt(format, v);
}
double ratio_of(double paper, double wflab) { return have(paper) && have(wflab) && wflab != 0.0 ? paper / wflab : kMissing; }
std::string ratio(double paper, double wflab) { return sig3(ratio_of(paper, wflab)); }

// Text for a Markdown table cell: '|' escaped.
std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string cell(const json& j) {
  if (j.is_null()) return "—";
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number()) return sig3(j.get<double>());
  if (j.is_string()) return esc(j.get<std::string>());
  return esc(j.dump());
}

// The loads and actuator activity of every complete run (summary.json "loads", issue 25).
std::string render_loads_markdown(const std::vector<BenchRecord>& runs) {
  std::ostringstream md;
  md << "## Loads and actuator activity\n\n";
  md << "| run | gain over greedy [%] | farm DEL thrust [kN] | greedy's [kN] | farm DEL moment [MN m] | greedy's [MN m] "
        "| yaw travel [deg] | yaw reversals | yaw duty [%] | C'_T travel | steps at C'_T min / max | at yaw min / max |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const harness::LoadsSummary* any = nullptr;
  for (const auto& r : runs) {
    const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome);
    if (c == nullptr || !c->loads) continue;
    any = &*c->loads;
    const auto& f = c->loads->farm;
    const double g = c->metrics ? c->metrics->gain_pct : kMissing;
    md << "| " << r.label << " | " << (have(g) ? fmt("%+.2f", g) : "—") << " | " << fixed(f.del_thrust_n / 1e3, 1) << " | "
       << fixed(c->greedy_del_thrust_n / 1e3, 1) << " | " << fixed(f.del_moment_nm / 1e6, 2) << " | "
       << fixed(c->greedy_del_moment_nm / 1e6, 2) << " | " << fixed(f.yaw_travel_deg, 1) << " | "
       << f.yaw_reversals << " | " << fixed(100 * f.yaw_duty, 1) << " | " << sig3(f.ct_travel) << " | "
       << f.steps_at_ct_min << " / " << f.steps_at_ct_max << " | " << f.steps_at_yaw_min << " / " << f.steps_at_yaw_max
       << " |\n";
  }
  if (any == nullptr) return "";
  md << "\nFarm totals over the turbines (docs/outputs.md, \"loads\"): DELs by rainflow counting (ASTM E1049-85) of "
        "each turbine's thrust F_i and tower-base moment proxy M_i = F_i x hub height, Wöhler exponent m = "
     << sig3(any->wohler_exponent) << ", N_eq = the run's duration in seconds, summed over the turbines; greedy's: "
        "the greedy baseline of the same run (about 0 when the flow is steady: no ratio is taken). Yaw duty: share of "
        "steps moving more than "
     << sig3(any->yaw_dead_band_deg) << " deg, the farm's mean.\n\n";
  return md.str();
}

}  // namespace

const PaperTiming* paper_timing(const std::string& method) {
  for (const auto& p : kPaperTimings)
    if (method == p.method) return &p;
  return nullptr;
}

namespace {
/// The paper's numbers next to wflab's: per-update times, cumulative times and updates to settle,
/// the ratios between methods, SFO's largest yaw.
json paper_quantities(const std::vector<BenchRecord>& runs) {
  json quantities = json::array();
  const auto add = [&](const std::string& quantity, const std::string& unit, const MethodRun& run, double paper,
                       double wflab, const std::string& note) {
    const json ratio_j = to_json(ratio_of(paper, wflab));
    quantities.push_back({{"quantity", quantity},
                          {"unit", unit},
                          {"run", run ? json(run.record->label) : json()},
                          {"paper", to_json(paper)},
                          {"wflab", to_json(wflab)},
                          {"ratio_paper_over_wflab", ratio_j},
                          {"note", note}});
  };

  std::array<double, kPaperTimings.size()> update_mean{};
  for (std::size_t i = 0; i < kPaperTimings.size(); ++i) {
    const auto& p = kPaperTimings[i];
    const MethodRun r = run_of_method(runs, p.method);
    update_mean[i] = r ? r.metrics->update_s_mean : kMissing;
    add(std::string(p.method) + " per-update computation time (mean)", "s", r, p.update_s, update_mean[i],
        "[BENCH] §4.2; wflab: harness timer around update() only");
  }
  for (const auto& p : kPaperTimings) {
    if (p.settle_cumulative_s < 0) continue;
    const MethodRun r = run_of_method(runs, p.method);
    const harness::Settling* b = band_of(r, kMainBand);
    // A band that has not settled has no settling time (null), and says so.
    const std::string unsettled = b && !b->settled ? "; not settled by the end of the run" : "";
    add(std::string(p.method) + " cumulative computation time to settle", "s", r, p.settle_cumulative_s,
        b ? b->cumulative_update_s : kMissing,
        "[BENCH] §4.2 (settling not defined there); wflab: 2 % band of the gained power (controllers.md §5), "
        "other bands in the settling table" + unsettled);
    add(std::string(p.method) + " updates to settle", "updates", r, p.settle_cumulative_s / p.update_s,
        b && b->settled ? static_cast<double>(b->k_s) : kMissing,
        "paper: derived as cumulative time / per-update time (controllers.md §6); wflab: k_s of the 2 % band "
        "(one update per 1 s step)" + unsettled);
  }
  // Ratios between methods measured in the same run on the same machine (STYLE §10).
  const auto method_ratio = [&](std::size_t num, std::size_t den) { return ratio_of(update_mean[num], update_mean[den]); };
  add("per-update time AMPC-RTI / SFO", "-", {}, kPaperTimings[2].update_s / kPaperTimings[1].update_s,
      method_ratio(2, 1), "machine-independent comparison (controllers.md §5)");
  add("per-update time SFO / ESC", "-", {}, kPaperTimings[1].update_s / kPaperTimings[0].update_s, method_ratio(1, 0),
      "machine-independent comparison (controllers.md §5)");
  const MethodRun sfo = run_of_method(runs, "SFO");
  add("SFO max |yaw|", "deg", sfo, kPaperSfoMaxYawDeg,
      sfo ? std::get<BenchRecord::Complete>(sfo.record->outcome).max_abs_yaw_deg : kMissing,
      "[BENCH] §4.1; with exact sensitivities the fixed point has T2, T3 at the 30° bound (controllers.md §1.3)");
  return quantities;
}

/// The paper's claims without a number in its text, each with what wflab shows and whether it agrees.
json paper_claims(const std::vector<BenchRecord>& runs) {
  json qualitative = json::array();
  const MethodRun sfo = run_of_method(runs, "SFO");
  const MethodRun esc = run_of_method(runs, "ESC");
  const MethodRun ampc = run_of_method(runs, "AMPC-RTI");
  const auto gain = [&](const MethodRun& r) { return r ? r.metrics->gain_pct : kMissing; };
  {
    std::vector<std::pair<double, std::string>> order;
    for (const auto* r : {&sfo, &esc, &ampc})
      if (const double g = gain(*r); have(g)) order.emplace_back(g, r->record->label);
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string text;
    for (const auto& [g, label] : order) text += (text.empty() ? "" : " > ") + label + " (" + fmt("%+.2f %%", g) + ")";
    json agrees;
    if (order.size() >= 2) agrees = order.front().second == (sfo ? sfo.record->label : "");
    qualitative.push_back({{"claim", "ordering of final power"},
                           {"paper", "SFO highest; AMPC-RTI fast initial rise, lower final level; ESC comparable, "
                                     "with persistent oscillations ([BENCH] §4.1)"},
                           {"wflab", text.empty() ? json() : json(text)},
                           {"agrees", agrees}});
  }
  {
    json agrees;
    if (have(gain(sfo)) && have(gain(ampc))) agrees = gain(ampc) < gain(sfo);
    qualitative.push_back({{"claim", "AMPC-RTI ends below SFO"},
                           {"paper", "yes (1000 s window for AMPC)"},
                           {"wflab", have(gain(ampc)) ? json(fmt("%+.2f %%", gain(ampc)) + " vs SFO " +
                                                             (have(gain(sfo)) ? fmt("%+.2f %%", gain(sfo)) : std::string("—")))
                                                      : json()},
                           {"agrees", agrees}});
  }
  {
    const bool both = have(gain(esc)) && have(gain(sfo));
    qualitative.push_back({{"claim", "ESC's improvement comparable to SFO's"},
                           {"paper", "\"comparable improvement\", persistent oscillations (no number in the text)"},
                           {"wflab", both ? json(fmt("%+.2f %%", gain(esc)) + " vs SFO " + fmt("%+.2f %%", gain(sfo))) : json()},
                           {"agrees", nullptr}});  // "comparable" is not quantified; the numbers speak
  }
  for (const auto& [method, r, below] :
       {std::tuple{"SFO", sfo, true}, std::tuple{"ESC", esc, true}, std::tuple{"AMPC-RTI", ampc, false}}) {
    const double r_max = r ? r.metrics->r_max : kMissing;
    qualitative.push_back({{"claim", std::string("real-time ratio R_k of ") + method},
                           {"paper", below ? "below 1 throughout" : "above 1"},
                           {"wflab", have(r_max) ? json("R_max = " + sig3(r_max)) : json()},
                           {"agrees", have(r_max) ? json(below ? r_max < 1.0 : r_max > 1.0) : json()}});
  }
  qualitative.push_back({{"claim", "final power gains (SFO, AMPC-RTI, ESC)"},
                         {"paper", "only in the panels of [BENCH] Fig. 2, not in its text (controllers.md §6)"},
                         {"wflab", nullptr},
                         {"agrees", nullptr}});
  return qualitative;
}
}  // namespace

json compare_with_paper(const std::vector<BenchRecord>& runs) {
  return {{"source", "[BENCH] = ../shared/paper/sfo-ampc-esc-benchmark.tex §4; numbers as in controllers.md §6"},
          {"paper_hardware", kPaperHardware},
          {"quantities", paper_quantities(runs)},
          {"qualitative", paper_claims(runs)}};
}

namespace {
/// The title, the machine, the build, the spin-up.
std::string render_header_markdown(const json& res) {
  std::ostringstream md;
  const json& bench = res["bench"];
  md << "# wflab bench: " << bench.value("case_file", "") << "\n\n";
  if (!bench.value("complete", false)) md << "**Incomplete: the bench is still running or was interrupted.**\n\n";
  md << "- machine: " << res["machine"].value("cpu", "?") << ", " << res["machine"].value("logical_cores", 0)
     << " logical cores\n";
  md << "- wflab " << res["wflab"].value("version", "") << ", commit " << res["wflab"].value("git_commit", "")
     << ", build type " << res["wflab"].value("build_type", "") << ", " << res["wflab"].value("compiler", "") << "\n";
  md << "- total wall time of the bench: " << fixed(number(bench, "wall_s"), 1) << " s (each controller run includes "
     << "its greedy baseline of the same length)\n";
  const json& sp = res["spinup"];
  md << "- greedy spin-up from uniform flow: " << fixed(number(sp, "duration_s"), 0) << " s, final P = "
     << fixed(number(sp, "P_total_W") / 1e6, 4)
     << " MW, relative change over the last 100 s " << sig3(number(sp, "rel_change_last_100s")) << ", "
     << fixed(number(sp, "wall_s"), 1) << " s wall (" << sp.value("dir", "") << ")\n";
  md << "- every run starts from that state; the paper's figures (" << res["paper"].value("paper_hardware", "")
     << ") are in the same rows, with the ratio paper/wflab.\n\n";
  return md.str();
}

/// One row of the runs table (a failed run: its row says so, the section below says why).
std::string run_row_markdown(const BenchRecord& r) {
  std::ostringstream md;
  const auto total = [](const std::vector<long>& per_turbine) {
    long n = 0;
    for (long v : per_turbine) n += v;
    return n;
  };
  md << "| " << r.label << " | " << esc(r.changes) << " | " << fixed(r.duration_s, 0) << " | ";
  const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome);
  if (c == nullptr) {
    const bool expected = std::get<BenchRecord::Failed>(r.outcome).expected;
    md << "— | " << (expected ? "diverged, as documented (see below)" : "**failed** (see below)")
       << " | | | | | | | | | | | | " << fixed(r.wall_s, 1) << " |\n";
    return md.str();
  }
  const harness::RunMetrics* m = c->metrics ? &*c->metrics : nullptr;
  const PaperTiming* p = paper_timing(r.paper_method.value_or(""));
  const bool baseline = r.controller == "greedy";
  const harness::Settling* b = band_of(MethodRun{&r, m}, kMainBand);
  const double c_settle = b ? b->cumulative_update_s : kMissing;
  const double paper_update = p ? p->update_s : kMissing;
  const double paper_settle = p && p->settle_cumulative_s >= 0 ? p->settle_cumulative_s : kMissing;
  const double g = m ? m->gain_pct : kMissing;
  std::string gain = have(g) ? fmt("%+.2f", g) : "—";
  // The window as used: the metrics clamp it to the run's length.
  if (m) gain += fmt(" (last %.0f steps)", static_cast<double>(std::min(c->final_window_steps, c->steps)));
  md << c->threads << " | " << gain << " | " << sig3(m ? m->update_s_median : kMissing) << " / "
     << sig3(m ? m->update_s_mean : kMissing) << " / " << sig3(m ? m->update_s_max : kMissing) << " | "
     << sig3(paper_update) << " | " << ratio(paper_update, m ? m->update_s_mean : kMissing) << " | ";
  if (baseline) {
    md << "— | — | | | ";
  } else {
    const std::string settle = !b ? "—" : b->settled ? fixed(b->settle_s, 0) : "not settled";
    md << settle << " | " << sig3(c_settle) << " | " << sig3(paper_settle) << " | " << ratio(paper_settle, c_settle) << " | ";
  }
  md << sig3(m ? m->r_max : kMissing) << " | " << sig3(m ? m->r_final : kMissing) << " | " << fixed(c->max_abs_yaw_deg, 2)
     << " | " << total(c->steps_at_bound_ct) << " / " << total(c->steps_at_bound_yaw) << " | " << fixed(r.wall_s, 1)
     << " |\n";
  return md.str();
}

/// ## Runs: one row a run, then the gains over the other windows.
std::string render_runs_markdown(const std::vector<BenchRecord>& runs) {
  std::ostringstream md;
  md << "## Runs\n\n";
  md << "| run | changes | length [s] | threads | gain over greedy [%] | update median / mean / max [s] | paper mean [s] "
        "| paper / wflab | settle, 2 % band [s] | cumulative update time to settle [s] | paper [s] | paper / wflab "
        "| R_max | R_final | max \\|yaw\\| [deg] | steps at bound C'_T / yaw | wall [s] |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) md << run_row_markdown(r);
  md << "\nGain: 100 (P̄_final − P̄_greedy) / P̄_greedy over the last W steps of the run (controllers.md §5); other "
        "windows:";
  bool any_other = false;
  for (const auto& r : runs) {
    const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome);
    if (c == nullptr || !c->metrics) continue;
    const double g_last = c->metrics->gain_last_step_pct;
    std::string parts = "last step " + (have(g_last) ? fmt("%+.2f %%", g_last) : std::string("—"));
    for (const auto& [w, g] : c->metrics->gain_other_windows_pct)
      if (have(g)) parts.append(", window_").append(std::to_string(w)).append("_steps ").append(fmt("%+.2f %%", g));
    md << (any_other ? ";" : "") << " " << r.label << ": " << parts;
    any_other = true;
  }
  md << ".\n\n";
  return md.str();
}

/// ## Settling, every band, of every complete controller run.
std::string render_settling_markdown(const std::vector<BenchRecord>& runs) {
  std::ostringstream md;
  md << "## Settling, every band (controllers.md §5)\n\n";
  md << "| run | band | settled | k_s [steps] | settle [s] | cumulative update time [s] | paper [s] | paper / wflab |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome);
    if (c == nullptr || !c->metrics || r.controller == "greedy") continue;
    const PaperTiming* p = paper_timing(r.paper_method.value_or(""));
    const double paper_settle = p && p->settle_cumulative_s >= 0 ? p->settle_cumulative_s : kMissing;
    for (const auto& b : c->metrics->settling) {
      md << "| " << r.label << " | " << b.band << " | " << (b.settled ? "yes" : "no") << " | "
         << fixed(static_cast<double>(b.k_s), 0) << " | " << (b.settled ? fixed(b.settle_s, 0) : "not settled") << " | "
         << sig3(b.cumulative_update_s)
         << " | " << sig3(paper_settle) << " | " << ratio(paper_settle, b.cumulative_update_s) << " |\n";
    }
  }
  md << "\nBands: |P̃ − P̄_final| within 2 %, 5 %, 1 % of the gained power |P̄_final − P̄_greedy|, or within 0.5 % of "
        "P̄_final, from k_s + 1 to the end (ESC: P̃ = moving average over 1047 s).\n\n";
  return md.str();
}

/// ## Against the paper: results.json's "paper" (compare_with_paper) as two tables.
std::string render_paper_markdown(const json& res) {
  std::ostringstream md;
  md << "## Against the paper\n\n";
  md << "| quantity | run | paper | wflab | paper / wflab | note |\n|---|---|---|---|---|---|\n";
  for (const auto& q : res["paper"]["quantities"]) {
    md << "| " << esc(q.value("quantity", "")) << " [" << q.value("unit", "") << "] | " << cell(q["run"]) << " | "
       << cell(q["paper"]) << " | " << cell(q["wflab"]) << " | " << cell(q["ratio_paper_over_wflab"]) << " | "
       << esc(q.value("note", "")) << " |\n";
  }
  md << "\n| claim | paper | wflab | agrees |\n|---|---|---|---|\n";
  for (const auto& q : res["paper"]["qualitative"])
    md << "| " << esc(q.value("claim", "")) << " | " << cell(q["paper"]) << " | " << cell(q["wflab"]) << " | " << cell(q["agrees"])
       << " |\n";
  return md.str();
}

/// One row of the AMPC study's table.
std::string study_row_markdown(const BenchRecord& r) {
  std::ostringstream md;
  const json& st = r.study;
  const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome);
  const auto* f = std::get_if<BenchRecord::Failed>(&r.outcome);
  const bool ok = c != nullptr;
  const harness::RunMetrics* m = ok && c->metrics ? &*c->metrics : nullptr;
  const auto pct = [](double v) { return have(v) ? fmt("%+.2f", v) : std::string("—"); };
  std::string settle = "—";
  if (const harness::Settling* b = band_of(MethodRun{&r, m}, kMainBand)) {
    settle = b->settled ? fixed(static_cast<double>(b->k_s), 0) : "not settled";
  }
  const json& fb = st["fallbacks"];
  md << "| " << r.label << " | " << esc(r.changes) << " | "
     << (ok ? std::string("no") : "**yes, at " + fixed(f->failed_at_s.value_or(kMissing), 0) + " s**") << " | "
     << pct(number(st["gain_at_pct"], "50")) << " | " << pct(number(st["gain_at_pct"], "100")) << " | "
     << pct(number(st["gain_at_pct"], "250")) << " | " << pct(m ? m->gain_pct : kMissing) << " | " << settle
     << " | " << fixed(number(st, "max_abs_yaw_deg"), 2) << " | " << fb.value("hold", 0L) << " / "
     << fb.value("greedy", 0L) << " / " << fb.value("greedy_unoptimised", 0L) << " | " << st.value("updates_frozen", 0L)
     << " | " << sig3(number(st, "update_s_median")) << " | " << sig3(number(st, "R_max")) << " |\n";
  return md.str();
}

/// ## AMPC study, when the bench ran it ("" otherwise).
std::string render_ampc_study_markdown(const std::vector<BenchRecord>& runs) {
  std::ostringstream md;
  bool study = false;
  // The AMPC design study's runs (issue 24) have their own table (bench_ampc_design.cpp).
  const auto in_study = [](const BenchRecord& r) { return !r.study.is_null() && !r.study.contains("design"); };
  for (const auto& r : runs) study = study || in_study(r);
  if (!study) return "";
  md << "\n## AMPC study (controllers.md §2.3a; `wflab bench --only ampc_study`)\n\n";
  md << "Every run 1000 s from the spin-up state, N_p = N_c = 200, N_r = 1. Gain at t: the power of the step "
        "starting t s after the start against the spin-up's greedy power; last 100 s: the mean over the run's last "
        "100 steps against its greedy baseline (complete runs only). Fallbacks: updates whose kept plan broke down "
        "within the horizon, replaced by holding the last inputs / by greedy / greedy applied unoptimised.\n\n";
  md << "| run | changes | diverged | gain at 50 s [%] | at 100 s [%] | at 250 s [%] | last 100 s [%] "
        "| updates to settle (2 % band) | max \\|yaw\\| [deg] | fallbacks hold / greedy / unoptimised "
        "| updates frozen | update median [s] | R_max |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs)
    if (in_study(r)) md << study_row_markdown(r);
  return md.str();
}

/// ## Failed runs, when there are any ("" otherwise): why, where, what each left.
std::string render_failed_runs_markdown(const std::vector<BenchRecord>& runs) {
  std::ostringstream md;
  bool header = false;
  for (const auto& r : runs) {
    const auto* f = std::get_if<BenchRecord::Failed>(&r.outcome);
    if (f == nullptr) continue;
    if (!header) md << "\n## Failed runs\n\n";
    header = true;
    md << "- " << r.label;
    if (f->expected)
      md << " (diverges by design, as documented in docs/reproducing-the-paper.md: a result of the benchmark, not a "
            "fault of the build)";
    if (f->failed_at_s && have(*f->failed_at_s))
      md << ", at t = " << fixed(*f->failed_at_s, 0) << " s of the run (time since the end of the spin-up)";
    md << ": " << f->error;
    if (!f->files_left.empty()) {
      md << " (left in " << r.dir << "/:";
      for (const auto& file : f->files_left) md << " " << file;
      md << ")";
    }
    if (f->before_failure.is_object()) {
      const json& b = f->before_failure;
      md << "; up to the failure: " << b.value("steps", 0L) << " updates, update median "
         << sig3(number(b, "update_s_median")) << " s (first 100: " << sig3(number(b, "update_s_median_first_100"))
         << " s), mean " << sig3(number(b, "update_s_mean")) << " s, max " << sig3(number(b, "update_s_max"))
         << " s, R_max " << sig3(number(b, "r_max"));
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace

std::string render_results_markdown(const json& res) {
  // The rows as typed records (harness/bench_record.hpp): a row the schema does not describe fails here.
  const std::vector<BenchRecord> runs = harness::bench_records_from_results(res, "results.json");
  return render_header_markdown(res) + render_runs_markdown(runs) + render_loads_markdown(runs) +
         render_settling_markdown(runs) + render_paper_markdown(res) + render_ampc_study_markdown(runs) +
         render_ampc_design_markdown(runs) + render_optimum_markdown(res) + render_failed_runs_markdown(runs);
}

}  // namespace wflab::cli
