// Rainflow counting, damage-equivalent loads and actuator activity (harness/loads.hpp, issue 25),
// checked against ASTM E1049-85's worked example and closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/harness/loads.hpp"
#include "wflab/io/output.hpp"

using namespace wflab;
using harness::RainflowCycle;

namespace {

// Total count per range.
std::map<double, double> by_range(const std::vector<RainflowCycle>& cycles) {
  std::map<double, double> m;
  for (const auto& c : cycles) m[c.range] += c.count;
  return m;
}

std::string issue_text(const ConfigError& e) {
  std::string s;
  for (const auto& i : e.issues()) s += i.to_string() + "\n";
  return s;
}

}  // namespace

// ASTM E1049-85 §5.4.4, Fig. 6 (a) and its table of counts: the load history A..I.
TEST(Rainflow, AstmE1049WorkedExampleCycleTable) {
  const std::vector<double> x{-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cycles = harness::rainflow_count(x);
  const std::map<double, double> expected{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(by_range(cycles), expected);
  // The events of the standard's figure: A-B, B-C half; E-F full; C-D half; G-H, D-G, H-I half.
  const std::vector<RainflowCycle> events{{3, -0.5, 0.5}, {4, -1.0, 0.5}, {4, 1.0, 1.0}, {8, 1.0, 0.5},
                                          {9, 0.5, 0.5},  {8, 0.0, 0.5},  {6, 1.0, 0.5}};
  EXPECT_EQ(cycles, events);
}

TEST(Rainflow, TurningPointsDropFlatStretchesAndMonotoneRuns) {
  const std::vector<double> x{0, 0, 1, 2, 2, 3, 1, 1, -1, 4};
  EXPECT_EQ(harness::turning_points(x), (std::vector<double>{0, 3, -1, 4}));
  EXPECT_EQ(harness::turning_points(std::vector<double>{}), std::vector<double>{});
  EXPECT_EQ(harness::turning_points(std::vector<double>{5, 5, 5}), std::vector<double>{5});
  // Repeating every sample does not change the count of the ASTM example.
  const std::vector<double> twice{-2, -2, 1, 1, -3, -3, 5, 5, -1, -1, 3, 3, -4, -4, 4, 4, -2, -2};
  const std::map<double, double> expected{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(by_range(harness::rainflow_count(twice)), expected);
}

// A cosine of amplitude A over n whole periods, sampled with its peaks and valleys on samples:
// n cycles of range 2A, nothing else, and DEL = (n (2A)^m / N_eq)^(1/m).
TEST(Rainflow, SineOfAmplitudeAOverNPeriodsIsNCyclesOfRange2A) {
  const double a = 3.5e5, offset = 1.2e6;
  for (int n : {1, 4, 25}) {
    const int per_period = 20;
    std::vector<double> x;
    for (int k = 0; k <= n * per_period; ++k)
      x.push_back(offset + a * std::cos(2.0 * std::numbers::pi * k / per_period));
    const auto cycles = harness::rainflow_count(x);
    double total = 0;
    for (const auto& c : cycles) {
      EXPECT_NEAR(c.range, 2 * a, 1e-9 * a) << "n = " << n;
      EXPECT_NEAR(c.mean, offset, 1e-9 * offset);
      total += c.count;
    }
    EXPECT_EQ(total, n);
    for (double m : {4.0, 10.0}) {
      const double n_eq = 600;
      EXPECT_NEAR(harness::damage_equivalent_load(cycles, m, n_eq), 2 * a * std::pow(n / n_eq, 1 / m), 1e-9 * a);
    }
  }
}

TEST(Rainflow, ConstantSignalHasNoCyclesAndZeroDel) {
  const std::vector<double> x(500, 1.8e6);
  const auto cycles = harness::rainflow_count(x);
  EXPECT_TRUE(cycles.empty());
  EXPECT_EQ(harness::damage_equivalent_load(cycles, 4.0, 500.0), 0.0);
}

// The DEL sums the damage of every cycle: listing the (half) cycles in another order gives the
// same DEL, and a half cycle does half the damage of a full one.
TEST(Rainflow, OrderOfHalfCyclesDoesNotChangeTheDel) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(3000);
  double s = 0;
  for (auto& v : x) v = (s = 0.95 * s + normal(rng));
  auto cycles = harness::rainflow_count(x);
  long halves = std::count_if(cycles.begin(), cycles.end(), [](const RainflowCycle& c) { return c.count == 0.5; });
  ASSERT_GT(halves, 2);
  const double del = harness::damage_equivalent_load(cycles, 4.0, 3000.0);
  EXPECT_GT(del, 0.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(cycles.begin(), cycles.end(), rng);
    EXPECT_NEAR(harness::damage_equivalent_load(cycles, 4.0, 3000.0), del, 1e-12 * del);
  }
  const std::vector<RainflowCycle> one_full{{2.0, 0.0, 1.0}}, two_halves{{2.0, 0.0, 0.5}, {2.0, 1.0, 0.5}};
  EXPECT_EQ(harness::damage_equivalent_load(one_full, 4.0, 1.0), harness::damage_equivalent_load(two_halves, 4.0, 1.0));
}

TEST(Rainflow, BadWohlerExponentOrCycleCountIsNamed) {
  const std::vector<RainflowCycle> c{{1.0, 0.0, 1.0}};
  try {
    (void)harness::damage_equivalent_load(c, 0.0, 10.0);
    FAIL() << "m = 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(issue_text(e).find("loads.wohler_exponent = 0"), std::string::npos) << issue_text(e);
  }
  harness::LoadsOptions o;
  o.wohler_exponent = -2;
  o.equivalent_cycles = -1;
  o.yaw_dead_band_deg = std::nan("");
  try {
    harness::validate(o);
    FAIL() << "bad options accepted";
  } catch (const ConfigError& e) {
    const std::string t = issue_text(e);
    EXPECT_EQ(e.issues().size(), 3u) << t;
    EXPECT_NE(t.find("loads.wohler_exponent = -2: a finite Wöhler exponent m > 0"), std::string::npos) << t;
    EXPECT_NE(t.find("loads.equivalent_cycles = -1"), std::string::npos) << t;
    EXPECT_NE(t.find("loads.yaw_dead_band_deg = nan"), std::string::npos) << t;
  }
}

// compute_loads on a recorded series written by hand: DELs of the F and M columns, yaw travel from
// the initial yaw, reversals and duty with the dead band, C'_T travel, steps at each bound.
TEST(Loads, ActivityOfAHandWrittenRun) {
  const std::size_t n = 2;
  io::TimeseriesRecorder ts(n);
  const double deg = std::numbers::pi / 180.0;
  control::Bounds b;  // C'_T in [0.5, 2.5], yaw in [-30, 30] deg
  // turbine 1: yaw 0 -> 2 -> 5 -> 5.005 -> 3 -> 30 (bound) -> 30; turbine 2 holds yaw 0 and walks C'_T
  const std::vector<double> yaw1{2, 5, 5.005, 3, 30, 30};
  const std::vector<double> ct2{2.0, 2.5, 2.5, 1.0, 0.5, 0.5};
  const std::vector<double> f1{1e5, 3e5, 1e5, 3e5, 1e5, 3e5}, f2(6, 2e5);
  for (std::size_t k = 0; k < yaw1.size(); ++k) {
    model::TurbineOutputs out{{1e6, 1e6}, {8, 8}, {f1[k], f2[k]}, {90 * f1[k], 100 * f2[k]}};
    model::TurbineCommands q{{2.0, ct2[k]}, {yaw1[k] * deg, 0.0}};
    if (k >= 4) q.yaw[0] = b.yaw_max;
    ts.record(static_cast<double>(k + 1), out, q);
  }
  harness::LoadsOptions o;  // m = 4, N_eq = duration, dead band 0.01 deg
  const auto l = harness::compute_loads(ts, model::TurbineCommands::uniform(n, 2.0, 0.0), b, 6.0, o);
  EXPECT_EQ(l.equivalent_cycles, 6.0);
  // f1's turning points 1e5, 3e5, ... : five ranges of 2e5, counted 2.5 cycles in all.
  const double del1 = std::pow(2.5 * std::pow(2e5, 4) / 6.0, 0.25);
  EXPECT_NEAR(l.turbines.del_thrust_n[0], del1, 1e-9 * del1);
  EXPECT_NEAR(l.turbines.del_moment_nm[0], 90 * del1, 1e-9 * 90 * del1);
  EXPECT_EQ(l.turbines.del_thrust_n[1], 0.0);
  // yaw travel 2 + 3 + 0.005 + 2.005 + 27 + 0 = 34.01 deg; moves beyond 0.01 deg: 2, 3, -2.005, 27
  EXPECT_NEAR(l.turbines.yaw_travel_deg[0], 34.01, 1e-9);
  EXPECT_EQ(l.turbines.yaw_reversals[0], 2);
  EXPECT_DOUBLE_EQ(l.turbines.yaw_duty[0], 4.0 / 6.0);
  EXPECT_EQ(l.turbines.steps_at_yaw_max[0], 2);
  EXPECT_EQ(l.turbines.steps_at_yaw_min[0], 0);
  EXPECT_NEAR(l.turbines.ct_travel[1], 0.0 + 0.5 + 0 + 1.5 + 0.5 + 0, 1e-12);
  EXPECT_EQ(l.turbines.steps_at_ct_max[1], 2);
  EXPECT_EQ(l.turbines.steps_at_ct_min[1], 2);
  EXPECT_EQ(l.turbines.yaw_duty[1], 0.0);
  EXPECT_NEAR(l.farm.del_thrust_n, del1, 1e-9 * del1);
  EXPECT_NEAR(l.farm.yaw_duty, 2.0 / 6.0, 1e-15);
  EXPECT_EQ(l.farm.steps_at_ct_min + l.farm.steps_at_ct_max, 4);
  // The blade exponent and an explicit N_eq.
  o.wohler_exponent = 10;
  o.equivalent_cycles = 1e3;
  const auto l10 = harness::compute_loads(ts, model::TurbineCommands::uniform(n, 2.0, 0.0), b, 6.0, o);
  EXPECT_NEAR(l10.turbines.del_thrust_n[0], std::pow(2.5 * std::pow(2e5, 10) / 1e3, 0.1), 1e-9 * del1);
  // A dead band wider than every move: no duty, no reversals, the same travel.
  o.yaw_dead_band_deg = 30;
  const auto wide = harness::compute_loads(ts, model::TurbineCommands::uniform(n, 2.0, 0.0), b, 6.0, o);
  EXPECT_EQ(wide.turbines.yaw_duty[0], 0.0);
  EXPECT_EQ(wide.turbines.yaw_reversals[0], 0);
  EXPECT_EQ(wide.turbines.yaw_travel_deg[0], l.turbines.yaw_travel_deg[0]);
}
