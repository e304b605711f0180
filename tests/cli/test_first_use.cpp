// What a newcomer meets first (issue 29): a value that cannot take effect is reported, not run
// silently; the console and the files use one name for one meaning; messages name keys as the
// file spells them and turbines as the outputs do; help and check-config say what they mean.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_process.hpp"
#include "../support/scratch_dir.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using Result = wflab::test_support::ProcessResult;
using wflab::test_support::run_cli;

std::string repo(const std::string& rel) { return std::string(WFLAB_SOURCE_DIR) + "/" + rel; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class FirstUse : public wflab::test_support::ScratchDirTest {
 protected:
  // The two-turbine case of test_cli.cpp, with an inflow section of our choosing.
  std::string small_case(const std::string& inflow, const std::string& name = "case.yaml") const {
    return write(name, "name: small\n"
                       "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n" +
                           inflow +
                           "turbine: {diameter_m: 100}\n"
                           "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n");
  }
  static void expect_has(const std::string& text, const std::vector<std::string>& fragments) {
    for (const auto& f : fragments) EXPECT_NE(text.find(f), std::string::npos) << "missing '" << f << "' in:\n" << text;
  }
};

std::string paper_with(const std::string& from, const std::string& to) {
  std::string s = read(repo("cases/paper_3x3.yaml"));
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

const std::string kScheduleAt3000 =
    "inflow:\n  u_ms: 6.0\n  schedule:\n    - {t_s: 3000, u_ms: 8}\n    - {t_s: 3300, u_ms: 9, v_ms: 0.5}\n";
}  // namespace

// Item 1: a schedule sets the inflow at every time; a u_ms that differs is named, with the schedule.
TEST_F(FirstUse, AScheduleThatOverridesTheConstantInflowIsReported) {
  const auto c = small_case(kScheduleAt3000);
  const Result check = run_cli("check-config " + c);
  ASSERT_EQ(check.code, 0) << check.output;
  expect_has(check.output, {"warning: inflow.u_ms = 6 m/s", "take no effect: inflow.schedule", "t = 3000 s", "u = 8"});
  const Result run = run_cli("run --case " + c + " --duration 2 --out " + path("out"));
  ASSERT_EQ(run.code, 0) << run.output;
  expect_has(run.output, {"wflab run: warning: inflow.u_ms = 6 m/s", "inflow.schedule"});
  // --inflow replaces the schedule: the warning names the flag.
  const auto csv = write("inflow.csv", "t_s,u_ms,v_ms\n0,9,0\n");
  const Result flag = run_cli("run --case " + c + " --duration 2 --inflow " + csv + " --out " + path("out2"));
  ASSERT_EQ(flag.code, 0) << flag.output;
  expect_has(flag.output, {"inflow.u_ms = 6 m/s", "--inflow " + csv});

  // u_ms equal to the schedule's value at t = 0: nothing to report.
  const auto agree = small_case("inflow:\n  u_ms: 8.0\n  schedule:\n    - {t_s: 3000, u_ms: 8}\n    - {t_s: 3300, u_ms: 9}\n",
                                "agree.yaml");
  const Result quiet = run_cli("check-config " + agree);
  ASSERT_EQ(quiet.code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("inflow.u_ms"), std::string::npos) << quiet.output;
}

TEST_F(FirstUse, ASweepOverTheConstantInflowOfAScheduledCaseIsRefused) {
  small_case(kScheduleAt3000);
  const auto s = write("sweep.yaml", "base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\n"
                                     "dimensions:\n  inflow.u_ms: [7, 9]\n");
  const Result r = run_cli("sweep " + s + " --out " + path("out") + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {s + ": dimensions.inflow.u_ms[0]: inflow.u_ms = 7", "inflow.schedule", "take no effect"});
  EXPECT_FALSE(fs::exists(path("out"))) << "bad input must write nothing";
}

// Item 8: check-config shows the schedule's values, not only its times.
TEST_F(FirstUse, CheckConfigPrintsTheScheduleValues) {
  const Result r = run_cli("check-config " + small_case(kScheduleAt3000));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_has(r.output, {"inflow schedule, 2 points", "t = 3000 s: u = 8, v = 0 m/s (speed 8 m/s, direction 0 deg)",
                        "t = 3300 s: u = 9, v = 0.5 m/s"});
  const Result constant = run_cli("check-config " + repo("cases/paper_3x3.yaml"));
  expect_has(constant.output, {"inflow u = 8, v = 0 m/s (constant)"});
}

// Item 3: the console says which power it prints, and the final window's mean by the name
// summary.json uses, with its window.
TEST_F(FirstUse, TheConsoleNamesTheLastStepAndTheFinalWindow) {
  const auto c = small_case("inflow: {u_ms: 8.0}\n");
  const Result r = run_cli("run --case " + c + " --duration 30 --controller greedy --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const json s = json::parse(std::ifstream(path("out/summary.json")));
  char last[64], mean[64];
  std::snprintf(last, sizeof last, "P at the last step %.6g W", s["final"]["P_total_W"].get<double>());
  std::snprintf(mean, sizeof mean, "P_final (mean of the last 30 steps) %.6g W", s["metrics"]["P_final_W"].get<double>());
  expect_has(r.output, {last, mean});
  EXPECT_EQ(r.output.find("final P ="), std::string::npos) << r.output;
  // A bound given in degrees reads back as given (not -29.999999999999996).
  EXPECT_EQ(s["controller"]["bounds"]["yaw_min_deg"].get<double>(), -30.0);
  EXPECT_EQ(s["controller"]["bounds"]["yaw_max_deg"].get<double>(), 30.0);
}

// Item 4: a misspelt key of a margin domain is named, with the nearest key of either form.
TEST_F(FirstUse, AMisspeltMarginKeyIsNamedWithTheNearest) {
  const std::string rest = "inflow: {u_ms: 8}\nturbine: {diameter_m: 100}\n"
                           "farm: {grid: {rows: 2, columns: 2, spacing_x_D: 5, spacing_y_D: 3}}\n";
  const auto a = write("a.yaml", "domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_laterl_D: 3, cell_x_D: 0.5, "
                                 "cell_y_D: 0.5}\n" + rest);
  Result r = run_cli("check-config " + a);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {"domain.margin_laterl_D = 3: unknown key; did you mean 'margin_lateral_D'?",
                        "margin_upstream_D, margin_downstream_D, margin_lateral_D, cell_x_D, cell_y_D for a margin domain"});
  // Only the misspelt key of an explicit-looking domain: the same hint, both forms listed.
  const auto b = write("b.yaml", "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16, margin_lateral_d: 3}\n"
                                 "inflow: {u_ms: 8}\nturbine: {diameter_m: 100}\nfarm: {turbines: [{x_m: 300, y_m: 420}]}\n");
  r = run_cli("check-config " + b);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {"domain.margin_lateral_d = 3: unknown key; did you mean 'margin_lateral_D'?",
                        "length_x_m, length_y_m, nx, ny for an explicit domain"});
}

// Item 5: a turbine outside the domain gets the range where it fits the first time, and the name
// T9 that check-config and the outputs use beside its key path.
TEST_F(FirstUse, ATurbineOutsideTheDomainGetsTheTrueRangeAndItsName) {
  const auto far = write("far.yaml", paper_with("{x_m: 1663.9, y_m: 391.9}", "{x_m: 2700, y_m: 391.9}"));
  Result r = run_cli("check-config " + far);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {"farm.turbines[8].x_m = 2700: T9: ", "(77.1061, 2390.29] m"});
  const auto near = write("near.yaml", paper_with("{x_m: 1663.9, y_m: 391.9}", "{x_m: 2480, y_m: 391.9}"));
  r = run_cli("check-config " + near);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {"farm.turbines[8].x_m = 2480: T9: the rotor is too close to the outlet edge", "(77.1061, 2390.29] m"});
  const auto same = write("same.yaml", paper_with("{x_m: 1663.9, y_m: 391.9}", "{x_m: 1668.8, y_m: 1150.3}"));
  r = run_cli("check-config " + same);
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {"T9: shares forcing cells with farm.turbines[6] (T7)"});
}

// Item 6: sweep messages name the sweep file and say "controller" once; the progress counts
// spin-ups apart from scenarios; a sweep with no numeric dimension still draws its gains.
TEST_F(FirstUse, SweepMessagesProgressAndFigures) {
  small_case("inflow: {u_ms: 8.0}\n");
  const auto bad = write("bad.yaml", "base_case: case.yaml\nduration_s: 10\ndimensions:\n  controller: [greedy, SFO]\n");
  Result r = run_cli("sweep " + bad + " --out " + path("bad_out") + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  expect_has(r.output, {bad + ": dimensions.controller[1]: controller = SFO", "did you mean 'sfo'"});
  EXPECT_EQ(r.output.find("controller controller"), std::string::npos) << r.output;

  const auto s = write("two.yaml", "base_case: case.yaml\nspinup_s: 5\nduration_s: 5\ndimensions:\n  controller: [greedy, sfo]\n");
  r = run_cli("sweep " + s + " --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_has(r.output, {"[spin-up 1/1]", "[1/2]", "[2/2]"});
  EXPECT_EQ(r.output.find("[3/3]"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(path("out/figures/gain_by_scenario.png"))) << r.output;
}

// Item 7: --help shows the option's type and no default for a required option.
TEST_F(FirstUse, RunHelpShowsTypesWithoutValidatorNamesOrFakeDefaults) {
  const Result r = run_cli("run --help");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_has(r.output, {"--duration FLOAT REQUIRED"});
  EXPECT_EQ(r.output.find(":NUMBER"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("FLOAT:NUMBER=0"), std::string::npos) << r.output;
  const Result o = run_cli("optimize --help");
  EXPECT_EQ(o.output.find(":INTEGER"), std::string::npos) << o.output;
}

// Issue 26 item 11: a row that diverges by design is a documented result, not a failure; any other
// numerical failure still is one (exit 3).
TEST_F(FirstUse, ARowThatDivergesByDesignIsReportedAsDocumented) {
  const auto c = small_case("inflow: {u_ms: 8.0}\n");
  const std::string args = "bench --case " + c + " --spinup 10 --only greedy,sfo,ampc_rti_spec_delta --duration-scale 0.001";
  Result r = run_cli(args + " --out " + path("expected") + " --debug-damage ampc_rti_spec_delta=diverge");
  EXPECT_EQ(r.code, 0) << r.output;
  expect_has(r.output, {"ampc_rti_spec_delta diverged", "as documented"});
  EXPECT_EQ(r.output.find("FAILED"), std::string::npos) << r.output;
  json res = json::parse(std::ifstream(path("expected/results.json")));
  ASSERT_EQ(res["runs"].size(), 3u);
  EXPECT_EQ(res["runs"][2]["status"], "failed");
  EXPECT_EQ(res["runs"][2]["expected_failure"], true);
  const std::string md = read(path("expected/results.md"));
  expect_has(md, {"diverged, as documented (see below)", "diverges by design, as documented in docs/reproducing-the-paper.md"});
  // Issue 29 item 2: a band that has not settled (SFO's, in 10 s here) has no settling time:
  // null in results.json, "not settled" in the tables (not the run's length).
  int unsettled = 0;
  for (const auto& b : res["runs"][1]["settling"]) {
    if (b["settled"].get<bool>()) continue;
    ++unsettled;
    EXPECT_TRUE(b["settle_s"].is_null()) << b.dump();
    expect_has(md, {"| sfo | " + b["band"].get<std::string>() + " | no | " + std::to_string(b["k_s"].get<long>()) +
                    " | not settled |"});
  }
  EXPECT_GT(unsettled, 0) << res["runs"][1]["settling"].dump();

  r = run_cli(args + " --out " + path("unexpected") + " --debug-damage sfo=diverge");
  EXPECT_EQ(r.code, 3) << r.output;
  expect_has(r.output, {"sfo FAILED"});
  res = json::parse(std::ifstream(path("unexpected/results.json")));
  EXPECT_EQ(res["runs"][1]["status"], "failed");
  EXPECT_EQ(res["runs"][1]["expected_failure"], false);
  EXPECT_EQ(read(path("unexpected/results.md")).find("as documented"), std::string::npos);
}
