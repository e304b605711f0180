// A run resumed from a checkpoint continues bit-identically; the fast GMRES path gives the
// direct solver's powers to 1e-9 over the whole 6000 s spin-up of the paper case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "../support/paper_case.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using solver::LinearSolverKind;

namespace {
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
}  // namespace

class Restart : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(Restart, SavedThenLoadedRunContinuesBitIdentically) {
  const auto p = test_support::paper_params();
  const auto opts = test_support::solver_options(GetParam());
  auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  cmd.yaw[1] = 0.2;
  const auto path = std::filesystem::temp_directory_path() /
                    ("wflab_restart_" + std::string(solver::to_string(GetParam())) + ".ckp");

  model::WindFarmModel a(p, opts);
  auto s = a.initial_state();
  for (int k = 0; k < 200; ++k) a.step(s, cmd);
  io::save_checkpoint(path, s, io::physics_fingerprint(p));
  std::vector<std::vector<double>> uninterrupted;
  for (int k = 0; k < 200; ++k) uninterrupted.push_back(a.step(s, cmd).power);

  model::WindFarmModel b(p, opts);  // a fresh process would build a fresh model
  auto r = io::load_checkpoint(path, b.grid().nx(), b.grid().ny(), b.grid().n(), io::physics_fingerprint(p));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(same_bits(b.step(r, cmd).power, uninterrupted[k])) << "step " << k;
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.v, s.v));
  EXPECT_EQ(std::memcmp(r.x.data(), s.x.data(), sizeof(double) * s.x.size()), 0);
  EXPECT_EQ(r.time_s, s.time_s);
  EXPECT_EQ(r.step, s.step);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Backends, Restart, ::testing::Values(LinearSolverKind::klu, LinearSolverKind::gmres),
                         [](const auto& param_info) { return std::string(solver::to_string(param_info.param)); });

TEST(FastPath, GmresGivesTheDirectPowersOverTheSpinUp) {
  const auto p = test_support::paper_params();
  model::WindFarmModel direct(p, test_support::solver_options(LinearSolverKind::klu));
  model::WindFarmModel fast(p, test_support::solver_options(LinearSolverKind::gmres));
  auto sd = direct.initial_state();
  auto sf = fast.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  double worst = 0;
  for (int k = 1; k <= 6000; ++k) {
    const auto od = direct.step(sd, cmd);
    const auto of = fast.step(sf, cmd);
    for (int t = 0; t < 9; ++t) worst = std::max(worst, std::abs(of.power[t] / od.power[t] - 1.0));
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("max relative power difference gmres vs klu over 6000 steps: %.3g\n", worst);
}

TEST(Restart, AYawStepFromASavedSteadyStateContinuesBitIdentically) {
  // Issue 28: the initial guess switches between X_k (a stationary or noisy state) and the
  // extrapolation (a smooth transient) on what the state holds alone, so a run resumed from a
  // checkpoint at the steady state, through a yaw step, is the uninterrupted run bit for bit.
  const auto p = test_support::paper_params();
  const auto opts = test_support::solver_options(LinearSolverKind::gmres);
  const auto& spin = test_support::greedy_spin_up();
  auto yawed = spin.greedy;
  for (std::size_t t = 0; t < 3; ++t) yawed.yaw[t] = -0.35;
  const auto path = std::filesystem::temp_directory_path() / "wflab_restart_steady_yaw_step.ckp";

  model::WindFarmModel a(p, opts);
  auto s = spin.state;
  for (int k = 0; k < 20; ++k) a.step(s, spin.greedy);
  io::save_checkpoint(path, s, io::physics_fingerprint(p));
  std::vector<std::vector<double>> uninterrupted;
  long iterations = 0;
  for (int k = 0; k < 150; ++k) {
    uninterrupted.push_back(a.step(s, k < 100 ? yawed : spin.greedy).power);
    iterations += a.last_solve_stats().iterations;
  }
  EXPECT_GT(iterations, 150);  // a transient

  model::WindFarmModel b(p, opts);
  auto r = io::load_checkpoint(path, b.grid().nx(), b.grid().ny(), b.grid().n(), io::physics_fingerprint(p));
  for (int k = 0; k < 150; ++k)
    ASSERT_TRUE(same_bits(b.step(r, k < 100 ? yawed : spin.greedy).power, uninterrupted[static_cast<std::size_t>(k)]))
        << "step " << k;
  EXPECT_EQ(std::memcmp(r.x.data(), s.x.data(), sizeof(double) * static_cast<std::size_t>(s.x.size())), 0);
  std::filesystem::remove(path);
}
