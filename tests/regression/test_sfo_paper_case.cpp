// SFO in closed loop on the paper case from the greedy state (controllers.md §1.3, §4): the
// common start X_spin (6000 s of greedy, gmres), then one SFO call per 1-s step with the perfect
// estimator, run by the harness (timeline of controllers.md §0.1).
//
// * after 3000 s with the defaults the gain over greedy is the measured 78.95 % (±0.2 points),
//   inputs in bounds;
// * with step_yaw_deg = 30 it reaches the reference fixed point of controllers.md §1.3
//   (P = 15.472 MW, from an independent implementation) within 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "../support/paper_case.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/harness/closed_loop.hpp"

using namespace wflab;

namespace {
const test_support::GreedySpinUp& spin() { return test_support::greedy_spin_up(); }
double total(const std::vector<double>& p) { return std::accumulate(p.begin(), p.end(), 0.0); }

control::ControlSetup setup() {
  control::ControlSetup s;
  s.n_turbines = 9;
  s.initial_commands = spin().greedy;
  s.model_params = test_support::paper_params();
  s.solver_options = test_support::solver_options(solver::LinearSolverKind::gmres);
  return s;
}

struct SfoRun {
  double mean_last_100_s = 0;
  model::TurbineCommands final_commands;
  bool in_bounds = true;
};

SfoRun run_sfo(const control::SfoConfig& config, long steps) {
  model::WindFarmModel plant(test_support::paper_params(), test_support::solver_options(solver::LinearSolverKind::gmres));
  model::FlowState state = spin().state;
  control::Sfo sfo(config);
  const auto s = setup();
  sfo.reset(s);
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(9, harness::extra_columns(sfo));
  const auto r = harness::run_closed_loop(plant, state, sfo, est, s, steps, rec);
  SfoRun out;
  out.mean_last_100_s = std::accumulate(r.p_total_w.end() - 100, r.p_total_w.end(), 0.0) / 100.0;
  out.final_commands = r.last_commands;
  out.in_bounds = r.violations_ct == 0 && r.violations_yaw == 0;
  return out;
}
}  // namespace

TEST(SfoPaperCaseLong, GainAfter3000sWithTheDefaultsIsTheMeasuredOne) {
  control::SfoConfig c;
  c.sensitivity_solve = control::SensitivitySolve::adjoint;  // the same trajectory, cheaper
  const SfoRun r = run_sfo(c, 3000);
  const double greedy = total(spin().power);
  EXPECT_NEAR(greedy, 7.6853e6, 1e3);  // controllers.md §4 / wfsim-model.md §7.2
  // A regression band, not a proof (STYLE §9): the gain of the mean power over the last 100 s,
  // measured 78.9514 % (issue 16, branch hardening from 27474ca, Release, GCC 12, this test).
  // ±0.2 percentage points: far above round-off and backend differences (1e-9), far below what a
  // changed step size or sensitivity does (step_yaw_deg 9.5 instead of 10: 76.88 %).
  const double gain_pct = 100.0 * (r.mean_last_100_s / greedy - 1.0);
  EXPECT_NEAR(gain_pct, 78.9514, 0.2) << "mean power of the last 100 s " << r.mean_last_100_s << " W";
  EXPECT_TRUE(r.in_bounds);
}

TEST(SfoPaperCaseLong, ReachesTheReferenceFixedPointWithYawStep30) {
  // controllers.md §1.3: α_γ = 30 converges in ≈ 3.3·10³ updates to P = 15.472 MW.
  control::SfoConfig c;
  c.step_yaw_deg = 30;
  c.sensitivity_solve = control::SensitivitySolve::adjoint;
  const SfoRun r = run_sfo(c, 5000);
  EXPECT_NEAR(r.mean_last_100_s, 15.472e6, 0.005 * 15.472e6) << r.mean_last_100_s;
  EXPECT_TRUE(r.in_bounds);
  // T2 and T3 on the +30° bound, every yaw positive (the reference point's shape).
  EXPECT_EQ(r.final_commands.yaw[1], setup().bounds.yaw_max);
  EXPECT_EQ(r.final_commands.yaw[2], setup().bounds.yaw_max);
  for (double y : r.final_commands.yaw) EXPECT_GT(y, 0.0);
}
