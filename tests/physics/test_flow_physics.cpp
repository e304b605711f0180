// Facts that do not come from the code: free stream, mass conservation, mirror symmetry,
// agreement of independent linear solvers, determinism (STYLE §9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "../support/paper_case.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "../support/small_cases.hpp"

using namespace wflab;
using solver::LinearSolverKind;

namespace {
double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
}  // namespace

TEST(FlowPhysics, FreeStreamIsPreservedWithoutTurbines) {
  auto p = test_support::paper_params();
  p.turbines.clear();
  for (auto kind : {LinearSolverKind::klu, LinearSolverKind::gmres}) {
    model::WindFarmModel m(p, test_support::solver_options(kind));
    auto s = m.initial_state();
    const model::TurbineCommands none;
    for (int k = 0; k < 200; ++k) m.step(s, none);
    double du = 0, dv = 0;
    for (double x : s.u) du = std::max(du, std::abs(x - p.u_inf));
    for (double x : s.v) dv = std::max(dv, std::abs(x - p.v_inf));
    EXPECT_LT(du, 1e-11 * p.u_inf) << solver::to_string(kind);
    EXPECT_LT(dv, 1e-11 * p.u_inf) << solver::to_string(kind);
  }
}

TEST(FlowPhysics, ContinuityRowsHoldToSolverPrecisionEveryStep) {
  // Each continuity row of E X = rhs is a discrete mass balance of a pressure cell.
  auto p = test_support::paper_params();
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::gmres));
  model::Discretization disc(m.grid(), p, m.rotors());  // an independent assembly of E
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  const auto& g = m.grid();
  for (int k = 1; k <= 300; ++k) {
    const auto before = s;
    m.step(s, cmd);
    if (k == 1) continue;  // relaxation mixes in the uniform start
    // Rebuild E at the start of step k: the continuity block and its rhs do not depend on X.
    disc.assemble(before.u, before.v, before.u, before.v, true, cmd);
    const Eigen::VectorXd r = disc.matrix() * s.x - disc.rhs();
    const double scale = g.dy() * p.u_inf;  // a typical face flux [m^2/s]
    EXPECT_LT(r.tail(g.np()).cwiseAbs().maxCoeff(), 1e-9 * scale) << "step " << k;
  }
}

TEST(FlowPhysics, MirrorSymmetricLayoutGivesMirrorSymmetricFlowWithoutMixingLength) {
  // A layout symmetric about y = Ly/2 with lm_slope = 0: the scheme is mirror-symmetric
  // (spec §9 item 9; with the mixing length on, the T_s shift breaks it by design).
  auto p = test_support::paper_params();
  p.lm_slope = 0.0;
  p.turbines = {{400, 400}, {400, 779.2}, {400, 1158.4}, {1032, 400}, {1032, 779.2},
                {1032, 1158.4}, {1664, 400}, {1664, 779.2}, {1664, 1158.4}};
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::klu));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  model::TurbineOutputs out;
  for (int k = 0; k < 300; ++k) out = m.step(s, cmd);
  const auto& g = m.grid();
  const int nx = g.nx(), ny = g.ny();
  double umax = 0, du = 0, dv = 0;
  for (int i = 1; i <= nx; ++i) {
    for (int j = 1; j <= ny; ++j) {
      umax = std::max(umax, std::abs(s.u[g.field(i, j)]));
      // u[i][J] sits at Y_J: mirror J <-> Ny+1-J. v[I][j] sits on the face between J-1 and J:
      // mirror j <-> Ny+2-j, with v changing sign.
      du = std::max(du, std::abs(s.u[g.field(i, j)] - s.u[g.field(i, ny + 1 - j)]));
      if (j >= 3 && j <= ny - 1)
        dv = std::max(dv, std::abs(s.v[g.field(i, j)] + s.v[g.field(i, ny + 2 - j)]));
    }
  }
  EXPECT_LT(du, 1e-10 * umax);
  EXPECT_LT(dv, 1e-10 * umax);
  // Turbines 1/3, 4/6, 7/9 mirror each other.
  for (int row = 0; row < 3; ++row)
    EXPECT_NEAR(out.power[3 * row], out.power[3 * row + 2], 1e-10 * out.power[3 * row]);
}

TEST(FlowPhysics, LinearSolverBackendsAgree) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel a(p, test_support::solver_options(LinearSolverKind::klu));
  model::WindFarmModel b(p, test_support::solver_options(LinearSolverKind::eigen_lu));
  model::WindFarmModel c(p, test_support::solver_options(LinearSolverKind::gmres));
  auto sa = a.initial_state(), sb = sa, sc = sa;
  auto cmd = model::TurbineCommands::uniform(2, 1.8, 0.2);
  for (int k = 0; k < 300; ++k) {
    const auto oa = a.step(sa, cmd);
    const auto ob = b.step(sb, cmd);
    const auto oc = c.step(sc, cmd);
    for (int t = 0; t < 2; ++t) {
      EXPECT_NEAR(ob.power[t], oa.power[t], 1e-10 * oa.power[t]) << "eigen_lu, step " << k;
      EXPECT_NEAR(oc.power[t], oa.power[t], 1e-10 * oa.power[t]) << "gmres, step " << k;
    }
  }
  const double scale = 8.0;
  EXPECT_LT(max_abs_diff(sa.u, sb.u), 1e-10 * scale);
  EXPECT_LT(max_abs_diff(sa.u, sc.u), 1e-10 * scale);
  EXPECT_LT(max_abs_diff(sa.v, sc.v), 1e-10 * scale);
}

TEST(FlowPhysics, TwoRunsAreBitIdentical) {
  const auto p = test_support::small_two_turbine_case();
  for (auto kind : {LinearSolverKind::klu, LinearSolverKind::gmres}) {
    model::WindFarmModel a(p, test_support::solver_options(kind));
    model::WindFarmModel b(p, test_support::solver_options(kind));
    auto sa = a.initial_state(), sb = b.initial_state();
    const auto cmd = model::TurbineCommands::uniform(2, 2.0, -0.1);
    for (int k = 0; k < 200; ++k) {
      const auto oa = a.step(sa, cmd);
      const auto ob = b.step(sb, cmd);
      ASSERT_EQ(std::memcmp(oa.power.data(), ob.power.data(), 2 * sizeof(double)), 0);
    }
    EXPECT_EQ(std::memcmp(sa.u.data(), sb.u.data(), sa.u.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(sa.x.data(), sb.x.data(), sa.x.size() * sizeof(double)), 0);
  }
}

TEST(FlowPhysics, SteadyFirstStepConvergesWithPicardIterations) {
  // start_uniform = false: the first step is a steady (tau = inf) Picard solve (spec §5.2).
  auto p = test_support::small_two_turbine_case();
  p.start_uniform = false;
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::klu));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(2, 2.0, 0.0);
  m.step(s, cmd);
  for (double x : s.u) EXPECT_TRUE(std::isfinite(x));
  // The wake is already there after one step: the downstream rotor sees less than u_inf.
  const auto out = m.outputs(s, cmd);
  EXPECT_LT(out.rotor_u[1], 0.95 * p.u_inf);
}
