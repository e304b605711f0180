#include "bench_ampc_design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "wflab/harness/metrics.hpp"
#include "wflab/io/csv.hpp"

namespace wflab::cli {

namespace {
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The spans of the energy columns [s]; the last is the study's run length.
constexpr double kSpans[] = {500.0, 1000.0, 3000.0};

double num(const json& j, const std::string& key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}
std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string yes_no(const json& v) { return v.is_boolean() ? (v.get<bool>() ? "yes" : "**no**") : "—"; }
const json& design_of(const harness::BenchRecord& r) {
  static const json none;
  return r.study.is_object() && r.study.contains("design") ? r.study["design"] : none;
}
}  // namespace

json ampc_design_metrics(const std::filesystem::path& csv, double p_greedy_w, double dt) {
  const auto p = io::csv::read_column(csv, "P_total_W");
  const auto t = io::csv::read_column(csv, "update_s");
  json energy = json::object(), greedy = json::object();
  for (const double span : kSpans) {
    const auto n = static_cast<std::size_t>(std::lround(span / dt));
    const std::string key = std::to_string(static_cast<long>(span));
    if (n > p.size() || n == 0) {
      energy[key] = nullptr;
      greedy[key] = nullptr;
      continue;
    }
    double e = 0;
    for (std::size_t k = 0; k < n; ++k) e += p[k] * dt;
    energy[key] = e;
    greedy[key] = p_greedy_w * static_cast<double>(n) * dt;
  }
  double min_gain = kNaN;
  const auto k100 = static_cast<std::size_t>(std::lround(100.0 / dt));
  for (std::size_t k = k100; k < p.size(); ++k) {
    const double g = 100.0 * (p[k] - p_greedy_w) / p_greedy_w;
    if (!std::isfinite(min_gain) || g < min_gain) min_gain = g;
  }
  double last = kNaN;
  if (p.size() >= 100) {
    last = 0;
    for (std::size_t k = p.size() - 100; k < p.size(); ++k) last += p[k] / 100.0;
  }
  json r_max_after_first = nullptr;
  if (t.size() > 1) r_max_after_first = harness::real_time_ratio_summary(std::vector<double>(t.begin() + 1, t.end()), dt).r_max;
  return {{"energy_J", energy},
          {"greedy_energy_J", greedy},
          {"min_gain_after_100s_pct", std::isfinite(min_gain) ? json(min_gain) : json()},
          {"p_last_100_W", std::isfinite(last) ? json(last) : json()},
          {"first_update_s", t.empty() ? json() : json(t.front())},
          {"R_max_after_first_update", r_max_after_first},
          {"steps", p.size()}};
}

json ampc_design_targets(const harness::BenchRecord& run, const harness::BenchRecord* sfo) {
  const json& d = design_of(run);
  const json none;
  const json& s = sfo ? design_of(*sfo) : none;
  const auto* c = std::get_if<harness::BenchRecord::Complete>(&run.outcome);
  const double min_gain = num(d, "min_gain_after_100s_pct");
  const double e1000 = d.is_object() ? num(d["energy_J"], "1000") : kNaN;
  const double e1000_sfo = s.is_object() ? num(s["energy_J"], "1000") : kNaN;
  const double final_w = num(d, "p_last_100_W");
  const double final_sfo = num(s, "p_last_100_W");
  const double r_max = c && c->metrics ? c->metrics->r_max : kNaN;
  const auto test = [](bool known, bool ok) { return known ? json(ok) : json(); };
  return {{"never_below_greedy_after_100s", test(std::isfinite(min_gain) && c, min_gain >= 0)},
          {"more_energy_than_sfo_first_1000s", test(std::isfinite(e1000) && std::isfinite(e1000_sfo), e1000 > e1000_sfo)},
          {"final_within_2pct_of_sfo_final", test(std::isfinite(final_w) && std::isfinite(final_sfo) && c,
                                                  final_w >= 0.98 * final_sfo)},
          {"r_max_below_1", test(std::isfinite(r_max), r_max < 1)}};
}

std::string ampc_design_pick(const std::vector<harness::BenchRecord>& runs) {
  const harness::BenchRecord* sfo = nullptr;
  for (const auto& r : runs)
    if (r.label == kAmpcDesignSfo) sfo = &r;
  std::string best;
  int best_met = -1;
  double best_energy = -std::numeric_limits<double>::infinity();
  for (const auto& r : runs) {
    if (r.controller != "ampc_rti" || !r.ok() || design_of(r).is_null()) continue;
    int met = 0;
    const json targets = ampc_design_targets(r, sfo);
    for (const auto& [k, v] : targets.items()) met += v.is_boolean() && v.get<bool>() ? 1 : 0;
    const double e = num(design_of(r)["energy_J"], "3000");
    const double energy = std::isfinite(e) ? e : -std::numeric_limits<double>::infinity();
    if (met > best_met || (met == best_met && energy > best_energy)) {  // earlier rows win exact ties
      best = r.label;
      best_met = met;
      best_energy = energy;
    }
  }
  return best;
}

std::string render_ampc_design_markdown(const std::vector<harness::BenchRecord>& runs) {
  const harness::BenchRecord* sfo = nullptr;
  bool any = false;
  for (const auto& r : runs) {
    if (r.label == kAmpcDesignSfo) sfo = &r;
    any = any || !design_of(r).is_null();
  }
  if (!any) return "";
  const json none;
  const json& s = sfo ? design_of(*sfo) : none;
  std::ostringstream md;
  md << "\n## AMPC design study (issue 24; `wflab bench --only ampc_design`)\n\n";
  md << "Every run from the spin-up state. Energy: Σ P dt over the first 500 s, 1000 s, 3000 s, against greedy (the "
        "spin-up's last power held) and against the study's SFO run (" << kAmpcDesignSfo << "). Final: the mean of the "
        "last 100 steps against SFO's (its last 100 s). Min gain: the lowest power from 100 s on against greedy. "
        "Targets (issue 24): T1 never below greedy after 100 s, T2 more energy than SFO over the first 1000 s, T3 final "
        "within 2 % of SFO's final or above, T4 R_max < 1.\n\n";
  md << "| run | changes | diverged | E500 vs greedy [%] | E500 vs SFO [%] | E1000 vs SFO [%] | E3000 vs greedy [%] "
        "| E3000 vs SFO [%] | final [MW] | final vs SFO final [%] | min gain after 100 s [%] | updates to settle (2 %) "
        "| max \\|yaw\\| [deg] | fallbacks hold / greedy / unopt. | update median [s] | first update [s] | R_max "
        "| R_max w/o first | T1 | T2 | T3 | T4 |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const json& d = design_of(r);
    if (d.is_null()) continue;
    const auto* c = std::get_if<harness::BenchRecord::Complete>(&r.outcome);
    const auto* f = std::get_if<harness::BenchRecord::Failed>(&r.outcome);
    const harness::RunMetrics* m = c && c->metrics ? &*c->metrics : nullptr;
    const auto rel = [](double a, double b) { return std::isfinite(a) && std::isfinite(b) && b != 0 ? 100.0 * (a / b - 1) : kNaN; };
    const auto e = [&](const json& j, const char* span) { return j.is_object() ? num(j["energy_J"], span) : kNaN; };
    const auto eg = [&](const char* span) { return num(d["greedy_energy_J"], span); };
    std::string settle = "—";
    if (m && !m->settling.empty()) settle = m->settling.front().settled ? std::to_string(m->settling.front().k_s) : "not settled";
    const json& fb = r.study["fallbacks"];
    const json tg = r.controller == "ampc_rti" ? ampc_design_targets(r, sfo) : json::object();
    const auto t = [&](const char* k) { return tg.contains(k) ? yes_no(tg[k]) : std::string("—"); };
    md << "| " << r.label << " | " << r.changes << " | "
       << (c ? std::string("no") : "**yes, at " + fmt("%.0f", f && f->failed_at_s ? *f->failed_at_s : kNaN) + " s**")
       << " | " << fmt("%+.2f", rel(e(d, "500"), eg("500"))) << " | " << fmt("%+.2f", rel(e(d, "500"), e(s, "500")))
       << " | " << fmt("%+.2f", rel(e(d, "1000"), e(s, "1000"))) << " | " << fmt("%+.2f", rel(e(d, "3000"), eg("3000")))
       << " | " << fmt("%+.2f", rel(e(d, "3000"), e(s, "3000"))) << " | " << fmt("%.3f", num(d, "p_last_100_W") / 1e6)
       << " | " << fmt("%+.2f", rel(num(d, "p_last_100_W"), num(s, "p_last_100_W"))) << " | "
       << fmt("%+.2f", num(d, "min_gain_after_100s_pct")) << " | " << settle << " | "
       << fmt("%.2f", num(r.study, "max_abs_yaw_deg")) << " | " << fb.value("hold", 0L) << " / " << fb.value("greedy", 0L)
       << " / " << fb.value("greedy_unoptimised", 0L) << " | " << fmt("%.3g", num(r.study, "update_s_median")) << " | "
       << fmt("%.3g", num(d, "first_update_s")) << " | " << fmt("%.3g", m ? m->r_max : num(r.study, "R_max")) << " | "
       << fmt("%.3g", num(d, "R_max_after_first_update")) << " | " << t("never_below_greedy_after_100s") << " | "
       << t("more_energy_than_sfo_first_1000s") << " | " << t("final_within_2pct_of_sfo_final") << " | "
       << t("r_max_below_1") << " |\n";
  }
  const std::string pick = ampc_design_pick(runs);
  md << "\n**ampc_rti_best by the rule** (docs/reproducing-the-paper.md, committed before the study ran): "
     << (pick.empty() ? std::string("none (no AMPC run completed)") : "`" + pick + "`") << ".\n";
  return md.str();
}

}  // namespace wflab::cli
