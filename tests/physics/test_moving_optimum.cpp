// optim::track_optimum, the quasi-static optimum along a time-varying wind (issue 25 item 4): at
// a constant wind every waypoint is optimize()'s optimum of the case (bit for bit), and a
// warm-started waypoint is the optimum of its own wind (against a cold optimisation, and its
// steady power against the time stepping). Several optimisations each: long.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/paper_case.hpp"  // test_support::solver_options
#include "../support/small_cases.hpp"
#include "wflab/core/error.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/optim/moving_optimum.hpp"

using namespace wflab;
using model::TurbineCommands;

namespace {
solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

// NLopt takes several steps; few enough to keep each optimisation to a second or two.
optim::OptimizerOptions quick_options() {
  optim::OptimizerOptions o;
  o.max_evaluations = 12;
  o.verify_steps = 1500;  // enough for the points of the small case to settle (200 do not: greedy would stay the best)
  return o;
}

optim::MovingOptimumOptions moving(double duration_s, double every_s) {
  optim::MovingOptimumOptions m;
  m.duration_s = duration_s;
  m.every_s = every_s;
  m.optimizer = quick_options();
  return m;
}

model::InflowSchedule schedule(std::initializer_list<model::InflowPoint> points) {
  model::InflowSchedule s;
  s.points = points;
  return s;
}
}  // namespace

TEST(MovingOptimum, AtAConstantWindEveryWaypointIsOptimizesOptimumOfTheCase) {
  const model::ModelParams p = test_support::small_two_turbine_case();
  for (const optim::Objective objective : {optim::Objective::power, optim::Objective::sfo_cost}) {
    SCOPED_TRACE(std::string(optim::to_string(objective)));
    optim::SteadyObjective f(p, klu(), objective);
    const optim::OptimumResult ref = optim::optimize(f, {{"greedy", TurbineCommands::uniform(2, 2.0, 0.0)}}, quick_options());
    const optim::MovingOptimum m = optim::track_optimum(p, klu(), objective, {}, {}, moving(150, 60));
    ASSERT_EQ(m.waypoints.size(), 4u);
    for (const optim::Waypoint& w : m.waypoints) {
      EXPECT_EQ(w.q.ct_prime, ref.best.q.ct_prime) << w.t_s;
      EXPECT_EQ(w.q.yaw, ref.best.q.yaw) << w.t_s;
      EXPECT_EQ(w.farm_power_w, ref.best.farm_power_w) << w.t_s;
      EXPECT_EQ(w.cost, ref.best.cost) << w.t_s;
      EXPECT_EQ(w.u, p.u_inf);
    }
    EXPECT_FALSE(m.waypoints[0].same_inflow_as_previous);
    EXPECT_GT(m.waypoints[0].evaluations, 1);
    EXPECT_TRUE(m.waypoints[3].same_inflow_as_previous);
    // The optimum does move the inputs: greedy is not a stationary point of either objective.
    double moved = 0.0;
    for (std::size_t i = 0; i < 2; ++i) moved += std::abs(ref.best.q.yaw[i]) + std::abs(ref.best.q.ct_prime[i] - 2.0);
    EXPECT_GT(moved, 1e-3);
  }
}

TEST(MovingOptimum, AWarmStartedWaypointIsTheOptimumOfItsOwnWind) {
  model::ModelParams p = test_support::small_two_turbine_case();
  p.inflow_schedule = schedule({{0, 8.0, 0.0}, {60, 8.6, 0.3}});
  const optim::MovingOptimum m = optim::track_optimum(p, klu(), optim::Objective::sfo_cost, {}, {}, moving(60, 60));
  ASSERT_EQ(m.waypoints.size(), 2u);
  const optim::Waypoint& w = m.waypoints[1];
  EXPECT_EQ(w.u, 8.6);
  EXPECT_EQ(w.v, 0.3);
  EXPECT_TRUE(w.warm_reference);
  EXPECT_EQ(w.start, "previous");

  // The same problem, cold: the case with the second wind held, optimised from the first
  // waypoint's inputs with a reference steady state time-stepped from uniform flow.
  model::ModelParams held = p;
  held.inflow_schedule = {};
  held.u_inf = 8.6;
  held.v_inf = 0.3;
  optim::SteadyObjective f(held, klu(), optim::Objective::sfo_cost);
  const optim::OptimumResult cold = optim::optimize(f, {{"previous", m.waypoints[0].q}}, quick_options());
  EXPECT_NEAR(w.farm_power_w, cold.best.farm_power_w, 1e-6 * cold.best.farm_power_w);
  EXPECT_NEAR(w.cost, cold.best.cost, 1e-9);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(w.q.ct_prime[i], cold.best.q.ct_prime[i], 1e-5);
    EXPECT_NEAR(w.q.yaw[i], cold.best.q.yaw[i], 1e-5);
  }
  // And, independently of the steady solver, its power is what the time stepping of the held
  // case settles at with its inputs (not the first wind's: the power differs by a lot).
  model::WindFarmModel plant(held, klu());
  model::FlowState s = plant.initial_state();
  double power = 0.0;
  for (int k = 0; k < 6000; ++k) power = plant.step(s, w.q).total_power();
  EXPECT_NEAR(power, w.farm_power_w, 1e-6 * w.farm_power_w);
  EXPECT_GT(w.farm_power_w, 1.1 * m.waypoints[0].farm_power_w);
}


TEST(MovingOptimumThreads, ChecksOnTwoThreadsGiveTheSameWaypoints) {
  // The power along a moving wind with reachability checks that bisect (200 steps do not settle
  // every point of the small case), the checks one and two at a time (with the first midpoint
  // beside the end point's check where the previous waypoint bisected): the same waypoints.
  model::ModelParams p = test_support::small_two_turbine_case();
  p.inflow_schedule.points = {{0, 8.0, 0.0}, {2, 8.4, 0.2}};
  optim::MovingOptimumOptions m = moving(2, 1);
  m.optimizer.max_evaluations = 6;
  m.optimizer.verify_steps = 200;
    const optim::MovingOptimum one = optim::track_optimum(p, klu(), optim::Objective::power, {}, {}, m);
  m.optimizer.check_threads = 2;
  const optim::MovingOptimum two = optim::track_optimum(p, klu(), optim::Objective::power, {}, {}, m);
  ASSERT_EQ(one.waypoints.size(), 3u);
  ASSERT_EQ(two.waypoints.size(), 3u);
  int checks = 0, run = 0;
  for (std::size_t w = 0; w < 3; ++w) {
    SCOPED_TRACE(w);
    const optim::Waypoint &a = one.waypoints[w], &b = two.waypoints[w];
    EXPECT_EQ(a.q.ct_prime, b.q.ct_prime);
    EXPECT_EQ(a.q.yaw, b.q.yaw);
    EXPECT_EQ(a.farm_power_w, b.farm_power_w);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.reachability_checks, b.reachability_checks);
    checks += a.reachability_checks;
    run += b.checks_run;
  }
  EXPECT_GT(checks, 3);    // the checks bisected
  EXPECT_GT(run, checks);  // and ran two at a time
}
