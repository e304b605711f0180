// Sweep files resolved into scenarios: the product in file order (last key fastest), each
// scenario's case through the strict case reader, spin-ups shared by equal plants only, and
// fingerprints that change with what changes results and nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wflab/core/error.hpp"
#include "wflab/sweep/sweep_plan.hpp"

namespace fs = std::filesystem;
using namespace wflab;

namespace {
class SweepPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wflab_plan_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("case.yaml", "name: small\ndomain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\ninflow: {u_ms: 8.0}\n"
                       "turbine: {diameter_m: 100}\nfarm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream((dir_ / name).string()) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};
}  // namespace

TEST_F(SweepPlanTest, ProductInFileOrderWithCaseFieldsAndRobustnessApplied) {
  const auto plan = sweep::load_sweep_file(write("s.yaml", "base_case: case.yaml\nspinup_s: 50\nduration_s: 20\n"
                                                           "fixed: {noise.seed: 4}\n"
                                                           "dimensions:\n  inflow.u_ms: [7, 9]\n"
                                                           "  controller: [greedy, sfo, {name: esc, label: esc_fast, settings: {gain_yaw: 0.05}}]\n"
                                                           "  limits.yaw_rate_deg_s: [0, 0.5]\n"));
  ASSERT_EQ(plan.scenarios.size(), 12u);
  EXPECT_EQ(plan.dimension_keys, (std::vector<std::string>{"inflow.u_ms", "controller", "limits.yaw_rate_deg_s"}));
  const auto& s0 = plan.scenarios[0];
  const auto& s1 = plan.scenarios[1];
  const auto& s11 = plan.scenarios[11];
  EXPECT_EQ(s0.plant.model.u_inf, 7.0);
  EXPECT_EQ(s0.controller, "greedy");
  EXPECT_EQ(s0.perturb.yaw_rate_deg_s, 0.0);
  EXPECT_EQ(s1.perturb.yaw_rate_deg_s, 0.5);  // the last key varies fastest
  EXPECT_EQ(s11.plant.model.u_inf, 9.0);
  EXPECT_EQ(s11.controller, "esc");
  EXPECT_EQ(s11.controller_label, "esc_fast");
  EXPECT_EQ(s11.settings.at("gain_yaw"), "0.05");
  EXPECT_EQ(s11.perturb.noise_seed, 4u);
  EXPECT_EQ(s0.steps, 20);
  EXPECT_EQ(s0.spinup_steps, 50);
  EXPECT_EQ(s11.id.substr(0, 13), "s11_esc_fast_");
  // One spin-up per wind speed: equal plants share it, other plants do not.
  EXPECT_EQ(plan.spinup_owners().size(), 2u);
  EXPECT_EQ(s0.spinup_key, s1.spinup_key);
  EXPECT_NE(s0.spinup_key, s11.spinup_key);
  EXPECT_NE(s0.fingerprint, s1.fingerprint);
}

TEST_F(SweepPlanTest, FingerprintIsStableAndFollowsResultsOnly) {
  const std::string a = "base_case: case.yaml\nduration_s: 20\nfixed: {controller: sfo}\ndimensions:\n  inflow.u_ms: [7, 9]\n";
  const auto p1 = sweep::load_sweep_file(write("a.yaml", a));
  const auto p2 = sweep::load_sweep_file(write("a.yaml", a));
  EXPECT_EQ(p1.fingerprint, p2.fingerprint);
  EXPECT_EQ(p1.scenarios[1].id, p2.scenarios[1].id);
  const auto p3 = sweep::load_sweep_file(write("a.yaml", "base_case: case.yaml\nduration_s: 20\nfixed: {controller: sfo}\n"
                                                         "dimensions:\n  inflow.u_ms: [7, 9.5]\n"));
  EXPECT_EQ(p1.scenarios[0].fingerprint, p3.scenarios[0].fingerprint);  // the same first scenario
  EXPECT_NE(p1.scenarios[1].fingerprint, p3.scenarios[1].fingerprint);
  EXPECT_NE(p1.fingerprint, p3.fingerprint);
}

TEST_F(SweepPlanTest, MismatchBuildsTheControllersModelFromThePlants) {
  const auto plan = sweep::load_sweep_file(write("m.yaml", "base_case: case.yaml\nduration_s: 5\nfixed: {controller: sfo}\n"
                                                           "scenarios:\n  - {mismatch.force_scale_rel: 0.1, mismatch.u_ms_rel: -0.05}\n"));
  const auto& s = plan.scenarios.at(0);
  ASSERT_TRUE(s.mismatch.active());
  const auto m = s.mismatch.apply(s.plant.model);
  EXPECT_DOUBLE_EQ(m.force_scale, s.plant.model.force_scale * 1.1);
  EXPECT_DOUBLE_EQ(m.u_inf, 8.0 * 0.95);
  EXPECT_EQ(m.power_scale, s.plant.model.power_scale);
  EXPECT_EQ(s.plant.model.force_scale, 1.9);  // the plant is the case as given
}

TEST_F(SweepPlanTest, EveryBadValueIsReportedWithItsPlace) {
  try {
    (void)sweep::load_sweep_file(write("b.yaml", "base_case: case.yaml\nduration_s: 5\nfixed: {controller: sfo}\n"
                                                 "dimensions:\n  domain.nx: [30, 3]\n  noise.power_rel_sigma: [0, -0.1]\n"));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dimensions.domain.nx[1]"), std::string::npos) << m;
    EXPECT_NE(m.find("dimensions.noise.power_rel_sigma[1]"), std::string::npos) << m;
    EXPECT_NE(m.find("-0.1"), std::string::npos) << m;
  }
}

// Every sweep and scenario file the repository ships resolves (the strict readers, every case,
// controller setting, estimator settings file and fault), so `make bench-estimation` and the
// robustness studies cannot fail on a typo after hours of runs. Nothing runs.
TEST(ShippedSweeps, EveryShippedSweepFileResolves) {
  const fs::path cases = fs::path(WFLAB_SOURCE_DIR) / "cases";
  int n = 0;
  for (const auto& e : fs::directory_iterator(cases / "sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("\nbase_case:") == std::string::npos) continue;  // a case file the sweeps use
    ++n;
    try {
      const auto plan = sweep::load_sweep_file(e.path().string());
      EXPECT_FALSE(plan.scenarios.empty()) << e.path();
    } catch (const ConfigError& err) {
      ADD_FAILURE() << e.path() << ": " << err.what();
    }
  }
  EXPECT_GE(n, 1);
  const auto study = sweep::load_sweep_file((cases / "sweeps" / "estimation_study.yaml").string());
  ASSERT_EQ(study.scenarios.size(), 28u);
  const auto& trip = study.scenarios.back();  // (d): the trip reaches the run's perturbations
  ASSERT_EQ(trip.perturb.faults.size(), 1u);
  EXPECT_EQ(trip.perturb.faults[0].turbine, 5);
  EXPECT_EQ(study.scenarios[1].estimator_settings.name, "enkf");
  EXPECT_EQ(study.scenarios[1].estimator_settings.enkf.members, 50);
  EXPECT_FALSE(study.scenarios[1].estimator_settings.measurements.rotor_u);
  EXPECT_TRUE(study.scenarios[2].estimator_settings.measurements.rotor_u);
  EXPECT_NE(study.scenarios[1].fingerprint, study.scenarios[2].fingerprint);
}
