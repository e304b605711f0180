// Every Jacobian of model/linearization against central finite differences of the residuals
// R(Y, X, q) = E(X) Y − A X − b(X, q) and F_ss(X, q) = (E(X) − A) X − b(X, q) and of the
// plant's power (controllers.md §0.3, STYLE §9). The residuals are evaluated with an
// independent Discretization on the fields of WindFarmModel::state_from_vector(X).
//
// The point: a 20 × 12 grid, three turbines (two yawed), mixing length on, after 150 steps
// (wakes developed, flow non-uniform), plus a random perturbation so that no upwind max(·, 0)
// or |Δu| kink lies within the finite-difference step (checked: kink_margin). Away from kinks
// R is linear in X for fixed Y and F_ss is quadratic, so central differences are exact up to
// round-off; the power has a small third derivative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../support/paper_case.hpp"
#include "../support/small_cases.hpp"
#include "wflab/model/discretization.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using model::FlowState;
using model::TurbineCommands;

namespace {
constexpr double kTol = 1e-6;   // relative error ‖fd − J d‖ / ‖J d‖
constexpr double kEps = 1e-6;   // finite-difference step [m/s, Pa, -, rad] along a unit-variance direction
constexpr int kDirections = 4;  // random directions per check

model::ModelParams small_case() { return test_support::three_turbine_jacobian_case(); }

// small_case with rotors of their own: T1 a larger D, T2 its own c_f, T3 its own D and c_p.
// Every derivative below must hold turbine by turbine with each rotor's own values.
model::ModelParams own_rotors_case() {
  model::ModelParams p = small_case();
  p.turbines[0].diameter = 330;
  p.turbines[1].force_scale = 1.3;
  p.turbines[2].diameter = 180;
  p.turbines[2].power_scale = 0.7;
  return p;
}

solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

TurbineCommands commands() { return {{2.0, 1.6, 1.2}, {0.26, -0.17, 0.0}}; }

double rel_error(const Eigen::VectorXd& fd, const Eigen::VectorXd& exact) {
  return (fd - exact).norm() / std::max(exact.norm(), std::numeric_limits<double>::min());
}

// Residuals evaluated through the plant's own assembly.
class Residuals {
 public:
  explicit Residuals(const model::WindFarmModel& m) : m_(m), d_(m.grid(), m.params(), m.rotors()) {}
  // E(X) Y (with the time term) and b(X, q) (= rhs − A X).
  Eigen::VectorXd ey(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const TurbineCommands& q) {
    assemble(x, q, true);
    return d_.matrix() * y;
  }
  Eigen::VectorXd b(const Eigen::VectorXd& x, const TurbineCommands& q) {
    assemble(x, q, false);  // without the time term the right-hand side is b alone
    return d_.rhs();
  }
  Eigen::VectorXd r(const Eigen::VectorXd& y, const Eigen::VectorXd& x, const TurbineCommands& q) {
    assemble(x, q, true);  // rhs = A X + b
    return d_.matrix() * y - d_.rhs();
  }
  Eigen::VectorXd f_ss(const Eigen::VectorXd& x, const TurbineCommands& q) { return r(x, x, q); }
  Eigen::VectorXd power(const Eigen::VectorXd& x, const TurbineCommands& q) const {
    const auto out = m_.outputs(m_.state_from_vector(x), q);
    return Eigen::Map<const Eigen::VectorXd>(out.power.data(), static_cast<Eigen::Index>(out.power.size()));
  }

 private:
  void assemble(const Eigen::VectorXd& x, const TurbineCommands& q, bool time_term) {
    const FlowState s = m_.state_from_vector(x);
    d_.assemble(s.u, s.v, s.u, s.v, time_term, q);
  }
  const model::WindFarmModel& m_;
  model::Discretization d_;
};

// Central difference of f along d in X.
template <class F>
Eigen::VectorXd fd_x(F f, const Eigen::VectorXd& x, const Eigen::VectorXd& d) {
  return (f(x + kEps * d) - f(x - kEps * d)) / (2.0 * kEps);
}
// Central difference of f along dq = (dC'_T, dyaw) in q.
template <class F>
Eigen::VectorXd fd_q(F f, const TurbineCommands& q, const Eigen::VectorXd& dq) {
  auto shifted = [&](double s) {
    TurbineCommands c = q;
    const std::size_t n = c.ct_prime.size();
    for (std::size_t t = 0; t < n; ++t) {
      c.ct_prime[t] += s * dq[static_cast<Eigen::Index>(t)];
      c.yaw[t] += s * dq[static_cast<Eigen::Index>(n + t)];
    }
    return c;
  };
  return (f(shifted(kEps)) - f(shifted(-kEps))) / (2.0 * kEps);
}

// Smallest |argument| of any upwind max(±F, 0) or active mixing-length |Δu| (in m/s), i.e. how
// far the point is from the nearest kink of spec §2.2–2.3.
double kink_margin(const model::WindFarmModel& m, const FlowState& s) {
  const auto& g = m.grid();
  const std::vector<double> lm = model::Discretization(g, m.params(), m.rotors()).mixing_length();
  auto U = [&](int i, int j) { return s.u[g.field(i, j)]; };
  auto V = [&](int i, int j) { return s.v[g.field(i, j)]; };
  double margin = std::numeric_limits<double>::infinity();
  auto see = [&](double a) { margin = std::min(margin, std::abs(a)); };
  const int nx = g.nx(), ny = g.ny();
  for (int i = 3; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      see(U(i + 1, j) + U(i, j));
      see(U(i, j) + U(i - 1, j));
      see(V(i, j + 1) + V(i - 1, j + 1));
      see(V(i, j) + V(i - 1, j));
      if (lm[g.field(i, j)] == 0.0) continue;
      if (j < ny - 1) see(U(i, j + 1) - U(i, j));
      if (j > 2) see(U(i + 1, j - 1) - U(i + 1, j));
    }
  }
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 3; j <= ny - 1; ++j) {
      see(U(i + 1, j) + U(i + 1, j - 1));
      see(U(i, j) + U(i, j - 1));
      see(V(i, j) + V(i, j + 1));
      see(V(i, j - 1) + V(i, j));
      if (lm[g.field(i, j)] == 0.0) continue;
      if (i < nx - 1) see(V(i + 1, j) - V(i, j));
      see(V(i - 1, j) - V(i, j));
    }
  }
  return margin;
}

// Parameter: false = small_case (one D, c_f, c_p), true = own_rotors_case.
class LinearizationFd : public ::testing::TestWithParam<bool> {
 protected:
  LinearizationFd() : model_(GetParam() ? own_rotors_case() : small_case(), klu()), lin_(model_), res_(model_), rng_(20240611) {
    auto s = model_.initial_state();
    const auto q = commands();
    for (int k = 0; k < 150; ++k) model_.step(s, q);
    x_ = s.x + 0.05 * random_vector(s.x.size());
    at_ = model_.state_from_vector(x_);
    // Y: the next state from the perturbed point, perturbed as well (so Y ≠ X).
    FlowState next = at_;
    next.step = s.step;
    model_.step(next, q);
    y_ = next.x + 0.05 * random_vector(next.x.size());
  }
  Eigen::VectorXd random_vector(Eigen::Index n) {
    std::normal_distribution<double> normal;
    Eigen::VectorXd d(n);
    for (auto& e : d) e = normal(rng_);
    return d;
  }
  // A direction moves each field value by at most max|d| kEps (about 5e-6): the kinks are farther.
  void SetUp() override {
    ASSERT_GT(kink_margin(model_, at_), 100.0 * kEps) << "the test point is too close to a kink";
    double ul = 1e9, uh = -1e9;
    for (double u : at_.u) ul = std::min(ul, u), uh = std::max(uh, u);
    ASSERT_GT(uh - ul, 2.0) << "the flow is not developed";
  }

  model::WindFarmModel model_;
  model::Linearization lin_;
  Residuals res_;
  std::mt19937 rng_;
  Eigen::VectorXd x_;
  FlowState at_;
  Eigen::VectorXd y_;
};
}  // namespace

TEST_P(LinearizationFd, ConvectiveJacobianIsTheDerivativeOfEY) {
  const auto q = commands();
  const auto& je = lin_.assemble_convective_jacobian(at_, y_);
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd d = random_vector(x_.size());
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.ey(x, y_, q); }, x_, d);
    EXPECT_LT(rel_error(fd, je * d), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, RhsJacobianIsTheDerivativeOfB) {
  const auto q = commands();
  const auto& db = lin_.assemble_rhs_jacobian(at_, q);
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd d = random_vector(x_.size());
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.b(x, q); }, x_, d);
    EXPECT_LT(rel_error(fd, db * d), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, RhsJacobianOfTheForcingAloneMatches) {
  // The forcing rows are a small part of ∂b/∂X: check them separately, in directions that
  // only move the rotor-cell velocities.
  const auto q = commands();
  const auto& db = lin_.assemble_rhs_jacobian(at_, q);
  const auto& g = model_.grid();
  for (int k = 0; k < kDirections; ++k) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(x_.size());
    for (const auto& c : model_.rotors())
      for (int j = c.j_lo; j <= c.j_hi + 1; ++j) {
        if (j <= c.j_hi) d[g.u_unknown(c.column, j)] = random_vector(1)[0];
        if (const int r = g.v_unknown(c.column, j); r >= 0) d[r] = random_vector(1)[0];
      }
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.b(x, q); }, x_, d);
    EXPECT_LT(rel_error(fd, db * d), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, StateMatrixIsMinusTheResidualJacobian) {
  // ∂R/∂X (Y, X, q) = −𝒜(X, q; Y), with Y the next state (the AMPC case).
  const auto q = commands();
  const auto& a = lin_.assemble_state_matrix(at_, q, y_);
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd d = random_vector(x_.size());
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.r(y_, x, q); }, x_, d);
    EXPECT_LT(rel_error(fd, -(a * d)), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, SteadyJacobianIsTheDerivativeOfTheSteadyResidual) {
  const auto q = commands();
  const auto& kmat = lin_.assemble_steady_jacobian(at_, q);
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd d = random_vector(x_.size());
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.f_ss(x, q); }, x_, d);
    EXPECT_LT(rel_error(fd, kmat * d), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, SteadyJacobianIsEMinusTheStateMatrixAtYEqualX) {
  const auto q = commands();
  model::Discretization d(model_.grid(), model_.params(), model_.rotors());
  d.assemble(at_.u, at_.v, at_.u, at_.v, true, q);
  const solver::SparseMatrix expected = d.matrix() - lin_.assemble_state_matrix(at_, q, at_.x);
  const solver::SparseMatrix diff = lin_.assemble_steady_jacobian(at_, q) - expected;
  const double scale = expected.coeffs().cwiseAbs().maxCoeff();
  EXPECT_LT(diff.coeffs().cwiseAbs().maxCoeff(), 1e-12 * scale);
}

TEST_P(LinearizationFd, InputMatrixIsTheDerivativeOfBInEveryInput) {
  // Each input alone (C'_T per unit, yaw per radian), then random directions in q.
  const auto q = commands();
  const Eigen::MatrixXd b = lin_.assemble_input_matrix(at_, q);
  const int nq = 2 * lin_.num_turbines();
  ASSERT_EQ(b.cols(), nq);
  auto rhs = [&](const TurbineCommands& c) { return res_.b(x_, c); };
  for (int j = 0; j < nq; ++j) {
    const Eigen::VectorXd dq = Eigen::VectorXd::Unit(nq, j);
    EXPECT_LT(rel_error(fd_q(rhs, q, dq), b * dq), kTol) << "input " << j;
  }
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd dq = random_vector(nq);
    // −B is ∂R/∂q (and ∂F_ss/∂q).
    const Eigen::VectorXd fd = fd_q([&](const TurbineCommands& c) { return res_.r(y_, x_, c); }, q, dq);
    EXPECT_LT(rel_error(fd, -(b * dq)), kTol) << "direction " << k;
  }
}

TEST_P(LinearizationFd, PowerJacobiansAreTheDerivativesOfThePlantPower) {
  const auto q = commands();
  lin_.assemble_power_jacobians(at_, q);
  const auto& c = lin_.power_state_jacobian();
  const Eigen::MatrixXd& dm = lin_.power_input_jacobian();
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::VectorXd d = random_vector(x_.size());
    const Eigen::VectorXd fd = fd_x([&](const Eigen::VectorXd& x) { return res_.power(x, q); }, x_, d);
    EXPECT_LT(rel_error(fd, c * d), kTol) << "direction " << k;
  }
  const int nq = 2 * lin_.num_turbines();
  auto power = [&](const TurbineCommands& cmd) { return res_.power(x_, cmd); };
  for (int j = 0; j < nq; ++j) {
    const Eigen::VectorXd dq = Eigen::VectorXd::Unit(nq, j);
    const Eigen::VectorXd exact = dm * dq;
    if (j == lin_.num_turbines() + 2) {  // yaw 0: dP/dγ = 0 exactly
      EXPECT_EQ(exact.norm(), 0.0);
      EXPECT_LT(fd_q(power, q, dq).norm(), 1e-6 * res_.power(x_, q).norm());
      continue;
    }
    EXPECT_LT(rel_error(fd_q(power, q, dq), exact), kTol) << "input " << j;
  }
  // D is two diagonal blocks: D1 = P / C'_T, D2 = −3 tan(γ) P.
  const Eigen::VectorXd p = res_.power(x_, q);
  for (int t = 0; t < lin_.num_turbines(); ++t) {
    for (int j = 0; j < nq; ++j) {
      if (j != t && j != lin_.num_turbines() + t) {
        EXPECT_EQ(dm(t, j), 0.0);
      }
    }
    EXPECT_NEAR(dm(t, t), p[t] / q.ct_prime[static_cast<std::size_t>(t)], 1e-12 * p[t]);
    EXPECT_NEAR(dm(t, lin_.num_turbines() + t), -3.0 * std::tan(q.yaw[static_cast<std::size_t>(t)]) * p[t],
                1e-9 * p[t]);
  }
}

TEST_P(LinearizationFd, PatternsAreFixedAndHaveNoPressureColumns) {
  const auto q = commands();
  lin_.assemble_steady_linearization(at_, q);
  const auto& kmat = lin_.steady_jacobian();
  const double* k_values = kmat.valuePtr();
  const auto k_nnz = kmat.nonZeros();
  const auto b_nnz = lin_.input_matrix().nonZeros();
  const auto c_nnz = lin_.power_state_jacobian().nonZeros();
  lin_.assemble_steady_linearization(model_.initial_state(), model::TurbineCommands::uniform(3, 0.5, 0.5));
  EXPECT_EQ(kmat.valuePtr(), k_values);
  EXPECT_EQ(kmat.nonZeros(), k_nnz);
  EXPECT_EQ(lin_.input_matrix().nonZeros(), b_nnz);
  EXPECT_EQ(lin_.power_state_jacobian().nonZeros(), c_nnz);
  // u, v enter E and b nonlinearly; p only through the constant couplings B1, B2.
  const auto& g = model_.grid();
  const int first_p = g.nu() + g.nv();
  for (const auto* m : {&lin_.convective_jacobian(), &lin_.rhs_jacobian(), &lin_.power_state_jacobian()})
    EXPECT_EQ(m->outerIndexPtr()[m->cols()] - m->outerIndexPtr()[first_p], 0);
}

TEST_P(LinearizationFd, SteadyJacobianHasTheSpecsExtraEntries) {
  // controllers.md §0.3 "Sparsity pattern": u rows contain u(i+1, J−1) (the T_s shift), and the
  // v rows of the three forcing columns contain the rotor cells u(i_t, j), v(i_t, j), v(i_t, j+1).
  const auto& kmat = lin_.assemble_steady_jacobian(at_, commands());
  const auto& g = model_.grid();
  const auto& c = model_.rotors()[0];
  auto has = [&](int r, int col) {
    for (solver::SparseMatrix::InnerIterator it(kmat, col); it; ++it)
      if (it.row() == r) return true;
    return false;
  };
  const int i = c.column + 3, j = c.j_lo + 1;  // in the first turbine's wake, mixing length > 0
  EXPECT_TRUE(has(g.u_unknown(i, j), g.u_unknown(i + 1, j - 1)));
  for (int col = c.column; col <= c.column + 2; ++col) {
    const int r = g.v_unknown(col, c.j_hi);
    EXPECT_TRUE(has(r, g.u_unknown(c.column, c.j_hi)));
    EXPECT_TRUE(has(r, g.v_unknown(c.column, c.j_hi + 1)));
  }
}

INSTANTIATE_TEST_SUITE_P(Rotors, LinearizationFd, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "OwnRotors" : "CaseRotors"; });

TEST(Linearization, OverlappingRotorsFollowTheOverwriteRule) {
  // Two turbines sharing forcing cells: the later one's forcing replaces the earlier one's
  // (spec §1.5), in b and therefore in ∂b/∂X and B.
  auto p = small_case();
  p.turbines = {{400, 455}, {500, 600}};  // rows 4..7 and 6..8, columns 5 and 6: shared v cells
  model::WindFarmModel m(p, klu());
  ASSERT_EQ(m.rotors()[0].column + 1, m.rotors()[1].column);
  model::Linearization lin(m);
  Residuals res(m);
  auto s = m.initial_state();
  const TurbineCommands q{{2.0, 1.5}, {0.3, -0.2}};
  for (int k = 0; k < 60; ++k) m.step(s, q);
  const Eigen::VectorXd x = s.x;
  const auto at = m.state_from_vector(x);
  const Eigen::MatrixXd b = lin.assemble_input_matrix(at, q);
  for (int j = 0; j < 4; ++j) {
    const Eigen::VectorXd dq = Eigen::VectorXd::Unit(4, j);
    EXPECT_LT(rel_error(fd_q([&](const TurbineCommands& c) { return res.b(x, c); }, q, dq), b * dq), kTol);
  }
  const auto& db = lin.assemble_rhs_jacobian(at, q);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd d(x.size());
    for (auto& e : d) e = normal(rng);
    EXPECT_LT(rel_error(fd_x([&](const Eigen::VectorXd& xx) { return res.b(xx, q); }, x, d), db * d), kTol);
  }
}
