// Facts that do not come from the code: free stream, mass conservation, mirror symmetry,
// agreement of independent linear solvers, determinism (STYLE §9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "../support/paper_case.hpp"
#include "wflab/model/discretization.hpp"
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

TEST(FlowPhysics, MassIsConservedInEveryInteriorCellFromTheFaceFluxesEveryStep) {
  // The mass balance of each interior pressure cell (I, J), 2 <= I <= Nx-2, 3 <= J <= Ny-2,
  // computed from the u and v fields and the grid spacings alone (not through the Discretization
  // under test): inflow minus outflow through its four faces, u on the x-faces (Δy each) and v on
  // the y-faces (Δx each), is zero. The lateral fluxes carry WFSim's weight 2 (spec §2.9, the
  // paper's E); the edge cells, where the scheme drops a face (J = 2, Ny-1, I = Nx-1), are left out.
  auto p = test_support::paper_params();
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::gmres));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  const auto& g = m.grid();
  const int nx = g.nx(), ny = g.ny();
  const auto at = [&](const std::vector<double>& f, int i, int j) {
    return f[static_cast<std::size_t>((i - 1) * ny + (j - 1))];
  };
  const double scale = g.dy() * p.u_inf;  // a typical face flux [m^2/s]
  for (int k = 1; k <= 300; ++k) {
    m.step(s, cmd);
    if (k == 1) continue;  // relaxation mixes in the uniform start
    double worst = 0;
    for (int i = 2; i <= nx - 2; ++i)
      for (int j = 3; j <= ny - 2; ++j) {
        const double net_in = g.dy() * (at(s.u, i, j) - at(s.u, i + 1, j)) + 2.0 * g.dx() * (at(s.v, i, j) - at(s.v, i, j + 1));
        worst = std::max(worst, std::abs(net_in));
      }
    EXPECT_LT(worst, 1e-9 * scale) << "step " << k;
    // The flow is not trivially uniform: the check has something to conserve.
    if (k == 300) {
      EXPECT_GT(*std::max_element(s.v.begin(), s.v.end()), 1e-3 * p.u_inf);
    }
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

TEST(FlowPhysics, SteadyFirstStepStopsAfterTwoPicardIterationsWithALowerResidual) {
  // start_uniform = false: the first step is a steady (tau = inf) Picard loop (spec §5.2) that
  // stops when the change ε stops falling. ε is measured on the relaxed update α (X* − X) with
  // α = 1 − 0.9^it growing (0.1, 0.19, ...), so the second change is larger than the first and the
  // loop stops after two iterations whatever max_it_steady allows: it does not converge. What it
  // does, measured from outside the loop with the residual of the steady equations E(X) X − b(X)
  // rebuilt at the step's result (no time term): the second iteration lowers the residual, and
  // more allowed iterations change nothing.
  auto p = test_support::small_two_turbine_case();
  p.start_uniform = false;
  const auto cmd = model::TurbineCommands::uniform(2, 2.0, 0.0);
  std::vector<double> residual;
  std::vector<Eigen::VectorXd> x;
  for (int max_it : {1, 2, 50}) {
    auto o = test_support::solver_options(LinearSolverKind::klu);
    o.max_it_steady = max_it;
    model::WindFarmModel m(p, o);
    auto s = m.initial_state();
    m.step(s, cmd);
    for (double u : s.u) ASSERT_TRUE(std::isfinite(u));
    model::Discretization d(m.grid(), p, m.rotors());
    d.assemble(s.u, s.v, s.u, s.v, false, cmd);
    const Eigen::VectorXd r = d.matrix() * s.x - d.rhs();
    const int n_mom = m.grid().nu() + m.grid().nv();
    residual.push_back(r.head(n_mom).norm() / d.rhs().head(n_mom).norm());
    x.push_back(s.x);
    // The wake is already there after one step: the downstream rotor sees less than u_inf.
    if (max_it == 2) {
      EXPECT_LT(m.outputs(s, cmd).rotor_u[1], 0.95 * p.u_inf);
    }
  }
  EXPECT_LT(residual[1], 0.6 * residual[0]) << "the second iteration must reduce the steady residual";
  EXPECT_TRUE(x[2] == x[1]) << "the loop must stop after two iterations (max_it_steady 50 = 2)";
  EXPECT_FALSE(x[1] == x[0]);
}
