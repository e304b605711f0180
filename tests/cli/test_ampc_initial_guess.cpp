// ampc_rti's initial_guess steady_optimum through wflab's own steady optimiser (apps/wflab/
// steady_optimiser.cpp): with initial_guess_objective and initial_guess_verify_steps, the first
// plan is the best point `wflab optimize` finds from greedy with the same objective, weights,
// evaluations and reachability check (issue 24: a model-based guess the flow reaches).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using wflab::test_support::run_cli;

namespace {
class AmpcGuess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wflab_ampc_guess_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(case_file()) << "name: small\n"
                                  "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                                  "inflow: {u_ms: 8.0}\n"
                                  "turbine: {diameter_m: 100}\n"
                                  "solver: {linear_solver: klu}\n"
                                  "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string case_file() const { return (dir_ / "case.yaml").string(); }
  fs::path dir_;
};
}  // namespace

TEST_F(AmpcGuess, SteadyOptimumGuessIsTheReachableOptimumOfWflabOptimize) {
  for (const std::string objective : {"sfo_cost", "power"}) {
    SCOPED_TRACE(objective);
    const fs::path opt = dir_ / ("opt_" + objective), run = dir_ / ("run_" + objective);
    const auto o = run_cli("optimize --case " + case_file() + " --out " + opt.string() + " --quiet --no-figure --starts 1" +
                           " --objective " + objective + " --set p_ref_w=4e6 --verify-steps 400 --max-evaluations 400");
    ASSERT_EQ(o.code, 0) << o.output;
    const json best = json::parse(std::ifstream(opt / "optimum.json"))["best"];
    ASSERT_TRUE(best["reachable"].get<bool>());
    const auto r = run_cli("run --case " + case_file() + " --out " + run.string() +
                           " --quiet --controller ampc_rti --duration 2 --set threads=1 --set horizon_steps=4" +
                           " --set control_horizon_steps=4 --set initial_guess=steady_optimum --set terminal_p_ref_w=4e6" +
                           " --set initial_guess_objective=" + objective + " --set initial_guess_verify_steps=400");
    ASSERT_EQ(r.code, 0) << r.output;
    const json cfg = json::parse(std::ifstream(run / "summary.json"))["controller"]["config"];
    EXPECT_EQ(cfg["initial_guess_objective"], objective);
    EXPECT_EQ(cfg["initial_guess_verify_steps"], 400);
    const json& g = cfg["resolved_initial_guess"];
    ASSERT_TRUE(g.is_object()) << cfg.dump();
    for (std::size_t t = 0; t < 2; ++t) {
      EXPECT_NEAR(g["ct_prime"][t].get<double>(), best["ct"][t].get<double>(), 1e-6) << t;
      EXPECT_NEAR(g["yaw_deg"][t].get<double>(), best["yaw_deg"][t].get<double>(), 1e-5) << t;
    }
  }
  // The keys need initial_guess steady_optimum: exit 2 naming the key.
  const auto bad = run_cli("run --case " + case_file() + " --out " + (dir_ / "bad").string() +
                           " --quiet --controller ampc_rti --duration 2 --set initial_guess_verify_steps=400");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("initial_guess"), std::string::npos) << bad.output;
}
