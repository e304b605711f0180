// `wflab bench` on a small two-turbine case with short run lengths: every output file is there
// and parses, every metric is a finite number, every run folder holds a complete run; a bad
// option gives exit code 2, names the option and the value, and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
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
using Result = wflab::test_support::ProcessResult;
using wflab::test_support::run_cli;

const std::vector<std::string> kLabels = {"greedy", "sfo", "sfo_step_yaw_3", "esc", "esc_gain_yaw_x10", "ampc_rti",
                                          "ampc_rti_spec_delta", "ampc_rti_fixed_step"};

// The two-turbine case of test_cli.cpp: a 30 x 16 grid, runs in milliseconds per step.
class Bench : public wflab::test_support::SmallCaseCliTest {
 protected:
  std::string bench_args() const { return "bench --case " + case_file() + " --out " + out().string() + " --quiet"; }

  void expect_bad_option(const std::string& extra, const std::vector<std::string>& fragments) {
    const Result r = run_cli(bench_args() + " " + extra);
    EXPECT_EQ(r.code, 2) << extra << "\n" << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(out())) << extra << ": a bad option must write nothing";
  }
};

long csv_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  long rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  return rows;
}

using wflab::test_support::csv_column;

void expect_finite_number(const json& j, const std::string& what) {
  ASSERT_TRUE(j.is_number()) << what << " = " << j.dump();
  EXPECT_TRUE(std::isfinite(j.get<double>())) << what;
}

void expect_no_temp_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temp file left: " << e.path();
}
}  // namespace

TEST_F(Bench, SmallCaseWritesEveryOutputWithFiniteMetrics) {
  const std::vector<std::pair<std::string, long>> lengths = {{"greedy", 60}, {"sfo", 20}, {"sfo_step_yaw_3", 20},
                                                             {"esc", 60},    {"esc_gain_yaw_x10", 40}, {"ampc_rti", 2},
                                                             {"ampc_rti_spec_delta", 2}, {"ampc_rti_fixed_step", 2}};
  std::string args = bench_args() + " --spinup 100 --only ";  // every run, the optional one too
  for (const auto& [label, s] : lengths) args += label + (label == lengths.back().first ? "" : ",");
  for (const auto& [label, s] : lengths) args += " --duration " + label + "=" + std::to_string(s);
  const Result r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.output;

  EXPECT_TRUE(fs::exists(out() / "spinup/state.ckp"));
  EXPECT_EQ(csv_rows(out() / "spinup/timeseries.csv"), 100);
  const json spin = json::parse(std::ifstream(out() / "spinup/summary.json"));
  EXPECT_EQ(spin["run"]["steps"], 100);

  const json res = json::parse(std::ifstream(out() / "results.json"));
  EXPECT_TRUE(res["bench"]["complete"].get<bool>());
  expect_finite_number(res["bench"]["wall_s"], "bench.wall_s");
  EXPECT_FALSE(res["machine"]["cpu"].get<std::string>().empty());
  EXPECT_GE(res["machine"]["logical_cores"].get<int>(), 1);
  EXPECT_FALSE(res["wflab"]["git_commit"].get<std::string>().empty());
  EXPECT_FALSE(res["wflab"]["build_type"].get<std::string>().empty());
  for (const char* k : {"P_total_W", "rel_change_last_100s", "wall_s"}) expect_finite_number(res["spinup"][k], k);

  ASSERT_EQ(res["runs"].size(), lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const json& run = res["runs"][i];
    const auto& [label, seconds] = lengths[i];
    SCOPED_TRACE(label);
    EXPECT_EQ(run["label"], label);
    EXPECT_EQ(run["status"], "ok");
    EXPECT_DOUBLE_EQ(run["duration_s"].get<double>(), static_cast<double>(seconds));
    EXPECT_FALSE(run["changes"].get<std::string>().empty());
    EXPECT_GE(run["threads"].get<int>(), 1);
    for (const char* k : {"gain_pct", "gain_last_step_pct", "P_final_W", "P_greedy_W", "update_s_median", "update_s_mean",
                          "update_s_max", "R_max", "R_final", "max_abs_yaw_deg", "wall_s", "plant_step_s_median"})
      expect_finite_number(run[k], k);
    ASSERT_EQ(run["settling"].size(), 4u);  // 2 %, 5 %, 1 % of the gained power, 0.5 % of P_final
    // A settling time only where the band settled: null otherwise (the run's length is none).
    for (const auto& b : run["settling"]) {
      SCOPED_TRACE(b.dump());
      if (b["settled"].get<bool>()) {
        expect_finite_number(b["settle_s"], "settle_s");
        expect_finite_number(b["cumulative_update_s_to_settle"], "cumulative_update_s_to_settle");
      } else {
        EXPECT_TRUE(b["settle_s"].is_null());
        EXPECT_TRUE(b["cumulative_update_s_to_settle"].is_null());
      }
    }
    EXPECT_EQ(run["settle_s"], run["settling"][0]["settle_s"]);
    EXPECT_EQ(run["steps_at_bound_ct"].size(), 2u);
    const fs::path d = out() / label;
    EXPECT_EQ(csv_rows(d / "timeseries.csv"), seconds);
    const json s = json::parse(std::ifstream(d / "summary.json"));
    EXPECT_TRUE(s.contains("metrics"));
    EXPECT_TRUE(fs::exists(d / "fields.csv"));
  }
  EXPECT_EQ(res["runs"][2]["overrides"], json::array({"step_yaw_deg=3"}));
  // Every complete row carries its summary's loads and its greedy baseline's farm DELs (issue 25).
  for (const auto& run : res["runs"]) {
    SCOPED_TRACE(run["label"].get<std::string>());
    ASSERT_TRUE(run["loads"].is_object());
    EXPECT_EQ(run["loads"]["turbines"]["del_thrust_N"].size(), 2u);
    if (run["controller"] != "greedy") {
      EXPECT_GT(run["loads"]["farm"]["del_moment_Nm"].get<double>(), 0.0);
    }
    EXPECT_GE(run["greedy_del_moment_Nm"].get<double>(), 0.0);
  }
  // results.json and every summary.json against their JSON Schemas (docs/schemas/; records.py with jsonschema).
  EXPECT_EQ(res["schema_version"], 1);
  const std::string records = "/usr/bin/python3 " WFLAB_SOURCE_DIR "/python/wflab/records.py ";
  const Result bench_ok = wflab::test_support::run_process(records + "bench-results " + (out() / "results.json").string());
  EXPECT_EQ(bench_ok.code, 0) << bench_ok.output;
  std::string summaries = (out() / "spinup/summary.json").string();
  for (const auto& [label, seconds] : lengths) summaries.append(" ").append((out() / label / "summary.json").string());
  const Result summaries_ok = wflab::test_support::run_process(records + "run-summary " + summaries);
  EXPECT_EQ(summaries_ok.code, 0) << summaries_ok.output;
  // The ampc_rti row runs the author's rule (the AMPC study's choice); the spec's δ_γ = 10° is the
  // sensitivity row.
  const json ampc = json::parse(std::ifstream(out() / "ampc_rti/summary.json"))["controller"]["config"];
  EXPECT_EQ(ampc["step_normalisation"], "shared");
  EXPECT_EQ(ampc["freeze_rule"], "author");
  EXPECT_EQ(ampc["dp_norm"], 0.002);
  EXPECT_EQ(ampc["ct_rate_limit_per_step"], 0.4);
  EXPECT_EQ(ampc["resolved_prediction_first_step_relaxed"], true);
  EXPECT_EQ(res["runs"][5]["paper_method"], "AMPC-RTI");
  const json spec = json::parse(std::ifstream(out() / "ampc_rti_spec_delta/summary.json"))["controller"]["config"];
  EXPECT_EQ(spec["step_normalisation"], "separate");
  EXPECT_EQ(spec["init_step_yaw_deg"], 10.0);
  EXPECT_TRUE(res["runs"][6]["paper_method"].is_null());
  EXPECT_EQ(json::parse(std::ifstream(out() / "sfo_step_yaw_3/summary.json"))["controller"]["config"]["step_yaw_deg"], 3.0);
  EXPECT_DOUBLE_EQ(json::parse(std::ifstream(out() / "esc_gain_yaw_x10/summary.json"))["controller"]["config"]["gain_yaw"],
                   10.0 * json::parse(std::ifstream(out() / "esc/summary.json"))["controller"]["config"]["gain_yaw"].get<double>());

  // Every paper number is compared with a wflab number (all runs ran) and a finite ratio; a
  // settling quantity whose band has not settled in these short runs has none and says so.
  ASSERT_FALSE(res["paper"]["quantities"].empty());
  for (const auto& q : res["paper"]["quantities"]) {
    SCOPED_TRACE(q["quantity"].get<std::string>());
    expect_finite_number(q["paper"], "paper");
    if (q["wflab"].is_null() && q["note"].get<std::string>().ends_with("not settled by the end of the run")) {
      EXPECT_NE(q["quantity"].get<std::string>().find("settle"), std::string::npos);
      EXPECT_TRUE(q["ratio_paper_over_wflab"].is_null());
      continue;
    }
    expect_finite_number(q["wflab"], "wflab");
    expect_finite_number(q["ratio_paper_over_wflab"], "ratio");
  }

  std::ifstream md_in(out() / "results.md");
  std::stringstream md;
  md << md_in.rdbuf();
  for (const char* heading : {"## Runs", "## Loads and actuator activity", "## Settling, every band", "## Against the paper"})
    EXPECT_NE(md.str().find(heading), std::string::npos) << heading;
  for (const auto& label : kLabels) EXPECT_NE(md.str().find("| " + label + " |"), std::string::npos) << label;
  EXPECT_EQ(md.str().find("nan"), std::string::npos);
  expect_no_temp_files(out());
}

TEST_F(Bench, OnlyRunsTheNamedRunsWithScaledLengths) {
  const Result r = run_cli(bench_args() + " --spinup 30 --only esc,greedy --duration-scale 0.001");
  ASSERT_EQ(r.code, 0) << r.output;
  const json res = json::parse(std::ifstream(out() / "results.json"));
  ASSERT_EQ(res["runs"].size(), 2u);
  EXPECT_EQ(res["runs"][0]["label"], "greedy");  // the plan's order, not the option's
  EXPECT_EQ(res["runs"][1]["label"], "esc");
  EXPECT_DOUBLE_EQ(res["runs"][0]["duration_s"].get<double>(), 40.0);  // 40 000 s x 0.001
  EXPECT_FALSE(fs::exists(out() / "sfo"));
  EXPECT_FALSE(fs::exists(out() / "ampc_rti"));
  // The comparison names what is missing instead of inventing it.
  for (const auto& q : res["paper"]["quantities"]) {
    if (q["quantity"].get<std::string>().find("SFO per-update") != std::string::npos) {
      EXPECT_TRUE(q["wflab"].is_null());
    }
  }
}

TEST_F(Bench, BadOptionsGiveExitCode2AndWriteNothing) {
  expect_bad_option("--only esc,sfx", {"--only", "sfx", "did you mean 'sfo'"});
  expect_bad_option("--duration-scale 0", {"--duration-scale", "0"});
  expect_bad_option("--duration sfo=1.5", {"--duration sfo", "1.5", "whole number"});
  expect_bad_option("--duration sfo", {"--duration", "LABEL=SECONDS"});
  expect_bad_option("--duration sfo=10s", {"--duration sfo = 10s", "a finite number"});  // core/number.hpp
  expect_bad_option("--duration sfo=inf", {"--duration sfo = inf", "a finite number"});
  expect_bad_option("--duration nope=10", {"--duration", "nope"});
  expect_bad_option("--spinup -5", {"--spinup", "-5"});
  expect_bad_option("--frobnicate", {"--frobnicate"});
  const Result r = run_cli("bench --case " + (dir_ / "missing.yaml").string() + " --out " + out().string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(Bench, AmpcStudyGroupRunsEveryStudyRunWithItsSettingsAndTable) {
  // 1000 s x 0.01 = 10 s per run: too short for the gain at 50 s (null, "—").
  const Result r = run_cli(bench_args() + " --spinup 60 --only ampc_study --duration-scale 0.01");
  ASSERT_EQ(r.code, 0) << r.output;  // no study run diverges in 10 s (exit 3 would be a failed run)
  const json res = json::parse(std::ifstream(out() / "results.json"));
  const std::vector<std::string> study = {"ampc_study_author",           "ampc_study_author_separate",
                                          "ampc_study_author_no_freeze", "ampc_study_author_no_rate_limit",
                                          "ampc_study_author_unrelaxed", "ampc_study_separate_yaw_1deg",
                                          "ampc_study_spec_delta",       "ampc_study_sfo"};
  ASSERT_EQ(res["runs"].size(), study.size());
  for (std::size_t i = 0; i < study.size(); ++i) {
    const json& run = res["runs"][i];
    SCOPED_TRACE(study[i]);
    EXPECT_EQ(run["label"], study[i]);
    ASSERT_TRUE(run.contains("study"));
    const json& st = run["study"];
    EXPECT_EQ(st["steps"], 10);
    EXPECT_TRUE(st["gain_at_pct"]["50"].is_null());
    expect_finite_number(st["max_abs_yaw_deg"], "max_abs_yaw_deg");
    expect_finite_number(st["update_s_median"], "update_s_median");
    expect_finite_number(st["R_max"], "R_max");
    // The fallbacks are the updates whose base_failures column says 1, 2, 3 (counted here from
    // the run's own timeseries.csv, not from the bench's count).
    const auto failures = csv_column(out() / study[i] / "timeseries.csv", "base_failures");
    ASSERT_EQ(failures.size(), study[i] == "ampc_study_sfo" ? 0u : 10u);  // SFO has no fallback plans
    long level[4] = {0, 0, 0, 0};
    for (double f : failures) {
      ASSERT_TRUE(f == 0 || f == 1 || f == 2 || f == 3) << f;
      ++level[static_cast<int>(f)];
    }
    EXPECT_EQ(st["fallbacks"]["hold"].get<long>(), level[1]);
    EXPECT_EQ(st["fallbacks"]["greedy"].get<long>(), level[2]);
    EXPECT_EQ(st["fallbacks"]["greedy_unoptimised"].get<long>(), level[3]);
  }
  // Each flipped run differs from the author's rule in its one setting.
  const auto config = [&](const std::string& label) {
    return json::parse(std::ifstream(out() / label / "summary.json"))["controller"]["config"];
  };
  const json author = config("ampc_study_author");
  EXPECT_EQ(author["step_normalisation"], "shared");
  EXPECT_EQ(author["init_step_ct"], 4.0);
  EXPECT_EQ(author["dp_norm"], 0.002);
  EXPECT_EQ(author["freeze_rule"], "author");
  EXPECT_EQ(author["ct_rate_limit_per_step"], 0.4);
  EXPECT_EQ(author["resolved_prediction_first_step_relaxed"], true);
  EXPECT_EQ(author["horizon_steps"], 200);
  EXPECT_EQ(author["control_horizon_steps"], 200);
  EXPECT_EQ(author["receding_steps"], 1);
  const std::vector<std::pair<std::string, std::vector<std::string>>> flips = {
      {"ampc_study_author_separate", {"step_normalisation", "init_step_yaw_deg"}},
      {"ampc_study_author_no_freeze", {"dp_norm"}},
      {"ampc_study_author_no_rate_limit", {"ct_rate_limit_per_step"}},
      {"ampc_study_author_unrelaxed", {"prediction_first_step_relaxed", "resolved_prediction_first_step_relaxed"}}};
  for (const auto& [label, keys] : flips) {
    const json c = config(label);
    for (const auto& [k, v] : author.items()) {
      const bool flipped = std::find(keys.begin(), keys.end(), k) != keys.end();
      EXPECT_EQ(c[k] != v, flipped) << label << ": " << k;
    }
  }
  EXPECT_EQ(config("ampc_study_author_separate")["init_step_yaw_deg"], 1.0);
  EXPECT_EQ(config("ampc_study_spec_delta")["init_step_yaw_deg"], 10.0);
  EXPECT_EQ(config("ampc_study_separate_yaw_1deg")["init_step_yaw_deg"], 1.0);

  std::ifstream md_in(out() / "results.md");
  std::stringstream md;
  md << md_in.rdbuf();
  EXPECT_NE(md.str().find("## AMPC study"), std::string::npos);
  for (const auto& label : study) EXPECT_NE(md.str().find("| " + label + " |"), std::string::npos) << label;
  EXPECT_EQ(md.str().find("nan"), std::string::npos);
}

TEST_F(Bench, TheDefaultBenchHasNoStudyRuns) {
  const Result r = run_cli(bench_args() + " --spinup 30 --duration-scale 0.001");
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.output;
  const json res = json::parse(std::ifstream(out() / "results.json"));
  ASSERT_FALSE(res["runs"].empty());
  for (const auto& run : res["runs"]) EXPECT_EQ(run["label"].get<std::string>().rfind("ampc_study", 0), std::string::npos) << run["label"];
}

TEST_F(Bench, ARunWhoseOutputCannotBeReadBackIsAFailedRowAndTheOtherRunsGoOn) {
  // --debug-damage (hidden, fault injection): greedy's summary.json cut in half, the study run's
  // timeseries.csv with an empty cell; sfo between them must still run and be recorded.
  const Result r = run_cli(bench_args() +
                           " --spinup 30 --only greedy,sfo,ampc_study_sfo --duration greedy=10 --duration sfo=5"
                           " --duration ampc_study_sfo=5 --debug-damage greedy=summary --debug-damage ampc_study_sfo=timeseries");
  EXPECT_EQ(r.code, 4) << "an unreadable run record is an I/O failure\n" << r.output;
  const json res = json::parse(std::ifstream(out() / "results.json"));
  EXPECT_TRUE(res["bench"]["complete"].get<bool>());
  ASSERT_EQ(res["runs"].size(), 3u);
  const json& greedy = res["runs"][0];
  EXPECT_EQ(greedy["status"], "failed");
  EXPECT_EQ(greedy["error_kind"], "io");
  const std::string ge = greedy["error"].get<std::string>();
  EXPECT_NE(ge.find("greedy/summary.json"), std::string::npos) << ge;
  EXPECT_NE(ge.find("not valid JSON"), std::string::npos) << ge;
  const json& sfo = res["runs"][1];
  EXPECT_EQ(sfo["label"], "sfo");
  EXPECT_EQ(sfo["status"], "ok");
  expect_finite_number(sfo["gain_pct"], "sfo gain_pct");
  const json& study = res["runs"][2];
  EXPECT_EQ(study["status"], "failed");
  EXPECT_EQ(study["error_kind"], "io");
  const std::string se = study["error"].get<std::string>();
  for (const char* f : {"ampc_study_sfo/timeseries.csv", "row 1", "P_total_W", "empty cell"})
    EXPECT_NE(se.find(f), std::string::npos) << "missing '" << f << "' in " << se;
  std::ifstream md_in(out() / "results.md");
  std::stringstream md;
  md << md_in.rdbuf();
  EXPECT_NE(md.str().find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.str().find("- greedy: cannot read back"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("- ampc_study_sfo: cannot read back"), std::string::npos) << md.str();
  EXPECT_EQ(md.str().find("nan"), std::string::npos);

  fs::remove_all(out());
  expect_bad_option("--only sfo --debug-damage esc=summary", {"--debug-damage", "esc=summary"});
  expect_bad_option("--only sfo --debug-damage sfo=fields", {"--debug-damage", "sfo=fields"});
}

TEST_F(Bench, OptimumGivesEveryRunItsShareOfTheAchievableGain) {
  const Result r = run_cli(bench_args() + " --spinup 200 --only greedy,sfo,sfo_wfsim_linear,optimum --duration-scale 0.02");
  ASSERT_EQ(r.code, 0) << r.output;
  const json res = json::parse(std::ifstream(out() / "results.json"));
  ASSERT_TRUE(res.contains("optimum"));
  for (const char* objective : {"power", "sfo_cost"}) {
    SCOPED_TRACE(objective);
    const json& o = res["optimum"][objective];
    ASSERT_EQ(o["status"], "ok") << o.dump();
    expect_finite_number(o["farm_power_w"], "farm_power_w");
    EXPECT_TRUE(fs::exists(out() / ("optimum_" + std::string(objective)) / "optimum.json"));
    // Started from greedy, both SFO runs' final inputs and two random points.
    const json doc = json::parse(std::ifstream(out() / ("optimum_" + std::string(objective)) / "optimum.json"));
    ASSERT_EQ(doc["starts"].size(), 5u);
    EXPECT_EQ(doc["starts"][1]["name"], "sfo_end_point");
    EXPECT_EQ(doc["starts"][2]["name"], "sfo_wfsim_linear_end_point");
  }
  const json& wl = res["runs"][2];
  EXPECT_EQ(wl["label"], "sfo_wfsim_linear");
  EXPECT_EQ(wl["overrides"], json::array({"sensitivity=wfsim_linear"}));
  EXPECT_EQ(json::parse(std::ifstream(out() / "sfo_wfsim_linear/summary.json"))["controller"]["config"]["sensitivity"],
            "wfsim_linear");
  for (const auto& run : res["runs"]) {
    SCOPED_TRACE(run["label"].get<std::string>());
    const double p_opt = res["optimum"]["power"]["farm_power_w"].get<double>();
    const double expected = 100.0 * (run["P_final_W"].get<double>() - run["P_greedy_W"].get<double>()) /
                            (p_opt - run["P_greedy_W"].get<double>());
    EXPECT_DOUBLE_EQ(run["achievable_gain_pct"]["power"].get<double>(), expected);
    EXPECT_TRUE(run["final_commands"].contains("yaw_deg"));
  }
  std::stringstream md;
  md << std::ifstream(out() / "results.md").rdbuf();
  EXPECT_NE(md.str().find("Share of the achievable gain"), std::string::npos);
  EXPECT_NE(md.str().find("| sfo_wfsim_linear |"), std::string::npos);
}
