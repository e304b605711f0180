// The CLI as a user meets it: every documented bad input gives exit code 2 and a message that
// names the key and the value, and writes nothing; a numerical failure gives exit code 3 and no
// results; a good run writes parseable outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "../support/run_process.hpp"
#include "../support/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {
using Result = wflab::test_support::ProcessResult;
using wflab::test_support::run_cli;

std::string repo(const std::string& rel) { return std::string(WFLAB_SOURCE_DIR) + "/" + rel; }

class Cli : public wflab::test_support::ScratchDirTest {
 protected:
  // A small two-turbine case: quick to run.
  std::string small_case(const std::string& extra_turbine_lines = "") const {
    return write("case.yaml", "name: small\n"
                              "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                              "inflow: {u_ms: 8.0}\n"
                              "turbine: {diameter_m: 100}\n"
                              "solver: {linear_solver: gmres}\n"
                              "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n" +
                                  extra_turbine_lines);
  }
  // Asserts a bad-input failure: exit 2, the message names every fragment, no output folder.
  void expect_bad_input(const std::string& args, const std::vector<std::string>& fragments) {
    const std::string out = path("out");
    const Result r = run_cli(args + " --out " + out);
    EXPECT_EQ(r.code, 2) << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << "bad input must write nothing";
  }
};

std::string case_with(const std::string& from, const std::string& to) {
  std::ifstream in(repo("cases/paper_3x3.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}
}  // namespace

TEST_F(Cli, GoodRunWritesEveryOutput) {
  const auto c = small_case();
  const Result r = run_cli("run --case " + c + " --duration 20 --out " + path("out") + " --ct 2,1.5 --yaw 0,10");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream ts(path("out/timeseries.csv"));
  std::string header, line;
  std::getline(ts, header);
  EXPECT_EQ(header, "t_s,P_total_W,P_1_W,P_2_W,U_1_ms,U_2_ms,CT_1,CT_2,yaw_1_deg,yaw_2_deg,F_1_N,F_2_N,M_1_Nm,M_2_Nm,inflow_u_ms,inflow_v_ms,update_s");
  int rows = 0;
  std::string first;
  while (std::getline(ts, line)) {
    if (rows == 0) first = line;
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  EXPECT_EQ(first.substr(0, 2), "1,");
  EXPECT_NE(first.find(",2,1.5,0,10,"), std::string::npos) << first;
  const auto summary = nlohmann::json::parse(std::ifstream(path("out/summary.json")));
  EXPECT_EQ(summary["solver_backend"], "gmres");
  EXPECT_EQ(summary["run"]["steps"], 20);
  EXPECT_EQ(summary["final"]["P_W"].size(), 2u);
  // loads: turbine 2 yaws from the initial 0 to 10 deg and C'_T from 2 to 1.5 in the first step
  EXPECT_EQ(summary["loads"]["turbines"]["del_thrust_N"].size(), 2u);
  EXPECT_DOUBLE_EQ(summary["loads"]["turbines"]["yaw_travel_deg"][1].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(summary["loads"]["farm"]["ct_travel"].get<double>(), 0.5);
  EXPECT_EQ(summary["loads"]["farm"]["yaw_reversals"], 0);
  EXPECT_EQ(summary["loads"]["equivalent_cycles"], 20.0);
  EXPECT_EQ(summary["case"]["farm"]["turbines"].size(), 2u);
  EXPECT_TRUE(summary["wflab"].contains("git_commit"));
  EXPECT_GT(summary["timing"]["median_step_s"].get<double>(), 0.0);
  std::ifstream fields(path("out/fields.csv"));
  std::getline(fields, header);
  EXPECT_EQ(header, "i,j,x_m,y_m,u_ms,v_ms");
  int frows = 0;
  while (std::getline(fields, line)) ++frows;
  EXPECT_EQ(frows, 30 * 16);
  for (const auto& e : fs::directory_iterator(path("out")))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temp file left: " << e.path();
}

TEST_F(Cli, InitialCommandsAreWhereTheControllerStarts) {
  // SFO with zero step sizes keeps its q_{-1}: the inputs of --initial-commands (run a's final
  // ones), not greedy's.
  const auto c = small_case();
  ASSERT_EQ(run_cli("run --case " + c + " --duration 5 --ct 1.5,1.2 --yaw 10,-5 --out " + path("a")).code, 0);
  const Result r = run_cli("run --case " + c + " --duration 5 --controller sfo --set step_ct=0 --set step_yaw_deg=0 "
                           "--initial-commands " + path("a") + " --out " + path("b"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream ts(path("b/timeseries.csv"));
  std::string line;
  std::getline(ts, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const std::vector<std::pair<std::string, double>> expected{{"CT_1", 1.5}, {"CT_2", 1.2}, {"yaw_1_deg", 10.0}, {"yaw_2_deg", -5.0}};
  int rows = 0;
  while (std::getline(ts, line)) {
    std::vector<double> v;
    for (std::stringstream row(line); std::getline(row, line, ',');) v.push_back(std::stod(line));
    for (const auto& [name, value] : expected) {
      const auto col = std::find(header.begin(), header.end(), name) - header.begin();
      ASSERT_LT(static_cast<std::size_t>(col), v.size()) << name;
      EXPECT_NEAR(v[static_cast<std::size_t>(col)], value, 1e-12) << name << " at row " << rows;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 5);
  const auto summary = nlohmann::json::parse(std::ifstream(path("b/summary.json")));
  EXPECT_EQ(summary["run"]["initial_commands"], path("a"));
  expect_bad_input("run --case " + c + " --duration 5 --controller sfo --initial-commands " + path("nothing"),
                   {"--initial-commands", "nothing"});
  const auto three = write("three.json", R"({"objective": "power", "best": {"ct": [2, 2, 2], "yaw_deg": [0, 0, 0]}})");
  expect_bad_input("run --case " + c + " --duration 5 --controller sfo --initial-commands " + three,
                   {"--initial-commands", "three.json", "2 turbines"});
  // A summary without schema_version (an older wflab's) is refused, named by the option.
  const auto old = write("old.json", R"({"final": {"commands": {"ct_prime": [2, 2], "yaw_deg": [0, 0]}}})");
  expect_bad_input("run --case " + c + " --duration 5 --controller sfo --initial-commands " + old,
                   {"--initial-commands", "old.json", "schema_version"});
}

TEST_F(Cli, SaveAndLoadStateContinuesTheRunBitIdentically) {
  const auto c = small_case();
  ASSERT_EQ(run_cli("run --case " + c + " --duration 40 --out " + path("full")).code, 0);
  ASSERT_EQ(run_cli("run --case " + c + " --duration 25 --out " + path("a") + " --save-state " + path("s.ckp")).code, 0);
  const Result r = run_cli("run --case " + c + " --duration 15 --out " + path("b") + " --load-state " + path("s.ckp"));
  ASSERT_EQ(r.code, 0) << r.output;
  auto lines = [](const std::string& f) {  // without the last column (update_s: a wall time)
    std::ifstream in(f);
    std::vector<std::string> v;
    std::string l;
    while (std::getline(in, l)) v.push_back(f.find("timeseries") != std::string::npos ? l.substr(0, l.rfind(',')) : l);
    return v;
  };
  const auto full = lines(path("full/timeseries.csv"));
  const auto b = lines(path("b/timeseries.csv"));
  ASSERT_EQ(b.size(), 16u);
  EXPECT_EQ(b[1].substr(0, 3), "26,");  // time continues from the checkpoint
  for (std::size_t k = 1; k < b.size(); ++k) EXPECT_EQ(b[k], full[25 + k]) << "row " << k;
  EXPECT_EQ(lines(path("b/fields.csv")), lines(path("full/fields.csv")));
}

TEST_F(Cli, InputScheduleHoldsEachRowFromItsTime) {
  const auto c = small_case();
  const auto s = write("in.csv", "t_s,CT_1,CT_2,yaw_1_deg,yaw_2_deg\n0,2,2,0,0\n5,1,1.5,10,-5\n");
  const Result r = run_cli("run --case " + c + " --duration 8 --inputs " + s + " --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream ts(path("out/timeseries.csv"));
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(ts, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 9u);
  // Step k runs from t = k-1 to k: steps 1..5 use row t = 0, steps 6.. use row t = 5.
  EXPECT_NE(rows[5].find(",2,2,0,0,"), std::string::npos) << rows[5];
  EXPECT_NE(rows[6].find(",1,1.5,10,-5,"), std::string::npos) << rows[6];
}

TEST_F(Cli, CheckConfigAcceptsThePaperCase) {
  const Result r = run_cli("check-config " + repo("cases/paper_3x3.yaml"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3239 unknowns"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("T9 at (1663.9, 391.9) m: column 33, rotor rows 6..8"), std::string::npos) << r.output;
}

TEST_F(Cli, BadCaseFilesAreRefusedWithKeyAndValue) {
  struct Bad {
    std::string from, to;
    std::vector<std::string> fragments;
  };
  const std::vector<Bad> cases = {
      {"nx: 50", "nxx: 50", {"bad.yaml: domain.nxx", "did you mean", "nx"}},                  // unknown key
      {"nx: 50", "nx: fifty", {"domain.nx", "fifty"}},                               // wrong type
      {"diameter_m: 126.4, ", "", {"turbine.diameter_m"}},                            // missing key
      {"nx: 50", "nx: 4", {"domain.nx", "4"}},                                        // grid too small
      {"density_kg_m3: 1.2", "density_kg_m3: -1.2", {"air.density_kg_m3", "-1.2"}},   // out of range
      {"{x_m: 1663.9, y_m: 391.9}", "{x_m: 5200, y_m: 391.9}", {"farm.turbines[8].x_m", "5200"}},  // outside
      {"diameter_m: 126.4", "diameter_m: 20", {"diameter", "20"}},                   // rotor < one cell
      {"{x_m: 1663.9, y_m: 391.9}", "{x_m: 1668.8, y_m: 1150.3}", {"farm.turbines[8]", "farm.turbines[6]"}},  // same cells
      {"nx: 50", "nx: [50", {"bad.yaml", "not valid YAML", "line 7"}},                                                 // does not parse
  };
  for (const auto& b : cases) {
    const auto f = write("bad.yaml", case_with(b.from, b.to));
    SCOPED_TRACE(b.to);
    expect_bad_input("run --case " + f + " --duration 10", b.fragments);
    const Result r = run_cli("check-config " + f);
    EXPECT_EQ(r.code, 2) << r.output;
  }
}

TEST_F(Cli, SeveralProblemsAreReportedTogether) {
  auto text = case_with("nx: 50", "nx: 4");
  const auto pos = text.find("density_kg_m3: 1.2");
  text.replace(pos, 18, "density: 1.2");
  const auto f = write("bad.yaml", text);
  expect_bad_input("run --case " + f + " --duration 10", {"domain.nx", "air.density", "did you mean"});
}

TEST_F(Cli, BadCommandLinesAreRefused) {
  const auto c = small_case();
  expect_bad_input("run --case " + path("missing.yaml") + " --duration 10", {"missing.yaml"});
  expect_bad_input("run --case " + c + " --duration -5", {"--duration", "-5"});
  expect_bad_input("run --case " + c + " --duration 2.5", {"--duration", "2.5"});
  expect_bad_input("run --case " + c + " --duration 10 --ct 2,2,2", {"--ct", "2,2,2", "2"});
  expect_bad_input("run --case " + c + " --duration 10 --ct abc", {"--ct", "abc"});
  expect_bad_input("run --case " + c + " --duration 10 --ct 11", {"--ct", "11"});
  expect_bad_input("run --case " + c + " --duration 10 --yaw 95", {"--yaw", "95"});
  expect_bad_input("run --case " + c + " --duration 10 --linear-solver kluu", {"--linear-solver", "kluu", "klu"});
  const auto s = write("in.csv", "t_s,CT_1,CT_2,yaw_1_deg,yaw_2_deg\n0,2,2,0,0\n");
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + s + " --ct 2", {"--inputs", "not both"});
  expect_bad_input("run --case " + c + " --duration 10 --snapshot-every -1", {"--snapshot-every", "-1"});
  // The loads' options (harness::LoadsOptions), named by their flags.
  expect_bad_input("run --case " + c + " --duration 10 --wohler-exponent 0", {"--wohler-exponent = 0", "m > 0"});
  expect_bad_input("run --case " + c + " --duration 10 --wohler-exponent -4", {"--wohler-exponent = -4"});
  expect_bad_input("run --case " + c + " --duration 10 --del-cycles -1", {"--del-cycles = -1", ">= 0"});
  expect_bad_input("run --case " + c + " --duration 10 --yaw-dead-band -0.5", {"--yaw-dead-band = -0.5", ">= 0 deg"});
  expect_bad_input("run --case " + c + " --duration 10 --wohler-exponent four", {"--wohler-exponent", "'four'"});
  // Numeric flags follow the number rule of the case files (core/number.hpp) before CLI11 converts them.
  expect_bad_input("run --case " + c + " --duration 10s", {"--duration", "'10s'", "a finite number"});
  expect_bad_input("run --case " + c + " --duration 1e-400", {"--duration", "'1e-400'", "within a double's range"});
  expect_bad_input("run --case " + c + " --duration nan", {"--duration", "'nan'", "a finite number"});
  expect_bad_input("run --case " + c + " --duration 10 --snapshot-every 2.5", {"--snapshot-every", "'2.5'", "a whole number"});
  expect_bad_input("optimize --case " + c + " --starts 1e3", {"--starts", "'1e3'", "a whole number"});
  expect_bad_input("optimize --case " + c + " --seed -3", {"--seed", "'-3'", "at least 0"});
  expect_bad_input("bench --spinup 6000x", {"--spinup", "'6000x'", "a finite number"});
  EXPECT_EQ(run_cli("sweep " + c + " --jobs two --out " + path("o3")).code, 2);
  EXPECT_EQ(run_cli("run --duration 10 --out " + path("o2")).code, 2);  // --case missing
  EXPECT_EQ(run_cli("frobnicate").code, 2);
  EXPECT_EQ(run_cli("--help").code, 0);
}

TEST_F(Cli, BadInputSchedulesAreRefused) {
  const auto c = small_case();
  const std::string hdr = "t_s,CT_1,CT_2,yaw_1_deg,yaw_2_deg\n";
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + write("a.csv", "t,CT_1\n0,2\n"), {"header", "t_s,CT_1,CT_2"});
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + write("b.csv", hdr + "0,2,2,0,0\n0,2,2,0,0\n"), {"line 3", "t_s"});
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + write("c.csv", hdr + "0,2,x,0,0\n"), {"line 2", "CT_2", "x"});
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + write("d.csv", hdr + "3,2,2,0,0\n"), {"start time"});
  expect_bad_input("run --case " + c + " --duration 10 --inputs " + write("e.csv", hdr + "0,2,2,0\n"), {"line 2", "5"});
}

TEST_F(Cli, BadCheckpointsAreRefused) {
  const auto c = small_case();
  ASSERT_EQ(run_cli("run --case " + c + " --duration 5 --out " + path("a") + " --save-state " + path("s.ckp")).code, 0);
  // Corrupt one byte in the middle.
  {
    std::fstream f(path("s.ckp"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  expect_bad_input("run --case " + c + " --duration 5 --load-state " + path("s.ckp"), {"--load-state", "s.ckp", "checksum"});
  // Truncated.
  ASSERT_EQ(run_cli("run --case " + c + " --duration 5 --out " + path("b") + " --save-state " + path("t.ckp")).code, 0);
  fs::resize_file(path("t.ckp"), 100);
  expect_bad_input("run --case " + c + " --duration 5 --load-state " + path("t.ckp"), {"--load-state", "truncated"});
  // Made for another grid.
  expect_bad_input("run --case " + repo("cases/paper_3x3.yaml") + " --duration 5 --load-state " + path("a/../s.ckp"),
                   {"--load-state"});
  ASSERT_EQ(run_cli("run --case " + c + " --duration 5 --out " + path("c") + " --save-state " + path("g.ckp")).code, 0);
  expect_bad_input("run --case " + repo("cases/paper_3x3.yaml") + " --duration 5 --load-state " + path("g.ckp"),
                   {"--load-state", "30x16", "50x25"});
  expect_bad_input("run --case " + c + " --duration 5 --load-state " + c, {"--load-state", "case.yaml"});
}

TEST_F(Cli, SnapshotsHoldTheFieldsAndCommandsOfEveryNthStep) {
  const auto c = small_case();
  const Result r = run_cli("run --case " + c + " --duration 25 --ct 2,1.5 --yaw 0,10 --snapshot-every 10 --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  // Steps 0, 10, 20 and the last one, 25; the last equals fields.csv.
  std::ifstream index(path("out/snapshots/index.csv"));
  std::string line;
  std::getline(index, line);
  EXPECT_EQ(line, "step,t_s,file,CT_1,CT_2,yaw_1_deg,yaw_2_deg");
  std::vector<std::string> rows;
  while (std::getline(index, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], "0,0,fields_000000.csv,2,2,0,0");  // the initial state, before the first command
  EXPECT_EQ(rows[1], "10,10,fields_000010.csv,2,1.5,0,10");
  EXPECT_EQ(rows[3].substr(0, 24), "25,25,fields_000025.csv,");
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  for (const char* f : {"fields_000000.csv", "fields_000010.csv", "fields_000020.csv", "fields_000025.csv"}) {
    const std::string text = read(path("out/snapshots/") + f);
    EXPECT_EQ(text.substr(0, 22), "i,j,x_m,y_m,u_ms,v_ms\n") << f;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 30 * 16) << f;
  }
  EXPECT_EQ(read(path("out/snapshots/fields_000025.csv")), read(path("out/fields.csv")));
  EXPECT_NE(read(path("out/snapshots/fields_000000.csv")), read(path("out/fields.csv")));
  for (const auto& e : fs::directory_iterator(path("out")))
    EXPECT_EQ(e.path().filename().string().find(".snapshots"), std::string::npos) << "temp folder left: " << e.path();
  // A later run without snapshots removes the earlier run's.
  ASSERT_EQ(run_cli("run --case " + c + " --duration 5 --out " + path("out")).code, 0);
  EXPECT_FALSE(fs::exists(path("out/snapshots")));
}

TEST_F(Cli, NumericalFailureExitsWithCode3AndWritesNoResults) {
  // C'_T = 10 reverses the flow through the rotors, which then runs away.
  const Result r = run_cli("run --case " + repo("cases/paper_3x3.yaml") + " --duration 1000 --ct 10 --out " + path("out"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("numerical failure at step"), std::string::npos) << r.output;
  // Caught as a divergence (a velocity beyond 3 x the inflow) before the upwind scheme breaks.
  EXPECT_NE(r.output.find("linear solve: u["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the flow has diverged"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out/timeseries.csv")));
  EXPECT_FALSE(fs::exists(path("out/summary.json")));
  // The steps before the failure are kept for diagnosis, in a file named as what it is.
  std::ifstream partial(path("out/failed_run_steps_before_failure.csv"));
  ASSERT_TRUE(partial.good());
  std::string line;
  long rows = -1;
  while (std::getline(partial, line)) ++rows;
  EXPECT_GT(rows, 100);
  EXPECT_LT(rows, 1000);
  // Snapshots written during the failed run are kept for diagnosis under a name of their own,
  // never as `snapshots/`, and no temporary folder is left.
  const Result s = run_cli("run --case " + repo("cases/paper_3x3.yaml") + " --duration 1000 --ct 10 --snapshot-every 100 --out " +
                           path("snap"));
  EXPECT_EQ(s.code, 3) << s.output;
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(path("snap"))) names.insert(entry.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"failed_run_steps_before_failure.csv", "failed_run_snapshots_before_failure"}));
  std::ifstream index_file(path("snap/failed_run_snapshots_before_failure/index.csv"));
  ASSERT_TRUE(index_file.good());
  const std::string index((std::istreambuf_iterator<char>(index_file)), std::istreambuf_iterator<char>());
  const long snaps = std::count(index.begin(), index.end(), '\n') - 1;
  EXPECT_EQ(snaps, rows / 100 + 1) << index;  // steps 0, 100, ... before the failure
  EXPECT_TRUE(fs::exists(path("snap/failed_run_snapshots_before_failure/fields_000100.csv")));
}

TEST_F(Cli, ControllersAreChosenByNameAndConfiguredStrictly) {
  const auto c = small_case();
  expect_bad_input("run --case " + c + " --duration 10 --controller gredy", {"--controller", "gredy", "greedy", "fixed"});
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --set ct_prim=2",
                   {"greedy.ct_prim = 2", "did you mean 'ct_prime'"});
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --set ct_prime", {"--set", "key=value"});
  // The one number rule (core/number.hpp): the whole value, finite (1e400 overflows).
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --set ct_prime=1e400",
                   {"greedy.ct_prime = 1e400", "a finite number"});
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --set ct_prime=1.8x",
                   {"greedy.ct_prime = 1.8x", "a finite number"});
  const auto cfg = write("greedy.yaml", "greedy:\n  ct_prim: 2\n");
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --controller-config " + cfg, {"greedy.ct_prim"});
  expect_bad_input("run --case " + c + " --duration 10 --controller greedy --estimator perfekt", {"estimator", "perfekt"});
  const Result r = run_cli("run --case " + c + " --duration 30 --controller greedy --set \"greedy.ct_prime= +1.8 \" --out " + path("g"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = nlohmann::json::parse(std::ifstream(path("g/summary.json")));
  EXPECT_EQ(s["controller"]["name"], "greedy");
  EXPECT_EQ(s["controller"]["config"]["ct_prime"], 1.8);
  EXPECT_EQ(s["controller"]["estimator"], "perfect");
  for (const char* key : {"gain_pct", "update_s_median", "update_s_mean", "update_s_max", "settle_s",
                          "cumulative_update_s_to_settle", "R_max", "R_final"})
    EXPECT_TRUE(s["metrics"].contains(key)) << key;
  EXPECT_TRUE(s["bounds"].contains("max_abs_yaw_deg"));
}

namespace {
TEST_F(Cli, InflowScheduleFromTheCommandLineIsRecordedAndBadRowsAreNamed) {
  const auto c = small_case();
  const auto f = write("inflow.csv", "t_s,speed_ms,direction_deg\n0,8,0\n4,10,0\n");
  const Result r = run_cli("run --case " + c + " --duration 6 --inflow " + f + " --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream ts(path("out/timeseries.csv"));
  std::string header, line;
  std::getline(ts, header);
  EXPECT_NE(header.find(",inflow_u_ms,inflow_v_ms,update_s"), std::string::npos) << header;
  std::vector<std::string> rows;
  while (std::getline(ts, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NE(rows[2].find(",9,0,"), std::string::npos) << rows[2];  // step 3 starts at t = 2: halfway up the ramp
  EXPECT_NE(rows[5].find(",10,0,"), std::string::npos) << rows[5];
  std::ifstream sum(path("out/summary.json"));
  const auto j = nlohmann::json::parse(sum);
  EXPECT_EQ(j["case"]["inflow"]["schedule"].size(), 2u);
  fs::remove_all(path("out"));

  const auto bad = write("bad.csv", "t_s,speed_ms,direction_deg\n0,8,0\n10,8,0\n5,-3,0\n");
  expect_bad_input("run --case " + c + " --duration 6 --inflow " + bad, {"--inflow", "line 4", "column speed_ms", "-3"});
  const auto order = write("order.csv", "t_s,u_ms,v_ms\n0,8,0\n10,8,0\n5,8,0\n");
  expect_bad_input("run --case " + c + " --duration 6 --inflow " + order, {"line 4 column t_s", "5", "strictly increasing"});
  const auto dir = write("dir.csv", "t_s,speed_ms,direction_deg\n0,8,35\n");
  expect_bad_input("run --case " + c + " --duration 6 --inflow " + dir, {"column direction_deg", "35", "20 deg"});
}
}  // namespace

namespace {
TEST_F(Cli, BenchScenarioRunsTheControllersThroughTheWindAndComparesEnergyWithGreedy) {
  const auto c = small_case();
  const auto s = write("ramp.yaml", "name: ramp\ndescription: test\nduration_s: 30\n"
                                    "inflow:\n  schedule:\n    - {t_s: 0, u_ms: 8}\n    - {t_s: 10, u_ms: 8}\n    - {t_s: 20, u_ms: 9}\n");
  const Result r = run_cli("bench --case " + c + " --scenario " + s + " --spinup 50 --only sfo,esc --quiet --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(path("out/scenario_results.json"));
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["runs"].size(), 3u);  // greedy always, then the ones asked for
  EXPECT_EQ(j["runs"][0]["label"], "greedy");
  EXPECT_EQ(j["runs"][0]["energy_gain_pct"].get<double>(), 0.0);
  EXPECT_EQ(j["scenario"]["starts_at_s"].get<double>(), 50.0);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["status"], "ok") << run.dump();
    EXPECT_GT(run["energy_MWh"].get<double>(), 0.0);
  }
  // Each run is a normal run folder whose timeseries carries the scenario's inflow, moved to t = 50 s.
  std::ifstream ts(path("out/sfo/timeseries.csv"));
  std::string header, line, last;
  std::getline(ts, header);
  while (std::getline(ts, line)) last = line;
  EXPECT_NE(header.find("inflow_u_ms"), std::string::npos);
  EXPECT_NE(last.find(",9,0,"), std::string::npos) << last;  // t = 79 s: after the ramp
  EXPECT_TRUE(fs::exists(path("out/scenario_results.md")));
  // The quasi-static optimum (issue 25 item 4): waypoints at 0 s and at the end (30 s, 9 m/s),
  // each run's tracking of it; at t = 0 the scenario's wind is the case's, so its optimum is
  // `wflab optimize`'s from greedy.
  std::ifstream om(path("out/moving_optimum.json"));
  const auto opt = nlohmann::json::parse(om);
  EXPECT_EQ(opt["times_s"], nlohmann::json::parse("[0, 30]"));
  EXPECT_EQ(opt["sfo_cost"]["waypoints"][1]["inflow_u_ms"].get<double>(), 9.0);
  for (const auto& run : j["runs"]) {
    ASSERT_TRUE(run.contains("vs_quasi_static_optimum")) << run.dump();
    for (const char* objective : {"power", "sfo_cost"})
      EXPECT_TRUE(std::isfinite(run["vs_quasi_static_optimum"][objective]["energy_pct"].get<double>()));
  }
  EXPECT_EQ(j["quasi_static_optimum"]["waypoints"].get<int>(), 2);
  for (const char* objective : {"power", "sfo_cost"}) {
    ASSERT_EQ(run_cli("optimize --case " + c + " --starts 1 --no-figure --quiet --objective " + objective + " --out " +
                      path(std::string("opt_") + objective)).code, 0);
    std::ifstream oj(path(std::string("opt_") + objective + "/optimum.json"));
    const auto best = nlohmann::json::parse(oj)["best"];
    EXPECT_EQ(opt[objective]["waypoints"][0]["ct"], best["ct"]) << objective;
    EXPECT_EQ(opt[objective]["waypoints"][0]["yaw_deg"], best["yaw_deg"]) << objective;
    EXPECT_EQ(opt[objective]["waypoints"][0]["farm_power_w"], best["farm_power_w"]) << objective;
  }
  fs::remove_all(path("out"));

  expect_bad_input("bench --case " + c + " --scenario " + s + " --only sfoo", {"--only", "sfoo", "did you mean"});
  expect_bad_input("bench --case " + c + " --scenario " + s + " --optimum-every 0", {"--optimum-every", "0", "> 0 s"});
  expect_bad_input("bench --case " + c + " --scenario " + s + " --optimum-at 10,5,40",
                   {"--optimum-at[1] = 5", "strictly increasing", "--optimum-at[2] = 40", "[0, 30]"});
  expect_bad_input("bench --case " + c + " --optimum-every 30", {"--optimum-every", "--scenario"});
  const auto bad = write("bad.yaml", "name: bad\nduration_s: -3\ninflow:\n  schedule:\n    - {t_s: 10, u_ms: 8}\n    - {t_s: 5, u_ms: 8}\n");
  expect_bad_input("bench --case " + c + " --scenario " + bad, {"duration_s", "-3", "inflow.schedule[1].t_s", "5"});
  expect_bad_input("bench --case " + c + " --scenario no_such_scenario", {"no_such_scenario", "no such scenario file"});
}
}  // namespace

namespace {
TEST_F(Cli, AnOutputThatCannotBeWrittenExitsWithCode4) {
  // /proc takes no new folders, not even from root: a folder that cannot be created.
  const Result r = run_cli("run --case " + small_case() + " --duration 2 --out /proc/wflab_cannot_write");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("I/O failure"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/proc/wflab_cannot_write"), std::string::npos) << r.output;
  // A checkpoint that cannot be saved after a complete run: exit 4 as well.
  const Result s = run_cli("run --case " + small_case() + " --duration 2 --out " + path("out") +
                           " --save-state /proc/wflab_cannot_write.ckp");
  EXPECT_EQ(s.code, 4) << s.output;
  EXPECT_FALSE(fs::exists(path("out/summary.json"))) << "no summary that looks complete";
  // A folder under a regular file cannot be created by anyone, root included (chmod would not
  // stop root, and the tests may run as root): run and bench both exit 4 and name the path.
  const std::string file = write("a_regular_file", "not a folder\n");
  for (const std::string cmd : {"run --duration 2", "bench --spinup 2 --only greedy --duration greedy=2"}) {
    const Result t = run_cli(cmd + " --case " + small_case() + " --out " + file + "/sub --quiet");
    EXPECT_EQ(t.code, 4) << cmd << "\n" << t.output;
    EXPECT_NE(t.output.find("I/O failure"), std::string::npos) << t.output;
    EXPECT_NE(t.output.find(file + "/sub"), std::string::npos) << t.output;
  }
}

TEST_F(Cli, AnInternalErrorInsideTheRunLoopExitsWithCode5AndWritesNoResults) {
  // No input reaches a broken invariant (each one found is a bug, fixed), so the path is tested by
  // fault injection: --debug-internal-error-at-step K (hidden) throws an exception that is none of
  // wflab's error kinds from inside the library's run loop after step K, as a failed invariant
  // would. main reports it as an internal error, exit 5, and the run leaves no complete-looking
  // results and no temporary files.
  const Result r = run_cli("run --case " + small_case() + " --duration 20 --snapshot-every 5 --out " + path("out") +
                           " --debug-internal-error-at-step 7");
  EXPECT_EQ(r.code, 5) << r.output;
  EXPECT_NE(r.output.find("internal error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("after step 7"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out/summary.json")));
  EXPECT_FALSE(fs::exists(path("out/timeseries.csv")));
  EXPECT_FALSE(fs::exists(path("out/snapshots")));
  if (fs::exists(path("out"))) {
    for (const auto& e : fs::recursive_directory_iterator(path("out")))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temp file left: " << e.path();
  }
  // The option itself is checked like any other.
  const Result bad = run_cli("run --case " + small_case() + " --duration 2 --out " + path("o2") + " --debug-internal-error-at-step -1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--debug-internal-error-at-step = -1"), std::string::npos) << bad.output;
  // Hidden: --help does not offer it.
  EXPECT_EQ(run_cli("run --help").output.find("debug"), std::string::npos);
}
}  // namespace

namespace {
TEST_F(Cli, VersionNamesTheBuildAndPlotDrawsARunsFigures) {
  const Result v = run_cli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.output.rfind("wflab 0.", 0), 0u) << v.output;
  EXPECT_NE(v.output.find(" ("), std::string::npos) << v.output;  // (commit, build type, compiler)

  ASSERT_EQ(run_cli("run --case " + small_case() + " --duration 5 --quiet --out " + path("run")).code, 0);
  const Result p = run_cli("plot " + path("run") + " --out " + path("figs"));
  EXPECT_EQ(p.code, 0) << p.output;
  EXPECT_TRUE(fs::exists(path("figs/power.png"))) << p.output;
  EXPECT_TRUE(fs::exists(path("figs/layout.png"))) << p.output;

  expect_bad_input("plot " + path("no_such_run"), {"RUN_DIR", "no_such_run", "an existing output folder"});
  const Result none = run_cli("plot");
  EXPECT_EQ(none.code, 2) << none.output;
  const Result help = run_cli("run --help");
  EXPECT_NE(help.output.find("--estimator TEXT=perfect"), std::string::npos) << help.output;  // defaults are shown
}
}  // namespace

namespace {
TEST_F(Cli, ARunThatStopsInAReusedFolderLeavesNoCompleteLookingFolder) {
  // Issue 26.7: run_case wrote its files one by one into a folder it never cleared, so a run that
  // stopped in a reused --out left the earlier run's summary.json beside its own partial files.
  // summary.json is now the completion mark: removed first when a run starts, written last.
  ASSERT_EQ(run_cli("run --case " + small_case() + " --duration 10 --snapshot-every 5 --quiet --out " + path("out")).code, 0);
  ASSERT_TRUE(fs::exists(path("out/summary.json")));
  std::ofstream(path("out/notes.txt")) << "the user's own file\n";
  const Result r = run_cli("run --case " + small_case() + " --duration 20 --quiet --out " + path("out") +
                           " --debug-internal-error-at-step 7");
  ASSERT_EQ(r.code, 5) << r.output;
  EXPECT_FALSE(fs::exists(path("out/summary.json"))) << "the earlier run's mark beside this run's leftovers";
  EXPECT_FALSE(fs::exists(path("out/timeseries.csv")));
  EXPECT_FALSE(fs::exists(path("out/fields.csv")));
  EXPECT_FALSE(fs::exists(path("out/snapshots")));
  EXPECT_TRUE(fs::exists(path("out/notes.txt"))) << "files that are not a run's are kept";
  // A reader refuses a folder with a run's results but no mark (here: put back by hand).
  ASSERT_EQ(run_cli("run --case " + small_case() + " --duration 5 --quiet --out " + path("out")).code, 0);
  fs::remove(path("out/summary.json"));
  const Result p = run_cli("plot " + path("out") + " --out " + path("figs"));
  EXPECT_EQ(p.code, 2) << p.output;
  EXPECT_NE(p.output.find("RUN_DIR"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("a complete run folder"), std::string::npos) << p.output;
  EXPECT_FALSE(fs::exists(path("figs/power.png")));
}

TEST_F(Cli, ADurationOfMoreStepsThanARunMayHaveIsRefused) {
  // Issue 26.9: steps_for cast the rounded step count to long unchecked (undefined beyond its range).
  for (const std::string d : {"1e300", "1e10"}) {
    const Result r = run_cli("run --case " + small_case() + " --duration " + d + " --out " + path("out"));
    EXPECT_EQ(r.code, 2) << d << ": " << r.output;
    EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("at most 1000000000 steps"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("out")));
  }
}
}  // namespace
