// The greedy steady state of the paper case (spec/wfsim-model.md §5.5: 6000 greedy steps from
// uniform flow) is a zero of F_ss(X, q) = (E(X) − A) X − b(X, q) when X is the solution vector
// state.x, not when X is gathered from the fields (controllers.md §0.3 "Which X is the state").
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_case.hpp"
#include "wflab/model/discretization.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/klu_solver.hpp"

using namespace wflab;

namespace {
// The shared fixture: the paper layout and its 6000-step greedy spin-up (gmres), made once.
const test_support::GreedySpinUp& steady() { return test_support::greedy_spin_up(); }

// F_ss(X, q) = E X − (A X + b) with E and b built from the fields of `fields`; also ‖A X + b‖.
struct Residual {
  double max_abs;
  double rhs_norm;
};
Residual steady_residual(const model::WindFarmModel& m, const model::FlowState& fields, const Eigen::VectorXd& x,
                         const model::TurbineCommands& q) {
  model::Discretization d(m.grid(), m.params(), m.rotors());
  d.assemble(fields.u, fields.v, fields.u, fields.v, true, q);  // rhs = A X + b
  return {(d.matrix() * x - d.rhs()).cwiseAbs().maxCoeff(), d.rhs().norm()};
}
}  // namespace

TEST(SteadyResidualLong, VanishesAtTheGreedySteadyStateWithTheSolutionVector) {
  const auto& c = steady();
  const Residual r = steady_residual(c.model, c.state, c.state.x, c.greedy);
  // "Solver precision": GMRES stops at ‖r‖₂ <= krylov_rel_tol ‖rhs‖₂ (≈ 1.8e-6 here; measured
  // max |F| ≈ 3.9e-7; with KLU it is 1.6e-9 as in controllers.md §0.3). One more step changes
  // X by ~1e-13, so the steady and the one-step residual are the same to that precision.
  EXPECT_LT(r.max_abs, c.model.solver_options().krylov_rel_tol * r.rhs_norm);
  // Fields rebuilt from X are the state's fields, so the residual is a function of X alone.
  const auto rebuilt = c.model.state_from_vector(c.state.x);
  EXPECT_EQ(steady_residual(c.model, rebuilt, rebuilt.x, c.greedy).max_abs, r.max_abs);
}

TEST(SteadyResidualLong, DoesNotVanishWithPressureGatheredFromTheFields) {
  // The ghost update overwrites p unknowns at J = 2, J = Ny−1 and I = Nx−1 (spec §5.4).
  const auto& c = steady();
  // controllers.md §0.3 reports max |F| ≈ 204 (measured here: 204.0).
  const Residual r = steady_residual(c.model, c.state, c.model.gather(c.state), c.greedy);
  EXPECT_GT(r.max_abs, 100.0);
}

TEST(SteadyResidualLong, SensitivityAtGreedyMatchesAnIndependentImplementation) {
  // S = C K⁻¹ B + D at the greedy steady state (controllers.md eq. 1.2), forward (18 right-hand
  // sides) and adjoint (one transposed solve); they must agree to 1e-10 (controllers.md §1.2).
  const auto& c = steady();
  model::Linearization lin(c.model);
  lin.assemble_steady_linearization(c.state, c.greedy);
  solver::KluSolver klu;
  klu.analyze(lin.steady_jacobian(), {});
  klu.factorize(lin.steady_jacobian());

  Eigen::MatrixXd z = lin.input_matrix();
  klu.solve_in_place(z);
  const Eigen::MatrixXd s = lin.power_state_jacobian() * z + lin.power_input_jacobian();
  const Eigen::VectorXd forward = s.colwise().sum().transpose();

  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(9);
  Eigen::VectorXd w(lin.size());
  klu.solve_transposed(lin.power_state_jacobian().transpose() * ones, w);
  const Eigen::VectorXd adjoint = lin.input_matrix().transpose() * w + lin.power_input_jacobian().transpose() * ones;
  EXPECT_LT((forward - adjoint).norm(), 1e-10 * adjoint.norm());

  // controllers.md §1.3 lists Σ_i ∂P_i/∂γ_j [W/deg] at greedy from an independent implementation
  // (finite-difference Jacobians), rounded as printed: ours must round to the same values.
  const double printed[9] = {1.17e4, 3.1e3, -5.6e3, 3.9e3, 0.3e3, -5.4e3, 0.9e3, 0.05e3, -3.4e3};
  const double half_unit[9] = {50, 50, 50, 50, 50, 50, 50, 5, 50};
  for (int j = 0; j < 9; ++j) {
    const double per_deg = adjoint[9 + j] * M_PI / 180.0;
    EXPECT_NEAR(per_deg, printed[j], half_unit[j]) << "yaw of T" << j + 1;
  }
}
