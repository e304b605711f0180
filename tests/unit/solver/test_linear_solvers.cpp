// Every backend solves E x = b and Eᵀ x = b for a developed-flow matrix of the paper case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../../support/paper_case.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/eigen_sparse_lu.hpp"
#include "wflab/solver/gmres_block_solver.hpp"
#include "wflab/solver/klu_solver.hpp"

using namespace wflab;

namespace {
struct System {
  model::ModelParams params = test_support::paper_params();
  model::WindFarmModel model{params, test_support::solver_options(solver::LinearSolverKind::klu)};
  model::Discretization disc{model.grid(), params, model.rotors()};
  Eigen::VectorXd b, bt;  // b = E x_true, bt = Eᵀ y_true with O(1) x_true, y_true
  System() {
    auto s = model.initial_state();
    const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.1);
    for (int k = 0; k < 150; ++k) model.step(s, cmd);  // wakes forming: a non-trivial matrix
    disc.assemble(s.u, s.v, s.u, s.v, true, cmd);
    const Eigen::VectorXd truth = Eigen::VectorXd::LinSpaced(disc.matrix().rows(), -1.0, 2.0).array().sin() + 1.5;
    b = disc.matrix() * truth;
    bt = disc.matrix().transpose() * truth;
  }
};
}  // namespace

TEST(LinearSolvers, AllBackendsSolveTheSystemAndItsTranspose) {
  System sys;
  const auto& a = sys.disc.matrix();
  solver::KluSolver klu;
  solver::EigenSparseLuSolver lu;
  solver::GmresBlockSolver gmres(test_support::solver_options(solver::LinearSolverKind::gmres));
  auto simple_options = test_support::solver_options(solver::LinearSolverKind::gmres);
  simple_options.krylov_preconditioner = solver::KrylovPreconditioner::simple;
  solver::GmresBlockSolver gmres_simple(simple_options);
  auto amg_options = test_support::solver_options(solver::LinearSolverKind::gmres);
  amg_options.schur_solver = solver::SchurSolver::amg;
  solver::GmresBlockSolver gmres_amg(amg_options);
  simple_options.schur_solver = solver::SchurSolver::amg;
  solver::GmresBlockSolver gmres_simple_amg(simple_options);
  for (solver::LinearSolver* s :
       std::initializer_list<solver::LinearSolver*>{&klu, &lu, &gmres, &gmres_simple, &gmres_amg, &gmres_simple_amg}) {
    s->analyze(a, sys.disc.blocks());
    s->factorize(a);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
    s->solve(sys.b, x);
    EXPECT_LT((a * x - sys.b).norm(), 1e-11 * sys.b.norm()) << s->name();
    Eigen::VectorXd y = Eigen::VectorXd::Zero(a.rows());
    s->solve_transposed(sys.bt, y);
    EXPECT_LT((a.transpose() * y - sys.bt).norm(), 1e-11 * sys.bt.norm()) << s->name() << " transposed";
    EXPECT_FALSE(s->last_stats().fell_back) << s->name();
  }
  EXPECT_GT(gmres.last_stats().iterations, 0);
  EXPECT_GT(gmres_simple.last_stats().iterations, 0);
  EXPECT_GT(gmres_amg.last_stats().iterations, 0);
}

namespace {
solver::SolverOptions gmres_with(solver::KrylovPreconditioner kind,
                                 solver::SchurSolver schur = solver::SchurSolver::cholesky) {
  auto o = test_support::solver_options(solver::LinearSolverKind::gmres);
  o.krylov_preconditioner = kind;
  o.schur_solver = schur;
  return o;
}
}  // namespace

// The transposed preconditioner (used by the transposed solves of SFO's adjoint and AMPC) is
// P⁻ᵀ: <P⁻¹ r, s> = <r, P⁻ᵀ s>. A wrong transpose would still converge, only more slowly, so
// only this identity catches it.
TEST(LinearSolvers, GmresTransposedPreconditionerIsTheAdjointOfThePreconditioner) {
  System sys;
  const auto& a = sys.disc.matrix();
  for (const auto schur : {solver::SchurSolver::cholesky, solver::SchurSolver::amg})
  for (const auto kind : {solver::KrylovPreconditioner::lsc_ilu0, solver::KrylovPreconditioner::simple}) {
    solver::GmresBlockSolver gmres(gmres_with(kind, schur));
    gmres.analyze(a, sys.disc.blocks());
    gmres.factorize(a);
    gmres.build_preconditioner();
    ASSERT_TRUE(gmres.preconditioner_ready());
    const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(a.rows(), 0.0, 9.0).array().sin();
    const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(a.rows(), 1.0, 4.0).array().cos();
    Eigen::VectorXd pr(a.rows()), pts(a.rows());
    gmres.apply_preconditioner(r, pr);
    gmres.apply_transposed_preconditioner(s, pts);
    EXPECT_NEAR(pr.dot(s), r.dot(pts), 1e-12 * pr.norm() * s.norm()) << to_string(kind) << ' ' << to_string(schur);
  }
}

// schur_solver: amg replaces S_ref's exact solve by two V-cycles. As a stationary iteration on the
// paper case's S_ref that solve must reduce the error by a large factor each time (measured 0.13;
// one cycle 0.36); Gauss–Seidel alone would need hundreds of sweeps for as much.
TEST(LinearSolvers, GmresAmgCycleConvergesOnTheReferenceSchurComplement) {
  System sys;
  solver::GmresBlockSolver gmres(gmres_with(solver::KrylovPreconditioner::lsc_ilu0, solver::SchurSolver::amg));
  gmres.analyze(sys.disc.matrix(), sys.disc.blocks());
  EXPECT_EQ(gmres.schur_factor_nonzeros(), 0);
  EXPECT_GE(gmres.schur_multigrid().levels(), 2);
  const auto& s = gmres.schur_matrix();
  const Eigen::VectorXd truth = Eigen::VectorXd::LinSpaced(s.rows(), 0.0, 7.0).array().cos() + 0.2;
  const Eigen::VectorXd b = s * truth;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.rows()), z(s.rows());
  double after_two = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const Eigen::VectorXd r = b - s * x;
    gmres.schur_solve(r, z);
    x += z;
    if (k == 2) after_two = (x - truth).norm();
  }
  const double factor = std::pow((x - truth).norm() / after_two, 1.0 / 8.0);
  std::printf("AMG on S_ref: %d levels, operator complexity %.2f, error factor %.3f per cycle\n",
              gmres.schur_multigrid().levels(), gmres.schur_multigrid().operator_complexity(), factor);
  EXPECT_LT(factor, 0.25);
}

// The point of lsc_ilu0: on a matrix with forming wakes, from a zero guess, it needs far fewer
// iterations than SIMPLE (measured on this matrix: see the printout), and both meet the tolerance.
TEST(LinearSolvers, GmresLscNeedsFewerIterationsThanSimple) {
  System sys;
  const auto& a = sys.disc.matrix();
  int iterations[2] = {0, 0};
  int i = 0;
  for (const auto kind : {solver::KrylovPreconditioner::lsc_ilu0, solver::KrylovPreconditioner::simple}) {
    solver::GmresBlockSolver gmres(gmres_with(kind));
    gmres.analyze(a, sys.disc.blocks());
    gmres.factorize(a);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
    gmres.solve(sys.b, x);
    EXPECT_FALSE(gmres.last_stats().fell_back);
    EXPECT_LT((a * x - sys.b).norm(), 1e-12 * sys.b.norm());
    iterations[i++] = gmres.last_stats().iterations;
  }
  std::printf("iterations from a zero guess: lsc_ilu0 %d, simple %d\n", iterations[0], iterations[1]);
  EXPECT_LE(2 * iterations[0], iterations[1]);
}

// Not converged within krylov_max_iter: KLU solves the system instead (its analysis happens on
// this first fallback), and the stats say so.
TEST(LinearSolvers, GmresFallsBackToKluWhenItDoesNotConverge) {
  System sys;
  const auto& a = sys.disc.matrix();
  for (const auto kind : {solver::KrylovPreconditioner::lsc_ilu0, solver::KrylovPreconditioner::simple}) {
    auto o = gmres_with(kind);
    o.krylov_max_iter = 1;
    solver::GmresBlockSolver gmres(o);
    gmres.analyze(a, sys.disc.blocks());
    gmres.factorize(a);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
    gmres.solve(sys.b, x);
    EXPECT_TRUE(gmres.last_stats().fell_back) << to_string(kind);
    EXPECT_LT((a * x - sys.b).norm(), 1e-11 * sys.b.norm()) << to_string(kind);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(a.rows());
    gmres.solve_transposed(sys.bt, y);
    EXPECT_TRUE(gmres.last_stats().fell_back) << to_string(kind);
    EXPECT_LT((a.transpose() * y - sys.bt).norm(), 1e-11 * sys.bt.norm()) << to_string(kind);
  }
}

TEST(LinearSolvers, GmresSchurSolveInvertsTheReferenceSchurComplement) {
  System sys;
  solver::GmresBlockSolver gmres(test_support::solver_options(solver::LinearSolverKind::gmres));
  gmres.analyze(sys.disc.matrix(), sys.disc.blocks());
  const auto& s = gmres.schur_matrix();
  const Eigen::VectorXd truth = Eigen::VectorXd::LinSpaced(s.rows(), 0.0, 7.0).array().cos() + 0.2;
  const Eigen::VectorXd b = s * truth;
  Eigen::VectorXd x(s.rows());
  gmres.schur_solve(b, x);
  // The factor's values are single precision: a relative error of order 1e-6 (S_ref's condition
  // number times float rounding), gone after two refinement steps if it is S_ref's factor.
  EXPECT_LT((x - truth).norm(), 1e-4 * truth.norm());
  Eigen::VectorXd refined = x, d(s.rows());
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd r = b - s * refined;
    gmres.schur_solve(r, d);
    refined += d;
  }
  EXPECT_LT((refined - truth).norm(), 1e-10 * truth.norm());
  Eigen::VectorXd in_place = b;  // aliasing input and output is allowed
  gmres.schur_solve(in_place, in_place);
  EXPECT_EQ((in_place - x).cwiseAbs().maxCoeff(), 0.0);
}

// The last iterations of a forward lsc_ilu0 solve use P_final = [[D, G], [0, −S_ref]] (issue 28).
// Its application must invert that block triangle: D z_u + G z_p = r_u to rounding, and
// −S_ref z_p = r_p to the single-precision factor's accuracy.
TEST(LinearSolvers, GmresFinalPreconditionerInvertsTheBlockTriangle) {
  System sys;
  const auto& a = sys.disc.matrix();
  const auto blocks = sys.disc.blocks();
  const int nv = blocks.n_velocity;
  const int np = blocks.n_pressure;
  solver::GmresBlockSolver gmres(gmres_with(solver::KrylovPreconditioner::lsc_ilu0));
  gmres.analyze(a, blocks);
  gmres.factorize(a);
  gmres.build_preconditioner();
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(a.rows(), 0.0, 9.0).array().sin();
  Eigen::VectorXd z(a.rows());
  gmres.apply_final_preconditioner(r, z);
  const Eigen::VectorXd d = a.diagonal().head(nv);
  const solver::SparseMatrix g = a.block(0, nv, nv, np);
  const Eigen::VectorXd du = d.cwiseProduct(z.head(nv));
  const Eigen::VectorXd gp = g * z.tail(np);
  EXPECT_LT((du + gp - r.head(nv)).norm(), 1e-14 * (du.norm() + gp.norm()));  // rounding of the sum
  const Eigen::VectorXd rp = -(gmres.schur_matrix() * z.tail(np));
  EXPECT_LT((rp - r.tail(np)).norm(), 1e-4 * r.tail(np).norm());
}

// With set_final_ratio(100), a guess within 100x of the tolerance is finished with P_final alone
// (no ILU(0) of F), and still to ||r|| <= 1e-13 ||b||; from a zero guess the full preconditioner
// does the bulk. By default no iteration is light.
TEST(LinearSolvers, GmresFinishesANearlyConvergedSolveWithTheLightPreconditioner) {
  System sys;
  const auto& a = sys.disc.matrix();
  {
    solver::GmresBlockSolver plain(gmres_with(solver::KrylovPreconditioner::lsc_ilu0));
    plain.analyze(a, sys.disc.blocks());
    plain.factorize(a);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
    plain.solve(sys.b, x);
    EXPECT_GT(plain.last_stats().iterations, 0);
    EXPECT_EQ(plain.last_light_iterations(), 0);
  }
  solver::GmresBlockSolver gmres(gmres_with(solver::KrylovPreconditioner::lsc_ilu0));
  gmres.set_final_ratio(100.0);
  gmres.analyze(a, sys.disc.blocks());
  gmres.factorize(a);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
  gmres.solve(sys.b, x);
  ASSERT_FALSE(gmres.last_stats().fell_back);
  EXPECT_LT(gmres.last_light_iterations(), gmres.last_stats().iterations);
  EXPECT_LE((a * x - sys.b).norm(), 1e-13 * sys.b.norm());
  // x moved so that its residual is 30 x the target: a smooth perturbation of the solution.
  const Eigen::VectorXd dx = Eigen::VectorXd::LinSpaced(a.rows(), 0.0, 5.0).array().sin();
  const double scale = 30.0 * 1e-13 * sys.b.norm() / (a * dx).norm();
  Eigen::VectorXd near = x + scale * dx;
  ASSERT_GT((a * near - sys.b).norm(), 10.0 * 1e-13 * sys.b.norm());
  gmres.factorize(a);
  gmres.solve(sys.b, near);
  ASSERT_FALSE(gmres.last_stats().fell_back);
  EXPECT_GE(gmres.last_stats().iterations, 1);
  EXPECT_EQ(gmres.last_light_iterations(), gmres.last_stats().iterations);
  EXPECT_FALSE(gmres.preconditioner_ready());  // ILU(0) of F never built
  EXPECT_LE((a * near - sys.b).norm(), 1e-13 * sys.b.norm());
}
