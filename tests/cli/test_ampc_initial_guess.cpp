// ampc_rti's initial_guess steady_optimum through wflab's own steady optimiser (apps/wflab/
// steady_optimiser.cpp): with initial_guess_objective and initial_guess_verify_steps, the first
// plan is the best point `wflab optimize` finds from greedy with the same objective, weights,
// evaluations and reachability check (issue 24: a model-based guess the flow reaches).
#include <gtest/gtest.h>

#include <cmath>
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

// Label long: about 20 s (six CLI runs). On this small case both objectives' optima from greedy
// (C'_T 2.5 at the front, yaw 30°) are reached in 1500 steps, while the power optimum has not
// settled after 400 (slow wake transients): the check bisects back to greedy's inputs, the only
// reachable point of that path, and the guess is greedy, not the unchecked optimum.
TEST_F(AmpcGuess, SteadyOptimumGuessIsTheReachableOptimumOfWflabOptimize) {
  struct Case {
    std::string objective;
    int verify_steps;
    bool optimum_reached;  // the optimiser's own optimum passes the check (else a bisected point)
  };
  for (const Case& c : {Case{"sfo_cost", 1500, true}, Case{"power", 1500, true}, Case{"power", 400, false}}) {
    const std::string objective = c.objective, steps = std::to_string(c.verify_steps);
    SCOPED_TRACE(objective + " " + steps);
    const fs::path opt = dir_ / ("opt_" + objective + steps), run = dir_ / ("run_" + objective + steps);
    const auto o = run_cli("optimize --case " + case_file() + " --out " + opt.string() + " --quiet --no-figure --starts 1" +
                           " --objective " + objective + " --set p_ref_w=4e6 --verify-steps " + steps +
                           " --max-evaluations 400");
    ASSERT_EQ(o.code, 0) << o.output;
    const json d = json::parse(std::ifstream(opt / "optimum.json"));
    const json& best = d["best"];
    ASSERT_TRUE(best["reachable"].get<bool>());
    EXPECT_EQ(d["starts"][0]["reachable"].get<bool>(), c.optimum_reached);
    // Away from greedy exactly when the optimum itself is reached (the front turbine's yaw).
    EXPECT_EQ(std::abs(best["yaw_deg"][0].get<double>()) > 1, c.optimum_reached);
    const auto r = run_cli("run --case " + case_file() + " --out " + run.string() +
                           " --quiet --controller ampc_rti --duration 2 --set threads=1 --set horizon_steps=4" +
                           " --set control_horizon_steps=4 --set initial_guess=steady_optimum --set terminal_p_ref_w=4e6" +
                           " --set initial_guess_objective=" + objective + " --set initial_guess_verify_steps=" + steps);
    ASSERT_EQ(r.code, 0) << r.output;
    const json cfg = json::parse(std::ifstream(run / "summary.json"))["controller"]["config"];
    EXPECT_EQ(cfg["initial_guess_objective"], objective);
    EXPECT_EQ(cfg["initial_guess_verify_steps"], c.verify_steps);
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
