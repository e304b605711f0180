// `wflab bench --only ampc_design` (issue 24 item 4) on the small two-turbine case of
// test_bench.cpp with short runs: the design study's numbers from each run's own timeseries, its
// table and the pick of its rule. Label long: about 30 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_process.hpp"
#include "../support/small_case_cli.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using wflab::test_support::run_cli;
using Result = wflab::test_support::ProcessResult;

using wflab::test_support::csv_column;

class Bench : public wflab::test_support::SmallCaseCliTest {
 protected:
  std::string bench_args() const { return "bench --case " + case_file() + " --out " + out().string() + " --quiet"; }
};
}  // namespace

// Issue 24 item 4: the design study's group, its numbers from each run's own timeseries, its
// table and the pick of the rule (ampc_design_pick).
TEST_F(Bench, AmpcDesignGroupRunsItsConfigurationsWithEnergiesTargetsAndThePick) {
  // 3000 s x 0.04 = 120 s per AMPC run (SFO 400 s): energies over 500 s and more are null for
  // them. The group's rows with the new choices, and its SFO reference.
  const std::vector<std::string> design = {"ampc_design_sfo", "ampc_design_author", "ampc_design_steady_200_guess"};
  std::string only;
  for (const auto& l : design) only += (only.empty() ? "" : ",") + l;
  const Result r = run_cli(bench_args() + " --spinup 60 --only " + only + " --duration-scale 0.04");
  ASSERT_EQ(r.code, 0) << r.output;
  const json res = json::parse(std::ifstream(out() / "results.json"));
  ASSERT_EQ(res["runs"].size(), design.size());
  const double p_greedy = res["spinup"]["P_total_W"].get<double>();
  for (std::size_t i = 0; i < design.size(); ++i) {
    const json& run = res["runs"][i];
    SCOPED_TRACE(design[i]);
    EXPECT_EQ(run["label"], design[i]);
    const json& d = run["study"]["design"];
    const auto p = csv_column(out() / design[i] / "timeseries.csv", "P_total_W");
    EXPECT_EQ(d["steps"].get<std::size_t>(), p.size());
    EXPECT_TRUE(d["energy_J"]["500"].is_null());  // every run here is shorter than 500 s
    double last = 0, lowest = 1e300;
    for (std::size_t k = p.size() - 100; k < p.size(); ++k) last += p[k] / 100;
    for (std::size_t k = 100; k < p.size(); ++k) lowest = std::min(lowest, p[k]);
    EXPECT_NEAR(d["p_last_100_W"].get<double>(), last, 1e-9 * last);
    EXPECT_NEAR(d["min_gain_after_100s_pct"].get<double>(), 100 * (lowest - p_greedy) / p_greedy, 1e-9);
  }
  const json cfg = json::parse(std::ifstream(out() / "ampc_design_steady_200_guess/summary.json"))["controller"]["config"];
  EXPECT_EQ(cfg["terminal_weight"], 200.0);
  EXPECT_EQ(cfg["terminal_cost"], "steady_power");
  EXPECT_EQ(cfg["initial_guess"], "steady_optimum");
  EXPECT_EQ(cfg["dp_norm"], 0.0);
  EXPECT_EQ(cfg["threads"], 1);
  EXPECT_TRUE(cfg["resolved_initial_guess"].is_object());
  std::ifstream md_in(out() / "results.md");
  std::stringstream md;
  md << md_in.rdbuf();
  EXPECT_NE(md.str().find("## AMPC design study"), std::string::npos);
  EXPECT_EQ(md.str().find("## AMPC study"), std::string::npos) << "the design runs are not the issue-10 study's";
  for (const auto& label : design) EXPECT_NE(md.str().find("| " + label + " |"), std::string::npos) << label;
  const auto pick = md.str().find("**ampc_rti_best by the rule**");
  ASSERT_NE(pick, std::string::npos);
  EXPECT_NE(md.str().find("`ampc_design_", pick), std::string::npos);
  EXPECT_EQ(md.str().find("nan"), std::string::npos);
}

