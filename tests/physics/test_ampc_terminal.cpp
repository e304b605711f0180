// AMPC-RTI's steady terminal cost (issue 24 item 1, control/ampc_terminal.hpp): its value is the
// steady farm power (or SFO's cost J) of holding an input, and its gradient, the adjoint of the
// steady equations, equals central differences of steady states solved afresh.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wflab/control/ampc_terminal.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "../support/small_cases.hpp"

using namespace wflab;

namespace {

// A state near the steady state of `q` on the tiny case (time-stepped from uniform flow).
model::FlowState near_steady(const model::ModelParams& p, const model::TurbineCommands& q) {
  model::WindFarmModel m(p, {});
  auto s = m.initial_state();
  for (int k = 0; k < 300; ++k) m.step(s, q);
  return s;
}

// ∇T against central differences of T, every component, both steady kinds. T's steady states are
// solved from the same start each time (Newton to ‖F_ss‖ <= 1e-12 relative), so the differences
// see only the steady map.
void expect_gradient_is_central_differences(control::TerminalCost kind, double weight) {
  const auto p = test_support::tiny_two_turbine_case();
  const model::TurbineCommands q{{1.7, 2.1}, {0.12, -0.07}};  // yaw in rad, away from every kink at 0
  const auto from = near_steady(p, q);
  control::SteadyTerminalCost t(p, {}, kind, weight, 1.0e6, 2.8e-3, 1.5e-5 * (180 / std::numbers::pi) * (180 / std::numbers::pi));
  const auto v = t.evaluate(from, q, true);
  ASSERT_EQ(v.gradient.size(), 4);
  EXPECT_GT(v.farm_power_w, 0.0);
  const double h[4] = {1e-4, 1e-4, 1e-4, 1e-4};  // C'_T; yaw [rad]
  for (int i = 0; i < 4; ++i) {
    model::TurbineCommands plus = q, minus = q;
    if (i < 2) {
      plus.ct_prime[i] += h[i];
      minus.ct_prime[i] -= h[i];
    } else {
      plus.yaw[i - 2] += h[i];
      minus.yaw[i - 2] -= h[i];
    }
    const double fd = (t.evaluate(v.steady, plus, false).value - t.evaluate(v.steady, minus, false).value) / (2 * h[i]);
    EXPECT_NEAR(v.gradient[i], fd, 1e-6 * std::abs(fd)) << "component " << i;
    EXPECT_GT(std::abs(fd), 1e-4 * v.gradient.cwiseAbs().maxCoeff()) << "a component the test does not see";
  }
}

}  // namespace

TEST(AmpcTerminal, SteadyPowerGradientIsCentralDifferences) {
  expect_gradient_is_central_differences(control::TerminalCost::steady_power, 37.0);
}

TEST(AmpcTerminal, SfoCostGradientIsCentralDifferences) {
  expect_gradient_is_central_differences(control::TerminalCost::sfo_cost, 37.0);
}

TEST(AmpcTerminal, ValueIsTheWeightedSteadyPowerOfTheTimeSteppedFlowAndSfosCost) {
  const auto p = test_support::tiny_two_turbine_case();
  const model::TurbineCommands q{{1.7, 2.1}, {0.12, -0.07}};
  model::WindFarmModel m(p, {});
  auto s = m.initial_state();
  for (int k = 0; k < 3000; ++k) m.step(s, q);  // held until steady: the fixed point of the dynamics
  const double p_held = m.outputs(s, q).total_power();
  control::SteadyTerminalCost power(p, {}, control::TerminalCost::steady_power, 5.0, 1e6, 0.0, 0.0);
  const auto v = power.evaluate(near_steady(p, q), q, false);
  EXPECT_NEAR(v.farm_power_w, p_held, 1e-8 * p_held);
  EXPECT_NEAR(v.value, 5.0 * v.farm_power_w, 1e-12 * v.value);
  // J = ((P − P_ref)/P_ref)² + μ‖ν‖² + μ_γ‖γ‖², T = −w P_ref J.
  const double p_ref = 2.0 * p_held, mu = 2.8e-3, mu_yaw = 0.05;
  control::SteadyTerminalCost cost(p, {}, control::TerminalCost::sfo_cost, 5.0, p_ref, mu, mu_yaw);
  const auto c = cost.evaluate(near_steady(p, q), q, false);
  const double e = (c.farm_power_w - p_ref) / p_ref;
  const double j = e * e + mu * (1.7 * 1.7 + 2.1 * 2.1) + mu_yaw * (0.12 * 0.12 + 0.07 * 0.07);
  EXPECT_NEAR(c.value, -5.0 * p_ref * j, 1e-10 * std::abs(c.value));
}
