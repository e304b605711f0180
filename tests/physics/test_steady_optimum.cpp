// The steady objective of optim/ (Newton steady state, exact gradient Sᵀw) and the optimiser
// (NLopt) against independent facts: a long time-stepped run, central differences of steady
// solves, and a dense grid search of the steady power and of SFO's cost J.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "wflab/io/case_config.hpp"
#include "../support/paper_case.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/optim/steady_optimizer.hpp"
#include "../support/small_cases.hpp"

using namespace wflab;
using model::TurbineCommands;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

optim::CostWeights paper_weights() {
  optim::CostWeights w;  // controllers.md §1.1; P_ref scaled to the small farm's two turbines
  w.p_ref_w = 2 * 2e6;
  w.mu = 2.8e-3;
  w.mu_yaw = 1.5e-5 / (kDeg * kDeg);
  return w;
}

const TurbineCommands kQ{{1.8, 1.5}, {12 * kDeg, -4 * kDeg}};
}  // namespace

TEST(SteadyObjective, NewtonSteadyStateEqualsTenThousandTimeSteps) {
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::SteadyObjective f(p, klu(), optim::Objective::power);
  const optim::Evaluation e = f.evaluate(kQ, false);
  ASSERT_TRUE(e.report.converged);

  model::WindFarmModel m(p, klu());
  model::FlowState s = m.initial_state();
  double last = 0, before = 0;
  for (int k = 0; k < 10000; ++k) {
    before = last;
    last = m.step(s, kQ).total_power();
  }
  EXPECT_LT(std::abs(last - before), 1e-10 * last);  // the time stepping has settled
  EXPECT_NEAR(e.farm_power_w, last, 1e-8 * last);
}

TEST(SteadyObjective, GradientsOfBothObjectivesMatchCentralDifferencesOfSteadySolves) {
  const model::ModelParams p = test_support::small_two_turbine_case();
  for (const optim::Objective obj : {optim::Objective::power, optim::Objective::sfo_cost}) {
    optim::SteadyObjective f(p, klu(), obj, paper_weights());
    const optim::Evaluation e = f.evaluate(kQ);
    const std::size_t n = 2;
    for (std::size_t i = 0; i < 2 * n; ++i) {
      const double h = i < n ? 1e-4 : 1e-3 * kDeg;
      TurbineCommands up = kQ, dn = kQ;
      (i < n ? up.ct_prime[i] : up.yaw[i - n]) += h;
      (i < n ? dn.ct_prime[i] : dn.yaw[i - n]) -= h;
      const double fd = (f.evaluate(up, false).objective - f.evaluate(dn, false).objective) / (2 * h);
      const double g = e.gradient[static_cast<Eigen::Index>(i)];
      EXPECT_NEAR(g, fd, 1e-6 * std::abs(fd) + 1e-12 * std::abs(e.objective)) << to_string(obj) << " input " << i;
    }
  }
}

TEST(SteadyOptimizer, KktResidualCountsOnlyComponentsIntoTheBox) {
  const control::Bounds b;
  const TurbineCommands at_bounds{{b.ct_min, b.ct_max}, {b.yaw_max, 0.0}};
  Eigen::VectorXd g(4);
  g << 1.0, -1.0, -1.0, 0.0;  // each points out of the box at its bound: stationary
  EXPECT_EQ(optim::kkt_residual(at_bounds, g, b), 0.0);
  g << -1.0, 0.0, 0.0, 0.5;  // into the box at ct_min; an interior yaw with a slope
  EXPECT_DOUBLE_EQ(optim::kkt_residual(at_bounds, g, b), std::max(1.0 * (b.ct_max - b.ct_min), 0.5 * (b.yaw_max - b.yaw_min)));
}

// Two turbines in a row (cases/two_turbine_row.yaml), two of the four inputs free: a dense grid
// (0.05 in C'_T, 1° in yaw, 41 × 61 steady solves) finds the optimum; the optimiser (greedy and
// three random starts) must land within one grid spacing of it, not above it, and be stationary
// (KKT residual). Three problems: the power and J with the paper's weights over the front
// turbine's C'_T and yaw (optimum in a corner of the box), and J with a ten times heavier yaw
// weight over the front turbine's yaw and the back turbine's C'_T (optimum inside the box).
namespace {
void check_against_grid(optim::Objective obj, const optim::CostWeights& w, std::size_t ct_index, std::size_t yaw_index,
                        const TurbineCommands& fixed, bool interior) {
  const io::CaseConfig c = io::load_case_file(std::string(WFLAB_SOURCE_DIR) + "/cases/two_turbine_row.yaml");
  const double dct = 0.05, dyaw = 1.0 * kDeg;
  const control::Bounds b;
  std::vector<bool> free(4, false);
  free[ct_index] = free[2 + yaw_index] = true;
  optim::SteadyObjective f(c.model, c.solver, obj, w);
  double best = INFINITY;
  TurbineCommands best_q;
  for (int iy = 0; iy <= 60; ++iy) {
    for (int ic = 0; ic <= 40; ++ic) {
      const int jc = iy % 2 == 0 ? ic : 40 - ic;  // a serpentine walk: each solve starts next to the last
      TurbineCommands q = fixed;
      q.ct_prime[ct_index] = b.ct_min + jc * dct;
      q.yaw[yaw_index] = b.yaw_min + iy * dyaw;
      const double v = f.evaluate(q, false).objective;
      if (v < best) best = v, best_q = q;
    }
  }
  optim::OptimizerOptions o;
  o.free = free;
  std::vector<optim::Start> starts{{"greedy", fixed}};
  starts.front().q.ct_prime[ct_index] = 2.0;
  starts.front().q.yaw[yaw_index] = 0.0;
  for (const optim::Start& s : optim::random_starts(3, 7, b, fixed, free)) starts.push_back(s);
  const optim::OptimumResult r = optim::optimize(f, starts, o);
  const TurbineCommands& q = r.best.q;
  const double kkt = optim::kkt_residual(q, r.best.gradient, b, free);
  std::printf("%s: grid (C'_T %.2f, yaw %.0f deg) f = %.9g; optimiser (C'_T %.5f, yaw %.4f deg) f = %.9g, KKT %.3g "
              "(relative %.3g)\n",
              std::string(to_string(obj)).c_str(), best_q.ct_prime[ct_index], best_q.yaw[yaw_index] / kDeg, best,
              q.ct_prime[ct_index], q.yaw[yaw_index] / kDeg, r.best.objective, kkt, kkt / std::abs(r.best.objective));
  EXPECT_LE(std::abs(q.ct_prime[ct_index] - best_q.ct_prime[ct_index]), dct);
  EXPECT_LE(std::abs(q.yaw[yaw_index] - best_q.yaw[yaw_index]), dyaw);
  EXPECT_LE(r.best.objective, best + 1e-12 * std::abs(best));
  EXPECT_EQ(q.ct_prime[1 - ct_index], fixed.ct_prime[1 - ct_index]);  // fixed variables keep their value
  EXPECT_EQ(q.yaw[1 - yaw_index], fixed.yaw[1 - yaw_index]);
  EXPECT_LT(kkt, 1e-6 * std::abs(r.best.objective));
  if (interior) {  // the interior case must be one: both free variables off their bounds
    EXPECT_GT(q.ct_prime[ct_index], b.ct_min + dct);
    EXPECT_LT(q.ct_prime[ct_index], b.ct_max - dct);
    EXPECT_GT(q.yaw[yaw_index], b.yaw_min + dyaw);
    EXPECT_LT(q.yaw[yaw_index], b.yaw_max - dyaw);
  }
}

optim::CostWeights two_turbine_weights(double mu_yaw_per_deg2) {
  optim::CostWeights w;
  w.p_ref_w = 2 * 2e6;  // P_ref = N · 2 MW as in controllers.md §1.1
  w.mu = 2.8e-3;
  w.mu_yaw = mu_yaw_per_deg2 / (kDeg * kDeg);
  return w;
}
}  // namespace

TEST(SteadyOptimizerLong, TwoTurbinePowerOptimumMatchesADenseGridSearch) {
  check_against_grid(optim::Objective::power, two_turbine_weights(1.5e-5), 0, 0, TurbineCommands::uniform(2, 2.0, 0.0),
                     false);
}

TEST(SteadyOptimizerLong, TwoTurbineSfoCostOptimumMatchesADenseGridSearch) {
  check_against_grid(optim::Objective::sfo_cost, two_turbine_weights(1.5e-5), 0, 0,
                     TurbineCommands::uniform(2, 2.0, 0.0), false);
}

TEST(SteadyOptimizerLong, TwoTurbineInteriorOptimumMatchesADenseGridSearch) {
  check_against_grid(optim::Objective::sfo_cost, two_turbine_weights(1.5e-4), 1, 0, TurbineCommands{{2.5, 2.0}, {0.0, 0.0}},
                     true);
}

TEST(SteadyOptimizer, BadStartsAndFreeMasksAreConfigErrors) {
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::SteadyObjective f(p, klu(), optim::Objective::power);
  optim::OptimizerOptions o;
  EXPECT_THROW(optim::optimize(f, {}, o), ConfigError);
  EXPECT_THROW(optim::optimize(f, {{"three", TurbineCommands::uniform(3, 2.0, 0.0)}}, o), ConfigError);
  o.free = {false, false, false, false};
  EXPECT_THROW(optim::optimize(f, {{"greedy", TurbineCommands::uniform(2, 2.0, 0.0)}}, o), ConfigError);
}
