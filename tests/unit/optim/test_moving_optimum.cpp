// optim::track_optimum's waypoints, the interpolation in time and the tracking error (issue 25
// item 4); the optimisation itself is checked in tests/physics/test_moving_optimum.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../../support/paper_case.hpp"  // test_support::solver_options
#include "../../support/small_cases.hpp"
#include "wflab/core/error.hpp"
#include "wflab/optim/moving_optimum.hpp"

using namespace wflab;
using model::TurbineCommands;

namespace {
optim::MovingOptimumOptions moving(double duration_s, double every_s) {
  optim::MovingOptimumOptions m;
  m.duration_s = duration_s;
  m.every_s = every_s;
  return m;
}
}  // namespace

TEST(MovingOptimumWaypoints, EverySpacingThenTheEndOrTheGivenList) {
  EXPECT_EQ(optim::waypoint_times(moving(2400, 60)).size(), 41u);
  EXPECT_EQ(optim::waypoint_times(moving(2400, 60)).back(), 2400.0);
  EXPECT_EQ(optim::waypoint_times(moving(100, 60)), (std::vector<double>{0, 60, 100}));
  EXPECT_EQ(optim::waypoint_times(moving(120, 60)), (std::vector<double>{0, 60, 120}));
  optim::MovingOptimumOptions m = moving(100, 60);
  m.times_s = {10, 50};
  EXPECT_EQ(optim::waypoint_times(m), (std::vector<double>{10, 50}));
}

TEST(MovingOptimumWaypoints, BadSpacingOrListIsAConfigErrorNamingTheKeyAndValue) {
  const auto message = [](const optim::MovingOptimumOptions& m) {
    try {
      (void)optim::waypoint_times(m);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(moving(100, 0)).find("every_s = 0"), std::string::npos) << message(moving(100, 0));
  EXPECT_NE(message(moving(0, 60)).find("duration_s = 0"), std::string::npos);
  optim::MovingOptimumOptions m = moving(100, 60);
  m.times_s = {10, 5, 150};
  const std::string e = message(m);
  EXPECT_NE(e.find("times_s[1] = 5"), std::string::npos) << e;
  EXPECT_NE(e.find("times_s[2] = 150"), std::string::npos) << e;
}

TEST(MovingOptimum, InputsAndPowerAreLinearInTimeBetweenWaypointsAndHeldOutside) {
  optim::MovingOptimum m;
  optim::Waypoint a, b;
  a.t_s = 10;
  a.q = TurbineCommands::uniform(2, 2.0, 0.0);
  a.farm_power_w = 100;
  b.t_s = 30;
  b.q = TurbineCommands::uniform(2, 1.0, 0.2);
  b.farm_power_w = 300;
  m.waypoints = {a, b};
  EXPECT_EQ(m.farm_power_at(0), 100);
  EXPECT_EQ(m.farm_power_at(10), 100);
  EXPECT_DOUBLE_EQ(m.farm_power_at(15), 150);
  EXPECT_EQ(m.farm_power_at(30), 300);
  EXPECT_EQ(m.farm_power_at(99), 300);
  const TurbineCommands q = m.commands_at(25);
  EXPECT_DOUBLE_EQ(q.ct_prime[1], 1.25);
  EXPECT_DOUBLE_EQ(q.yaw[0], 0.15);
  EXPECT_EQ(m.commands_at(-5).ct_prime[0], 2.0);
  EXPECT_EQ(m.commands_at(31).yaw[1], 0.2);
}

TEST(MovingOptimumTracking, ARunOnTheOptimumHasNoErrorAndAnOffsetIsMeasured) {
  optim::MovingOptimum m;
  optim::Waypoint a, b;
  a.t_s = 0;
  a.q = TurbineCommands::uniform(1, 2.0, 0.0);
  a.farm_power_w = 1e6;
  b.t_s = 4;
  b.q = TurbineCommands::uniform(1, 1.0, 10.0 * std::numbers::pi / 180.0);
  b.farm_power_w = 3e6;
  m.waypoints = {a, b};
  // Rows k = 0..3 at t = k s: the optimum's own values.
  std::vector<double> p{1e6, 1.5e6, 2e6, 2.5e6};
  std::vector<std::vector<double>> ct{{2.0}, {1.75}, {1.5}, {1.25}}, yaw{{0.0}, {2.5}, {5.0}, {7.5}};
  optim::Tracking t = optim::tracking(m, 1.0, p, ct, yaw);
  EXPECT_NEAR(t.energy_pct, 0.0, 1e-12);
  EXPECT_NEAR(t.power_rms_error_w, 0.0, 1e-6);
  EXPECT_NEAR(t.ct_rms_error, 0.0, 1e-12);
  EXPECT_NEAR(t.yaw_rms_error_deg, 0.0, 1e-12);
  EXPECT_NEAR(t.optimum_energy_wh, 7e6 / 3600.0, 1e-6);
  // 10 % less power, yaw 1 deg off, C'_T 0.1 off: the errors are those offsets.
  for (std::size_t k = 0; k < 4; ++k) {
    p[k] *= 0.9;
    ct[k][0] += 0.1;
    yaw[k][0] -= 1.0;
  }
  t = optim::tracking(m, 1.0, p, ct, yaw);
  EXPECT_NEAR(t.energy_pct, -10.0, 1e-9);
  for (double q : t.energy_pct_by_quarter) EXPECT_NEAR(q, -10.0, 1e-9);
  EXPECT_NEAR(t.ct_rms_error, 0.1, 1e-12);
  EXPECT_NEAR(t.yaw_rms_error_deg, 1.0, 1e-9);
  EXPECT_NEAR(t.yaw_max_error_deg, 1.0, 1e-9);
  EXPECT_NEAR(t.power_mean_error_w, -0.1 * 7e6 / 4, 1e-6);
  EXPECT_NEAR(t.power_rms_error_w, 0.1 * std::sqrt((1 + 2.25 + 4 + 6.25) / 4.0) * 1e6, 1e-6);
}

TEST(MovingOptimumThreads, TrackOptimaOnTwoThreadsIsTrackOptimumOfEachObjective) {
  // Few evaluations and no reachability check: quick also under the sanitizers (the threads).
  const model::ModelParams p = test_support::small_two_turbine_case();
  optim::MovingOptimumOptions m = moving(2, 1);
  m.optimizer.max_evaluations = 3;
  m.optimizer.verify_steps = 0;
  const auto klu = test_support::solver_options(solver::LinearSolverKind::klu);
  const std::vector<optim::Objective> objectives{optim::Objective::power, optim::Objective::sfo_cost};
  const std::vector<optim::MovingOptimum> both = optim::track_optima(p, klu, objectives, {}, {}, m, 2);
  ASSERT_EQ(both.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const optim::MovingOptimum one = optim::track_optimum(p, klu, objectives[k], {}, {}, m);
    EXPECT_EQ(both[k].objective, objectives[k]);
    ASSERT_EQ(both[k].waypoints.size(), 3u);
    for (std::size_t w = 0; w < 3; ++w) {
      EXPECT_EQ(both[k].waypoints[w].q.ct_prime, one.waypoints[w].q.ct_prime);
      EXPECT_EQ(both[k].waypoints[w].q.yaw, one.waypoints[w].q.yaw);
      EXPECT_EQ(both[k].waypoints[w].farm_power_w, one.waypoints[w].farm_power_w);
    }
  }
  EXPECT_THROW((void)optim::track_optima(p, klu, objectives, {}, {}, m, 0), ConfigError);
}
