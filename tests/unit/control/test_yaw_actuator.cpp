// The yaw drive inside a controller (control/yaw_actuator.hpp, issue 25): rate limit, dead band
// with hysteresis, and refused settings named by key and value.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "wflab/control/settings.hpp"
#include "wflab/control/yaw_actuator.hpp"
#include "wflab/core/error.hpp"

using namespace wflab;
using control::YawActuator;
using control::YawActuatorConfig;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(YawActuator, RateLimitMovesAtMostRateTimesDtAndStopsOnTheTarget) {
  YawActuator a;
  a.reset({0.3, 0.0}, 2.0, 1);  // 0.6 deg a step
  std::vector<double> applied{0.0}, cmd{0.0};
  const std::vector<double> target{2.0 * kDeg};
  std::vector<double> path;
  for (int k = 0; k < 5; ++k) {
    a.apply(target, applied, cmd);
    path.push_back(cmd[0] / kDeg);
    applied = cmd;
  }
  EXPECT_NEAR(path[0], 0.6, 1e-12);
  EXPECT_NEAR(path[1], 1.2, 1e-12);
  EXPECT_NEAR(path[2], 1.8, 1e-12);
  EXPECT_EQ(cmd[0], target[0]);  // reached exactly, then held
  EXPECT_EQ(path[3], path[4]);
}

TEST(YawActuator, DeadBandHoldsSmallTargetsAndFollowsOnceStartedUntilTheTarget) {
  YawActuator a;
  a.reset({0.0, 1.0}, 1.0, 2);
  std::vector<double> applied{0.0, 5.0 * kDeg}, cmd(2);
  a.apply(std::vector<double>{0.9 * kDeg, 4.2 * kDeg}, applied, cmd);
  EXPECT_EQ(cmd[0], 0.0);  // 0.9 deg: inside the band, held
  EXPECT_EQ(cmd[1], 5.0 * kDeg);
  a.apply(std::vector<double>{1.1 * kDeg, 5.5 * kDeg}, applied, cmd);
  EXPECT_EQ(cmd[0], 1.1 * kDeg);  // beyond it: moves, all the way without a rate limit
  EXPECT_EQ(cmd[1], 5.0 * kDeg);
  // With a rate limit the drive, once started, keeps going until it reaches the target even when
  // the rest of the way is inside the band (hysteresis).
  YawActuator b;
  b.reset({0.5, 1.0}, 1.0, 1);
  std::vector<double> pos{0.0}, out(1);
  const std::vector<double> target{1.2 * kDeg};
  for (int k = 0; k < 3; ++k) {
    b.apply(target, pos, out);
    pos = out;
  }
  EXPECT_EQ(pos[0], target[0]);  // 0.5, 1.0, 1.2 deg: the last 0.7 deg are inside the band
}

TEST(YawActuator, NoRateAndNoBandPassesTheTargetThrough) {
  YawActuator a;
  a.reset({}, 1.0, 1);
  EXPECT_FALSE(a.config().active());
  std::vector<double> cmd(1);
  a.apply(std::vector<double>{0.3}, std::vector<double>{-0.2}, cmd);
  EXPECT_EQ(cmd[0], 0.3);
}

TEST(YawActuator, BadSettingsAreNamed) {
  control::Settings s("sfo");
  s.set("yaw_rate_limit_deg_s", "-0.3");
  s.set("yaw_dead_band_deg", "-1");
  (void)control::read_yaw_actuator(s);
  try {
    s.finish();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sfo.yaw_rate_limit_deg_s = -0.3"), std::string::npos) << m;
    EXPECT_NE(m.find("sfo.yaw_dead_band_deg = -1"), std::string::npos) << m;
  }
}
