// Spec §7.4: the official Actuator on a small grid, exact numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/turbine.hpp"

using namespace wflab::model;

TEST(Turbine, SpecSection74ThrustAndPower) {
  const Grid g(140, 120, 15, 13);
  const RotorCells c = locate_rotor(g, {40, 60}, 30);
  ASSERT_EQ(c.column, 5);
  ASSERT_EQ(c.j_lo, 5);
  ASSERT_EQ(c.j_hi, 8);
  const std::vector<double> u(static_cast<std::size_t>(g.field_size()), 8.0);
  const std::vector<double> v(u.size(), 0.0);
  const ActuatorParams a{1.2, 1.9, 0.99, 30.0};
  std::vector<double> thrust(4);
  const double yaw = 20.0 * M_PI / 180.0;
  const auto e = evaluate_rotor(g, u, v, c, 2.0, yaw, a, thrust);
  for (double f : thrust) {
    EXPECT_NEAR(-f * std::cos(yaw) * g.dy(), -1210.8, 0.05);  // S_x
    EXPECT_NEAR(f * std::sin(yaw) * g.dy(), 440.695, 5e-4);   // S_y
  }
  EXPECT_NEAR(e.power, 3.5676e5, 0.5);
  EXPECT_DOUBLE_EQ(e.rotor_u, 8.0);
}

TEST(Turbine, FreeStreamPowerIsTheHandFormula) {
  // Spec §7.1: P = 0.99 * 0.5 * 1.2 * pi * 63.2^2 * 2 * U^3 = 14 907.35 U^3 W.
  const Grid g(2518.8, 1558.4, 50, 25);
  const RotorCells c = locate_rotor(g, {400, 779.2}, 126.4);
  const std::vector<double> u(static_cast<std::size_t>(g.field_size()), 8.0);
  const std::vector<double> v(u.size(), 0.0);
  const auto e = evaluate_rotor(g, u, v, c, 2.0, 0.0, ActuatorParams{}, {});
  EXPECT_NEAR(e.power, 14907.35 * 512.0, 0.01 * 512);
}

TEST(Turbine, PowerCarriesCosCubedOfYawAndIsLinearInCt) {
  const Grid g(2518.8, 1558.4, 50, 25);
  const RotorCells c = locate_rotor(g, {400, 779.2}, 126.4);
  const std::vector<double> u(static_cast<std::size_t>(g.field_size()), 7.0);
  const std::vector<double> v(u.size(), 0.3);
  const double p0 = evaluate_rotor(g, u, v, c, 2.0, 0.0, {}, {}).power;
  const double p1 = evaluate_rotor(g, u, v, c, 1.0, 0.4, {}, {}).power;
  EXPECT_NEAR(p1 / p0, 0.5 * std::pow(std::cos(0.4), 3), 1e-14);
}
