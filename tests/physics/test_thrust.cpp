// The rotor thrust force and the tower-base moment proxy of TurbineOutputs (issue 25), against the
// spec's actuator force (spec/wfsim-model.md §4.1–4.2) summed over the rotor cells by this test
// from the fields, with the rotor cells found here by the spec's rule (§1.4), not by the model.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "wflab/model/sensitivity.hpp"
#include "wflab/model/steady_state.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "../support/small_cases.hpp"

using namespace wflab;

namespace {

// argmin_k |c(k) - target| over k = 1..n, ties to the smallest k (spec §1.4).
template <typename Coord>
int nearest(int n, Coord c, double target) {
  int best = 1;
  for (int k = 2; k <= n; ++k)
    if (std::abs(c(k) - target) < std::abs(c(best) - target)) best = k;
  return best;
}

// F_t = A · (1/n_t) Σ_{J ∈ R_t} f_J with f_J = c_f ½ρ C'_T (cos γ |(u[i_t][J], ½(v[i_t][J] + v[i_t][J+1]))|)².
double thrust_from_fields(const model::ModelParams& p, std::size_t t, const model::FlowState& s, double ct, double yaw) {
  const double lx = p.length_x, ly = p.length_y;
  const int nx = p.nx, ny = p.ny;
  const auto xi = [&](int i) { return (i - 1) * lx / (nx - 1); };
  const auto yj = [&](int j) { return (j - 1) * ly / (ny - 1); };
  const double d = p.diameter_of(t);
  const int i = nearest(nx, xi, p.turbines[t].x);
  const int j_lo = nearest(ny, yj, p.turbines[t].y - d / 2), j_hi = nearest(ny, yj, p.turbines[t].y + d / 2);
  const auto at = [&](const std::vector<double>& f, int ii, int jj) { return f[static_cast<std::size_t>((ii - 1) * ny + (jj - 1))]; };
  double sum_f = 0;
  for (int j = j_lo; j <= j_hi; ++j) {
    const double ub = at(s.u, i, j), vb = 0.5 * (at(s.v, i, j) + at(s.v, i, j + 1));
    const double ue = std::cos(yaw) * std::hypot(ub, vb);
    sum_f += p.force_scale_of(t) * 0.5 * p.rho * ct * ue * ue;
  }
  const double area = std::numbers::pi * d * d / 4;
  return area * sum_f / (j_hi - j_lo + 1);
}

}  // namespace

// After steps with yaw (a deflected, sheared wake with v != 0 at the second rotor), each rotor's
// thrust equals the spec's force summed over its cells, and the moment is thrust x hub height
// (the second turbine with its own hub height, the first with the case's).
TEST(Thrust, EqualsTheSpecsActuatorForceSummedOverTheRotorCells) {
  auto p = test_support::small_two_turbine_case();
  p.hub_height = 87.6;
  p.turbines[1].hub_height = 119.0;
  p.turbines[1].force_scale = 1.4;
  model::WindFarmModel m(p, {});
  auto s = m.initial_state();
  const model::TurbineCommands q{{1.8, 1.3}, {25.0 * std::numbers::pi / 180, -10.0 * std::numbers::pi / 180}};
  for (int k = 0; k < 60; ++k) (void)m.step(s, q);
  const model::TurbineCommands probe{{2.2, 0.7}, {-15.0 * std::numbers::pi / 180, 5.0 * std::numbers::pi / 180}};
  const auto out = m.outputs(s, probe);
  ASSERT_EQ(out.thrust.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const double expected = thrust_from_fields(p, t, s, probe.ct_prime[t], probe.yaw[t]);
    EXPECT_NEAR(out.thrust[t], expected, 1e-12 * expected) << "turbine " << t + 1;
  }
  EXPECT_LT(out.thrust[1], 0.5 * out.thrust[0]);  // waked, and at a lower C'_T
  EXPECT_DOUBLE_EQ(out.tower_moment[0], out.thrust[0] * 87.6);
  EXPECT_DOUBLE_EQ(out.tower_moment[1], out.thrust[1] * 119.0);
  // The step reports the same outputs as outputs() at the state it starts from.
  const auto stepped = m.step(s, probe);
  EXPECT_EQ(stepped.thrust, out.thrust);
}

// In uniform flow U: F = c_f ½ρ (πD²/4) C'_T (U cos γ)² by hand, for the paper's rotor:
// 1.9 · 0.6 · 12 548.3 m² · 2 · 64 m²/s² = 1.8311 MN at 8 m/s, yaw 0.
TEST(Thrust, UniformFlowIsTheHandFormula) {
  model::ModelParams p;
  p.turbines = {{1000, 779.2}};
  model::WindFarmModel m(p, {});
  const auto s = m.initial_state();
  const auto out = m.outputs(s, model::TurbineCommands::uniform(1, 2.0, 0.0));
  EXPECT_NEAR(out.thrust[0], 1.8311e6, 0.0001e6);
  EXPECT_DOUBLE_EQ(out.tower_moment[0], 90.0 * out.thrust[0]);  // NREL 5 MW hub height by default
  const auto yawed = m.outputs(s, model::TurbineCommands::uniform(1, 2.0, 0.5));
  EXPECT_NEAR(yawed.thrust[0] / out.thrust[0], std::pow(std::cos(0.5), 2), 1e-14);
}

// The thrust's steady sensitivity S_F = C_F K⁻¹ B + D_F (SFO's thrust penalty, issue 25) at a
// converged steady state is the derivative of the steady input→thrust map: S_Fᵀ w against
// central differences of Σ_i w_i F_i over steady states solved by Newton (model::SteadySolver),
// and the forward and adjoint modes agree.
TEST(Thrust, SteadySensitivityEqualsFiniteDifferencesOfSteadyStates) {
  const auto p = test_support::three_turbine_jacobian_case();
  solver::SolverOptions klu;
  klu.linear_solver = solver::LinearSolverKind::klu;
  model::WindFarmModel m(p, klu);
  model::SteadySolver steady(m);
  const double deg = std::numbers::pi / 180;
  const model::TurbineCommands q{{1.9, 1.5, 1.2}, {8 * deg, -5 * deg, 3 * deg}};
  auto base = m.initial_state();
  ASSERT_TRUE(steady.solve(m, base, q).converged);
  const Eigen::Vector3d w(1.0, -0.4, 0.7);
  const auto weighted = [&](const model::TurbineCommands& c) {
    auto s = base;
    EXPECT_TRUE(steady.solve(m, s, c).converged);
    const auto f = m.outputs(s, c).thrust;
    return w[0] * f[0] + w[1] * f[1] + w[2] * f[2];
  };
  model::SteadySensitivity sens(m);
  sens.linearize(base, q);
  (void)sens.forward();
  sens.linearize_thrust(base, q);
  const Eigen::VectorXd fwd = sens.thrust_forward().transpose() * w;
  const Eigen::VectorXd adj = sens.thrust_adjoint(w);
  EXPECT_LT((fwd - adj).norm(), 1e-10 * adj.norm());
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 0.005 : 0.1 * deg;
    auto up = q, down = q;
    (j < 3 ? up.ct_prime : up.yaw)[static_cast<std::size_t>(j % 3)] += h;
    (j < 3 ? down.ct_prime : down.yaw)[static_cast<std::size_t>(j % 3)] -= h;
    const double fd = (weighted(up) - weighted(down)) / (2 * h);
    const double scale = std::max(std::abs(adj[j]), 0.1 * (j < 3 ? adj.head(3) : adj.tail(3)).cwiseAbs().maxCoeff());
    EXPECT_LT(std::abs(fd - adj[j]), 1e-4 * scale) << (j < 3 ? "C'_T" : "yaw") << " of T" << j % 3 + 1 << ": FD " << fd
                                                    << ", S_F^T w " << adj[j];
  }
}
