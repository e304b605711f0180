// The bench's comparison with the model's steady optimum (docs/optimum.md): `wflab optimize` on
// the bench's case for both objectives, started from greedy, from the final inputs of the SFO runs
// of this bench and from two seeded random points; then, per run, the share of the achievable
// gain (P_final − P_greedy) / (P_opt − P_greedy).
#include "bench_optimum.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "report_numbers.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/run_summary.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// The runs whose final inputs start the optimiser: every completed SFO run of the bench.
std::vector<std::string> sfo_end_points(const fs::path& out, const json& runs) {
  std::vector<std::string> dirs;
  for (const auto& r : runs)
    if (r.value("controller", "") == "sfo" && r.value("status", "") == "ok" && !r.contains("study"))
      dirs.push_back((out / r.value("dir", "")).string());
  return dirs;
}

using report_numbers::fmt;
using report_numbers::num;
}  // namespace

json run_bench_optimum(const std::string& case_file, const fs::path& out, json& runs, bool quiet) {
  json result = json::object();
  const std::vector<std::string> starts = sfo_end_points(out, runs);
  for (const char* objective : {"power", "sfo_cost"}) {
    OptimizeOptions o;
    o.case_file = case_file;
    o.out_dir = (out / (std::string("optimum_") + objective)).string();
    o.objective = objective;
    o.start_files = starts;
    o.starts = static_cast<long>(1 + starts.size() + 2);  // greedy, the SFO end points, two random
    o.seed = 1;
    o.quiet = quiet;
    if (!quiet) std::fprintf(stderr, "bench: wflab optimize --objective %s (%ld starts) ...\n", objective, o.starts);
    try {
      optimize_command(o);
    } catch (const NumericalError& e) {
      result[objective] = {{"status", "failed"}, {"error", e.what()}};
      continue;
    }
    const json doc = json::parse(std::ifstream(fs::path(o.out_dir) / "optimum.json"));
    const json& b = doc["best"];
    result[objective] = {{"status", "ok"},
                         {"dir", fs::path(o.out_dir).filename().string()},
                         {"farm_power_w", b["farm_power_w"]},
                         {"cost", b["cost"]},
                         {"reachable", b["reachable"]},
                         {"kind", b["kind"]},
                         {"start", b["start"]},
                         {"ct", b["ct"]},
                         {"yaw_deg", b["yaw_deg"]},
                         {"max_abs_yaw_deg", b["max_abs_yaw_deg"]},
                         {"kkt_residual", b["kkt_residual"]},
                         {"greedy_steady_farm_power_w", doc["greedy"]["farm_power_w"]},
                         {"best_steady_state_any", doc["best_steady_state_any"]},
                         {"total_s", doc["timing"]["total_s"]}};
  }
  for (auto& r : runs) {
    if (r.value("status", "") != "ok") continue;
    const double p_final = num(r, "P_final_W"), p_greedy = num(r, "P_greedy_W");
    json share = json::object();
    for (const char* objective : {"power", "sfo_cost"}) {
      const double p_opt = num(result[objective], "farm_power_w");
      share[objective] = std::isfinite(p_opt) && p_opt != p_greedy ? json(100.0 * (p_final - p_greedy) / (p_opt - p_greedy))
                                                                   : json();
    }
    r["achievable_gain_pct"] = share;
    // The run's final inputs (its fixed point, for SFO), from its summary.
    try {
      const auto s = harness::read_run_summary(out / r.value("dir", "") / "summary.json");
      r["final_commands"] = harness::to_json(s)["final"]["commands"];
    } catch (const ConfigError&) {
      // read back when the run's row was made; damaged since: the share above still stands
    }
  }
  return result;
}

std::string render_optimum_markdown(const json& results) {
  if (!results.contains("optimum") || !results["optimum"].is_object()) return "";
  const json& opt = results["optimum"];
  std::ostringstream md;
  md << "\n## Share of the achievable gain (`wflab optimize`, docs/optimum.md)\n\n";
  for (const char* objective : {"power", "sfo_cost"}) {
    if (!opt.contains(objective)) continue;
    const json& o = opt[objective];
    md << "- optimum of " << (std::string(objective) == "power" ? "the steady power" : "SFO's cost J") << " ("
       << o.value("dir", "") << "/): ";
    if (o.value("status", "") != "ok") {
      md << "**failed**: " << o.value("error", "") << "\n";
      continue;
    }
    md << "P_opt = " << fmt("%.4f", num(o, "farm_power_w") / 1e6) << " MW, J = " << fmt("%.6f", num(o, "cost"))
       << ", max |yaw| " << fmt("%.2f", num(o, "max_abs_yaw_deg")) << "°, from the start " << o.value("start", "") << "; "
       << (o.value("reachable", false) ? "reached by the time stepping" : "**not reached by the time stepping**") << " ("
       << o.value("kind", "") << "); best steady state of any kind: "
       << fmt("%.4f", num(o["best_steady_state_any"], "farm_power_w") / 1e6) << " MW ("
       << (o["best_steady_state_any"].value("reachable", false) ? "reachable" : "not reachable") << ")\n";
  }
  md << "\n| run | gain over greedy [%] | % of the achievable gain, power optimum | % of it, J optimum "
        "| max \\|yaw\\| [deg] | final yaw [deg] | final C'_T |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : results["runs"]) {
    if (r.value("status", "") != "ok" || r.value("controller", "") == "greedy" || !r.contains("achievable_gain_pct")) continue;
    const json& a = r["achievable_gain_pct"];
    std::string yaw, ct;
    if (r.contains("final_commands")) {
      for (const auto& y : r["final_commands"]["yaw_deg"]) yaw += (yaw.empty() ? "" : " ") + fmt("%.1f", y.get<double>());
      for (const auto& c : r["final_commands"]["ct_prime"]) ct += (ct.empty() ? "" : " ") + fmt("%.2f", c.get<double>());
    }
    md << "| " << r.value("label", "") << " | " << fmt("%+.2f", num(r, "gain_pct")) << " | " << fmt("%.1f", num(a, "power"))
       << " | " << fmt("%.1f", num(a, "sfo_cost")) << " | " << fmt("%.2f", num(r, "max_abs_yaw_deg")) << " | " << yaw
       << " | " << ct << " |\n";
  }
  md << "\n(P̄_final − P̄_greedy) / (P_opt − P̄_greedy), P̄ as in the gain column (the run's own greedy baseline), "
        "P_opt the steady power of the optimum's inputs. An optimum that is the last reachable point of a path is a "
        "lower bound of the reachable optimum, so these shares are upper bounds.\n";
  return md.str();
}

}  // namespace wflab::cli
