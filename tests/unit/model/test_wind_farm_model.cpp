// WindFarmModel::state_from_vector: the fields of a solution vector, as step() builds them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "../../support/paper_case.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}
}  // namespace

TEST(WindFarmModel, StateFromVectorRebuildsTheFieldsOfAStep) {
  model::WindFarmModel m(test_support::small_two_turbine_case(), solver::SolverOptions{});
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(2, 2.0, 0.2);
  for (int k = 0; k < 40; ++k) m.step(s, cmd);
  const auto r = m.state_from_vector(s.x);
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.v, s.v));
  EXPECT_TRUE(same_bits(r.p, s.p));
  EXPECT_TRUE(same_bits(r.x, s.x));
  EXPECT_EQ(r.step, 0);
  EXPECT_EQ(r.time_s, 0.0);
}

TEST(WindFarmModel, SteppingARebuiltStateIsBitIdentical) {
  solver::SolverOptions o;
  o.linear_solver = solver::LinearSolverKind::klu;
  model::WindFarmModel m(test_support::small_two_turbine_case(), o);
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(2, 1.7, -0.1);
  for (int k = 0; k < 25; ++k) m.step(s, cmd);
  auto r = m.state_from_vector(s.x);
  r.step = s.step;
  r.time_s = s.time_s;
  for (int k = 0; k < 5; ++k) {
    const auto a = m.step(s, cmd);
    const auto b = m.step(r, cmd);
    ASSERT_TRUE(same_bits(a.power, b.power));
  }
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.x, s.x));
}

TEST(WindFarmModel, ARunawayFlowIsReportedAsADivergenceWithStepAndCell) {
  // C'_T = 10 reverses the flow through the rotors (the actuator force does not turn with the
  // flow), which then runs away; it is caught once a velocity passes 3 x the inflow speed.
  // (The paper case; in the small two-turbine case the reversed flow stays bounded.)
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, test_support::solver_options(solver::LinearSolverKind::gmres));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 10.0, 0.0);
  try {
    for (int k = 0; k < 5000; ++k) {
      m.step(s, cmd);
      const double limit = model::WindFarmModel::kDivergenceSpeedFactor * p.u_inf;
      for (double u : s.u) ASSERT_LE(std::abs(u), limit) << "a state beyond the limit was accepted at step " << k + 1;
    }
    FAIL() << "no divergence in 5000 steps";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.step(), s.step + 1);  // the step that diverged; the state kept is the last good one
    EXPECT_NE(std::string(e.what()).find("the flow has diverged"), std::string::npos) << e.what();
    EXPECT_NE(e.where().find("u["), std::string::npos) << e.where();
  }
}

TEST(WindFarmModel, ATransientStepStartsFromTheExtrapolationOfTheLastSolutions) {
  // Issue 17: without an initial guess the iterative solve starts from 3 X_k − 3 X_{k−1} + X_{k−2}
  // (2 X_k − X_{k−1} while only one earlier solution is known): fewer Krylov iterations in a
  // transient than the linear extrapolation, and that fewer than from X_k; the same converged
  // solution. The transients: the first 100 steps from uniform flow, then 60 steps after the
  // front row was yawed and derated.
  const auto p = test_support::paper_params();
  const auto o = test_support::solver_options(solver::LinearSolverKind::gmres);
  model::WindFarmModel a(p, o), b(p, o), c(p, o);
  auto s = a.initial_state();
  EXPECT_EQ(s.x_prev.size(), 0);
  EXPECT_EQ(s.x_prev2.size(), 0);
  const auto greedy = model::TurbineCommands::uniform(9, 2.0, 0.0);
  auto yawed = greedy;
  for (int t = 0; t < 3; ++t) {
    yawed.ct_prime[static_cast<std::size_t>(t)] = 1.2;
    yawed.yaw[static_cast<std::size_t>(t)] = 0.4;
  }
  a.step(s, greedy);
  long quadratic = 0, linear = 0, none = 0;
  double worst = 0;
  for (int k = 1; k <= 160; ++k) {
    const auto& cmd = k <= 100 ? greedy : yawed;
    auto l = s;
    l.x_prev2.resize(0);  // as a state that knows one earlier solution
    auto z = l;
    z.x_prev.resize(0);  // and none
    const Eigen::VectorXd before = s.x, before_prev = s.x_prev;
    a.step(s, cmd);
    quadratic += a.last_solve_stats().iterations;
    b.step(l, cmd);
    linear += b.last_solve_stats().iterations;
    c.step(z, cmd);
    none += c.last_solve_stats().iterations;
    ASSERT_TRUE(same_bits(s.x_prev, before)) << "step " << k;
    ASSERT_TRUE(same_bits(s.x_prev2, before_prev)) << "step " << k;
    for (const auto* t : {&l, &z})
      worst = std::max(worst, (s.x - t->x).lpNorm<Eigen::Infinity>() / t->x.lpNorm<Eigen::Infinity>());
  }
  std::printf("Krylov iterations over 160 steps: quadratic %ld, linear %ld, from X_k %ld\n", quadratic, linear, none);
  EXPECT_LT(quadratic, linear);
  EXPECT_LT(linear, none);
  EXPECT_LT(worst, 1e-10);
}

TEST(WindFarmModel, NoiseInTheLastSolutionsIsNotExtrapolated) {
  // Issue 28: near a steady state the differences of the last solutions are the solver's residual
  // noise, and their extrapolation 3 X_k − 3 X_{k−1} + X_{k−2} adds that noise (amplified) to a
  // guess X_k that already meets the tolerance. The step starts from X_k there.
  const auto& spin = test_support::greedy_spin_up();
  model::WindFarmModel m(test_support::paper_params(), test_support::solver_options(solver::LinearSolverKind::gmres));
  auto s = spin.state;
  // The spin-up ends bit-for-bit stationary: each step meets the tolerance from X_k.
  for (int k = 0; k < 50; ++k) {
    m.step(s, spin.greedy);
    ASSERT_EQ(m.last_solve_stats().iterations, 0) << "step " << k;
  }
  EXPECT_TRUE(same_bits(s.x, s.x_prev));
  EXPECT_TRUE(same_bits(s.x, s.x_prev2));

  // Earlier solutions that differ from X_k by uncorrelated noise of 1e-11 relative.
  auto noisy = s;
  const double scale = 1e-11 * s.x.lpNorm<Eigen::Infinity>();
  for (Eigen::Index r = 0; r < s.x.size(); ++r) {
    noisy.x_prev[r] += scale * std::sin(0.7 * static_cast<double>(r));
    noisy.x_prev2[r] += scale * std::cos(1.3 * static_cast<double>(r));
  }
  // Their extrapolation does not meet the tolerance ...
  auto extrapolated = noisy;
  const Eigen::VectorXd guess = 3.0 * (noisy.x - noisy.x_prev) + noisy.x_prev2;
  m.step(extrapolated, spin.greedy, &guess);
  EXPECT_GT(m.last_solve_stats().iterations, 0);
  // ... X_k does, and is the solution.
  m.step(noisy, spin.greedy);
  EXPECT_EQ(m.last_solve_stats().iterations, 0);
  EXPECT_TRUE(same_bits(noisy.x, s.x));
}
