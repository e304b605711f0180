// optim::optimize's starts are independent of each other: the result does not depend on the
// number of threads the starts run on, nor on which other starts run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../../support/paper_case.hpp"
#include "../../support/small_cases.hpp"
#include "wflab/core/error.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/optim/steady_optimizer.hpp"

using namespace wflab;
using model::TurbineCommands;

namespace {
solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

// Small enough to be quick (also under the sanitizers), long enough for NLopt to take several
// steps and for the reachability check to bisect (200 steps do not settle every point).
optim::OptimizerOptions quick_options(int threads) {
  optim::OptimizerOptions o;
  o.max_evaluations = 10;
  o.verify_steps = 200;
  o.threads = threads;
  return o;
}

std::vector<optim::Start> starts() {
  std::vector<optim::Start> s{{"greedy", TurbineCommands::uniform(2, 2.0, 0.0)}};
  for (const optim::Start& r : optim::random_starts(2, 11, control::Bounds{}, s.front().q)) s.push_back(r);
  return s;
}

void expect_same_commands(const TurbineCommands& a, const TurbineCommands& b, const std::string& what) {
  EXPECT_EQ(a.ct_prime, b.ct_prime) << what;
  EXPECT_EQ(a.yaw, b.yaw) << what;
}

// Bit for bit: everything but the wall times.
void expect_same_start(const optim::StartResult& a, const optim::StartResult& b) {
  SCOPED_TRACE(a.name);
  EXPECT_EQ(a.name, b.name);
  expect_same_commands(a.initial, b.initial, "initial");
  expect_same_commands(a.best, b.best, "best");
  EXPECT_EQ(a.initial_objective, b.initial_objective);
  EXPECT_EQ(a.initial_farm_power_w, b.initial_farm_power_w);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.farm_power_w, b.farm_power_w);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.power_w, b.power_w);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.failed_evaluations, b.failed_evaluations);
  EXPECT_EQ(a.nlopt_status, b.nlopt_status);
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.kkt_initial, b.kkt_initial);
  EXPECT_EQ(a.kkt, b.kkt);
  EXPECT_EQ(a.gradient, b.gradient);
  EXPECT_EQ(a.reachable, b.reachable);
  EXPECT_EQ(a.time_stepped_farm_power_w, b.time_stepped_farm_power_w);
  EXPECT_EQ(a.verify_note, b.verify_note);
  EXPECT_EQ(a.has_reachable_best, b.has_reachable_best);
  expect_same_commands(a.reachable_best, b.reachable_best, "reachable_best");
  EXPECT_EQ(a.reachable_farm_power_w, b.reachable_farm_power_w);
  EXPECT_EQ(a.reachable_kkt, b.reachable_kkt);
  EXPECT_EQ(a.reachability_checks, b.reachability_checks);
}
}  // namespace

TEST(SteadyOptimizerThreads, ResultIsTheSameOnOneAndTwoThreads) {
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::SteadyObjective f1(p, klu(), optim::Objective::power), f2(p, klu(), optim::Objective::power);
  const optim::OptimumResult a = optim::optimize(f1, starts(), quick_options(1));
  const optim::OptimumResult b = optim::optimize(f2, starts(), quick_options(2));
  ASSERT_EQ(a.starts.size(), 3u);
  ASSERT_EQ(b.starts.size(), 3u);
  int evaluations = 0, checks = 0;
  for (std::size_t k = 0; k < a.starts.size(); ++k) {
    expect_same_start(a.starts[k], b.starts[k]);
    evaluations += a.starts[k].evaluations;
    checks += a.starts[k].reachability_checks;
  }
  EXPECT_GT(evaluations, 3 * 5);  // NLopt moved in every start
  EXPECT_GT(checks, 3);           // and some check bisected
  EXPECT_EQ(a.best_start, b.best_start);
  EXPECT_EQ(a.best_reachable_start, b.best_reachable_start);
  expect_same_commands(a.best.q, b.best.q, "best");
  EXPECT_EQ(a.best.farm_power_w, b.best.farm_power_w);
  EXPECT_EQ(a.best.gradient, b.best.gradient);
  EXPECT_EQ(a.best.state.x, b.best.state.x);
}

TEST(SteadyOptimizerThreads, AStartDoesNotDependOnTheOtherStarts) {
  // The last start alone after greedy (which gives the reference state), and after two more
  // starts on the same thread: the same result.
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::SteadyObjective f(p, klu(), optim::Objective::sfo_cost);
  const std::vector<optim::Start> all = starts();
  const optim::OptimumResult a = optim::optimize(f, all, quick_options(1));
  const optim::OptimumResult b = optim::optimize(f, {all.front(), all.back()}, quick_options(1));
  expect_same_start(a.starts.back(), b.starts.back());
  expect_same_start(a.starts.front(), b.starts.front());
}

TEST(SteadyOptimizerThreads, FewerThanOneThreadIsAConfigError) {
  optim::SteadyObjective f(test_support::small_two_turbine_case(), klu(), optim::Objective::power);
  try {
    (void)optim::optimize(f, starts(), quick_options(0));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
}

TEST(SteadyOptimizerThreads, ResultIsTheSameWithOneAndTwoCheckThreads) {
  // The reachability checks of a start on two threads (the next midpoint beside each one, the
  // first beside the end point's): the checks used, and so the result, are the sequential ones.
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::SteadyObjective f1(p, klu(), optim::Objective::power), f2(p, klu(), optim::Objective::power);
  optim::OptimizerOptions two = quick_options(1);
  two.check_threads = 2;
  two.speculate_bisection = true;
  const std::vector<optim::Start> greedy{starts().front()};  // one start: quick under the sanitizers
  const optim::OptimumResult a = optim::optimize(f1, greedy, quick_options(1));
  const optim::OptimumResult b = optim::optimize(f2, greedy, two);
  ASSERT_EQ(b.starts.size(), 1u);
  int checks = 0, run = 0;
  for (std::size_t k = 0; k < a.starts.size(); ++k) {
    expect_same_start(a.starts[k], b.starts[k]);
    EXPECT_EQ(a.starts[k].checks_run, a.starts[k].reachability_checks);  // one thread: none for nothing
    EXPECT_GE(b.starts[k].checks_run, b.starts[k].reachability_checks);
    checks += a.starts[k].reachability_checks;
    run += b.starts[k].checks_run;
  }
  EXPECT_GT(checks, 2);     // the check bisected
  EXPECT_GT(run, checks);   // and the second thread ran checks beside
  EXPECT_EQ(a.best_reachable_start, b.best_reachable_start);
  expect_same_commands(a.best.q, b.best.q, "best");
  EXPECT_EQ(a.best.farm_power_w, b.best.farm_power_w);
  EXPECT_EQ(a.best.state.x, b.best.state.x);
  optim::OptimizerOptions none = quick_options(1);
  none.check_threads = 0;
  EXPECT_THROW((void)optim::optimize(f1, greedy, none), ConfigError);
}

TEST(SteadyObjectiveTimeStep, StopsAtAFixedPointWithTheResultOfEveryStep) {
  // From greedy's steady state with other inputs held: the time stepping settles on a fixed
  // point (a step returns its state bit for bit) and time_step() leaves the steps after it out.
  // Its state, time, step count and power equal those of the model stepped every step. GMRES:
  // a solve whose initial guess meets the tolerance returns it (a direct solve's rounding never
  // repeats a state bit for bit, so with KLU no step is left out).
  const model::ModelParams p = test_support::small_two_turbine_case();
  const solver::SolverOptions gmres = test_support::solver_options(solver::LinearSolverKind::gmres);
  optim::SteadyObjective f(p, gmres, optim::Objective::power);
  const optim::Evaluation e = f.evaluate(TurbineCommands::uniform(2, 2.0, 0.0), false);
  TurbineCommands q = TurbineCommands::uniform(2, 1.6, 0.0);
  q.yaw[0] = 20.0 * std::numbers::pi / 180.0;
  constexpr long kSteps = 4000;
  const auto t = f.time_step(e.state, q, kSteps);
  ASSERT_TRUE(t.has_value());
  EXPECT_GT(t->skipped_steps, 100);  // it did stop early

  model::WindFarmModel m(p, gmres);
  model::FlowState s = e.state;
  std::vector<double> power;
  for (long k = 0; k < kSteps; ++k) power.push_back(m.step(s, q).total_power());
  EXPECT_EQ(t->state.x, s.x);
  EXPECT_EQ(t->state.x_prev, s.x_prev);
  EXPECT_EQ(t->state.x_prev2, s.x_prev2);
  EXPECT_EQ(t->state.u, s.u);
  EXPECT_EQ(t->state.v, s.v);
  EXPECT_EQ(t->state.p, s.p);
  EXPECT_EQ(t->state.time_s, s.time_s);
  EXPECT_EQ(t->state.step, s.step);
  const double final_power = m.outputs(s, q).total_power();
  EXPECT_EQ(t->farm_power_w, final_power);
  double change = 0.0;
  for (long k = kSteps - 100; k < kSteps; ++k)
    change = std::max(change, std::abs(power[static_cast<std::size_t>(k)] - final_power) / final_power);
  EXPECT_EQ(t->last_100_rel_change, change);
  EXPECT_GT(std::abs(final_power - e.farm_power_w), 1e-3 * e.farm_power_w);  // the inputs did change the flow
}
