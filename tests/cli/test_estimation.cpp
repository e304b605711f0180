// `wflab run --estimator NAME --estimator-config FILE` (issue 23): bad settings are exit 2 naming
// the key, the value and what is allowed; a good run writes the estimator's columns and summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "../support/run_process.hpp"

namespace fs = std::filesystem;
using wflab::test_support::run_cli;

namespace {
class EstimationCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wflab_est_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(path("case.yaml")) << "name: small\n"
                                         "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                                         "inflow: {u_ms: 8.0}\n"
                                         "turbine: {diameter_m: 100}\n"
                                         "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  std::string config(const std::string& text) const {
    std::ofstream(path("est.yaml")) << text;
    return path("est.yaml");
  }
  std::string run(const std::string& estimator, const std::string& extra) const {
    return "run --case " + path("case.yaml") + " --duration 20 --controller sfo --estimator " + estimator + " " + extra +
           " --out " + path("out") + " --quiet";
  }
  void expect_refused(const std::string& args, std::initializer_list<std::string> fragments) const {
    const auto r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in\n" << r.output;
    EXPECT_FALSE(fs::exists(path("out") + "/summary.json"));
  }
  fs::path dir_;
};
}  // namespace

TEST_F(EstimationCli, BadSettingsAreRefusedNamingKeyValueAndWhatIsAllowed) {
  expect_refused(run("enfk", ""), {"estimator", "enfk", "enkf"});
  expect_refused(run("enkf", "--estimator-config " + config("enkf: {members: 1}\n")), {"enkf.members", "1", "N >= 2"});
  expect_refused(run("enkf", "--estimator-config " + config("enkf: {process_noise_u: -0.01}\n")),
                 {"enkf.process_noise_u", "-0.01", ">= 0"});
  expect_refused(run("enkf", "--estimator-config " + config("measurements: {power: {sigma_w: -5}}\n")),
                 {"measurements.power.sigma_w", "-5"});
  expect_refused(run("enkf", "--estimator-config " + config("measurements:\n  probes: [{x_m: 2000, y_m: 100}]\n")),
                 {"measurements.probes[0]", "2000", "inside the domain", "1500"});
  expect_refused(run("enkf", "--estimator-config " + config("enkf: {membres: 10}\n")), {"membres", "did you mean", "members"});
  expect_refused(run("enkf", "--estimator-config " + config("enkf: {inflation: 0.9}\n")), {"enkf.inflation", "0.9"});
  expect_refused(run("open_loop", "--estimator-config " + config("enkf: {members: 10}\n")), {"enkf", "open_loop"});
  expect_refused(run("enkf", "--wind-preview perfekt"), {"--wind-preview", "perfekt", "perfect"});
  expect_refused(run("enkf", "--estimator-config " + path("missing.yaml")), {"--estimator-config", "missing.yaml"});
}

TEST_F(EstimationCli, AnEnkfRunRecordsTheEstimateAndTheMeasurementsAndSaysWhatItDid) {
  const auto r = run_cli(run("enkf", "--estimator-config " +
                                         config("enkf: {members: 4, initial_inflow_u_ms: 7.0}\n"
                                                "measurements:\n  rotor_u: {sigma_ms: 0.1}\n  probes: [{x_m: 600, y_m: 400, component: v}]\n")));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream ts(path("out") + "/timeseries.csv");
  std::string header;
  std::getline(ts, header);
  for (const char* c : {"meas_P_1_W", "meas_U_2_ms", "meas_probe_1_v_ms", "probe_1_v_ms", "est_rmse_u_ms", "est_rmse_v_ms", "est_spread_u_ms",
                        "est_U_1_ms", "est_U_2_ms", "est_inflow_u_ms", "est_inflow_v_ms", "estimator_s"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
  const auto s = nlohmann::json::parse(std::ifstream(path("out") + "/summary.json"));
  EXPECT_EQ(s["estimation"]["name"], "enkf");
  EXPECT_EQ(s["estimation"]["wind_preview"], "persistence");
  EXPECT_EQ(s["controller"]["wind_preview"], "persistence");
  EXPECT_EQ(s["estimation"]["settings"]["members"], 4);
  EXPECT_EQ(s["estimation"]["sensors"].size(), 5u);  // 2 powers, 2 anemometers, 1 probe
  EXPECT_GT(s["timing"]["estimator_s_median"].get<double>(), 0.0);
  EXPECT_GT(s["estimation"]["rmse_u_ms_mean"].get<double>(), 0.0);
  // The perfect estimator writes none of it.
  const auto p = run_cli("run --case " + path("case.yaml") + " --duration 5 --controller sfo --out " + path("perfect") + " --quiet");
  ASSERT_EQ(p.code, 0) << p.output;
  const auto sp = nlohmann::json::parse(std::ifstream(path("perfect") + "/summary.json"));
  EXPECT_FALSE(sp.contains("estimation"));
  EXPECT_EQ(sp["controller"]["wind_preview"], "perfect");
}

namespace {
// The columns of a timeseries.csv by name.
std::map<std::string, std::vector<double>> read_columns(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string c; std::getline(ls, c, ',') && i < names.size(); ++i) cols[names[i]].push_back(std::stod(c));
  }
  return cols;
}
}  // namespace

TEST_F(EstimationCli, FaultsReachTheEstimatorAsMissingOrStuckSensorsAndTheSummarySaysWhen) {
  // (1) Every sensor of every turbine out for the whole run: the filter has nothing to assimilate,
  // so its estimate is that of the same filter configured with no sensors at all. (Greedy: its
  // inputs do not depend on what it is told, so both filters are given the same inputs.)
  std::ofstream(path("all_out.yaml")) << "faults:\n"
                                         "  - {type: dropout, turbine: 1, from_s: 0, to_s: 20}\n"
                                         "  - {type: dropout, turbine: 2, from_s: 0, to_s: 20}\n";
  const std::string enkf = "enkf: {members: 4, initial_inflow_u_ms: 7.0}\n";
  const std::string greedy = "run --case " + path("case.yaml") + " --duration 20 --controller greedy --estimator enkf --quiet ";
  auto r = run_cli(greedy + "--estimator-config " + config(enkf + "measurements: {rotor_u: {sigma_ms: 0.1}}\n") + " --faults " +
                   path("all_out.yaml") + " --out " + path("out"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto faulty = read_columns(path("out") + "/timeseries.csv");
  const auto s = nlohmann::json::parse(std::ifstream(path("out") + "/summary.json"));
  ASSERT_EQ(s["faults"].size(), 2u);
  EXPECT_EQ(s["faults"][0]["type"], "dropout");
  EXPECT_EQ(s["faults"][0]["steps_active"], faulty.at("t_s").size());
  EXPECT_EQ(s["faults"][0]["measurements_withheld"], 2 * faulty.at("t_s").size());  // its power and its anemometer
  for (double m : faulty.at("meas_P_1_W")) EXPECT_TRUE(std::isnan(m));
  r = run_cli(greedy + "--estimator-config " + config(enkf + "measurements: {power: false}\n") + " --out " + path("blind"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto blind = read_columns(path("blind") + "/timeseries.csv");
  EXPECT_EQ(faulty.at("est_rmse_u_ms"), blind.at("est_rmse_u_ms"));
  EXPECT_EQ(faulty.at("est_inflow_u_ms"), blind.at("est_inflow_u_ms"));
  EXPECT_EQ(faulty.at("est_U_2_ms"), blind.at("est_U_2_ms"));

  // (2) A stuck power sensor repeats its onset reading over its interval, then reads again.
  std::ofstream(path("stuck.yaml")) << "faults: [{type: stuck, turbine: 2, from_s: 4, to_s: 10}]\n";
  r = run_cli(run("enkf", "--estimator-config " + config(enkf) + " --faults " + path("stuck.yaml")));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto st = read_columns(path("out") + "/timeseries.csv");
  const auto& m2 = st.at("meas_P_2_W");
  const double dt = st.at("t_s")[1] - st.at("t_s")[0];
  const auto row = [&](double t_rel) { return static_cast<std::size_t>(std::lround(t_rel / dt)); };
  for (std::size_t k = row(4); k < row(10); ++k) EXPECT_EQ(m2[k], m2[row(4)]) << k;
  EXPECT_NE(m2[row(10)], m2[row(4)]);
  EXPECT_NE(m2[row(4) - 1], m2[row(4)]);
  for (const auto& [name, v] : st) {
    if (name.rfind("meas_", 0) == 0) continue;  // no NaN anywhere but an absent measurement
    for (double x : v) EXPECT_TRUE(std::isfinite(x)) << name;
  }
}

TEST_F(EstimationCli, BadFaultsAreRefusedBeforeAnythingRuns) {
  std::ofstream(path("f.yaml")) << "faults: [{type: trip, turbine: 3, from_s: 0, to_s: 5}]\n";
  expect_refused(run("perfect", "--faults " + path("f.yaml")), {"faults[0].turbine", "3", "1..2"});
  std::ofstream(path("f.yaml")) << "faults: [{type: dropout, probe: 1, from_s: 0, to_s: 5}]\n";
  expect_refused(run("perfect", "--faults " + path("f.yaml")), {"faults[0].probe", "none"});
  std::ofstream(path("f.yaml")) << "fault: []\n";
  expect_refused(run("perfect", "--faults " + path("f.yaml")), {"fault", "did you mean", "faults"});
  expect_refused(run("perfect", "--faults " + path("nope.yaml")), {"--faults", "nope.yaml"});
}

TEST_F(EstimationCli, AWarmUpHoldsTheInitialInputsAndCallsTheControllerOnlyAfterIt) {
  // SFO on an EnKF with an 8 s warm-up (dt = 1 s): for its first 8 steps the farm runs the initial
  // (greedy) inputs, so those steps are the greedy run's on the same estimator, bit for bit, and
  // the controller takes no time; from step 8 SFO moves the inputs.
  const std::string est = "enkf: {members: 4, initial_inflow_u_ms: 7.0}\n";
  auto r = run_cli(run("enkf", "--estimator-config " + config("warmup_s: 8\n" + est)));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto w = read_columns(path("out") + "/timeseries.csv");
  r = run_cli("run --case " + path("case.yaml") + " --duration 20 --controller greedy --estimator enkf --estimator-config " +
              config(est) + " --out " + path("greedy") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto g = read_columns(path("greedy") + "/timeseries.csv");
  const std::size_t hold = 8;
  for (const char* c : {"CT_1", "CT_2", "yaw_1_deg", "P_total_W", "est_rmse_u_ms", "est_inflow_u_ms"})
    for (std::size_t k = 0; k < hold; ++k) EXPECT_EQ(w.at(c)[k], g.at(c)[k]) << c << " at row " << k;
  for (std::size_t k = 0; k < hold; ++k) EXPECT_EQ(w.at("update_s")[k], 0.0) << k;
  EXPECT_GT(w.at("update_s")[hold], 0.0);
  bool moved = false;
  for (std::size_t k = hold; k < w.at("CT_1").size(); ++k)
    moved = moved || w.at("CT_1")[k] != g.at("CT_1")[k] || w.at("yaw_1_deg")[k] != g.at("yaw_1_deg")[k];
  EXPECT_TRUE(moved) << "SFO never acted after its warm-up";
  const auto s = nlohmann::json::parse(std::ifstream(path("out") + "/summary.json"));
  EXPECT_EQ(s["estimation"]["settings"]["warmup_s"], 8.0);

  fs::remove_all(path("out"));
  expect_refused(run("enkf", "--estimator-config " + config("warmup_s: -1\n")), {"warmup_s", "-1", ">= 0 s"});
  expect_refused(run("perfect", "--estimator-config " + config("warmup_s: 5\n")), {"warmup_s", "5", "perfect"});
}

TEST_F(EstimationCli, TheSpreadColumnIsTheEnsemblesAndZeroWhenEveryMemberIsTheSame) {
  // An ensemble with spread reports it; one whose members start equal and are never perturbed
  // (no initial spread, no noise, no measurements) has identical members, so exactly 0; the open
  // loop, a single estimate, reports 0 too.
  const std::string greedy = "run --case " + path("case.yaml") + " --duration 10 --controller greedy --quiet ";
  auto r = run_cli(greedy + "--estimator enkf --estimator-config " + config("enkf: {members: 4}\n") + " --out " + path("e"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto e = read_columns(path("e") + "/timeseries.csv");  // kept: at() of a temporary would dangle
  for (double s : e.at("est_spread_u_ms")) EXPECT_GT(s, 0.0);
  r = run_cli(greedy + "--estimator enkf --estimator-config " +
              config("enkf: {members: 4, initial_variance_u: 0, initial_variance_v: 0, initial_inflow_sigma_ms: 0,\n"
                     "       initial_inflow_sigma_deg: 0, inflow_walk_ms: 0, inflow_walk_deg: 0, process_noise_u: 0,\n"
                     "       process_noise_v: 0}\nmeasurements: {power: false}\n") +
              " --out " + path("same"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto same = read_columns(path("same") + "/timeseries.csv");
  for (double s : same.at("est_spread_u_ms")) EXPECT_EQ(s, 0.0);
  r = run_cli(greedy + "--estimator open_loop --out " + path("ol"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto ol = read_columns(path("ol") + "/timeseries.csv");
  for (double s : ol.at("est_spread_u_ms")) EXPECT_EQ(s, 0.0);
}
