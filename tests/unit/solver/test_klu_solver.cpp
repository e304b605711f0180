// KluSolver: single, blocked (several right-hand sides) and transposed solves agree with a
// dense LU of the same unsymmetric matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "wflab/solver/klu_solver.hpp"

using namespace wflab;

namespace {
// Unsymmetric, diagonally dominant, 5-point-like pattern with a few long-range entries.
solver::SparseMatrix test_matrix(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 6.0 + uni(rng));
    for (int off : {1, -1, 7, -7, 13})
      if (i + off >= 0 && i + off < n) t.emplace_back(i, i + off, uni(rng));
  }
  solver::SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}
}  // namespace

TEST(KluSolver, BlockedAndTransposedSolvesMatchDenseLu) {
  const int n = 60;
  const auto a = test_matrix(n);
  const Eigen::MatrixXd dense(a);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 18);
  solver::KluSolver klu;
  klu.analyze(a, {});
  klu.factorize(a);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dense);
  const Eigen::MatrixXd expected = lu.solve(b);

  Eigen::MatrixXd x = b;
  klu.solve_in_place(x);
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-12);

  Eigen::VectorXd xi(n);
  klu.solve(b.col(3), xi);
  EXPECT_LT((xi - expected.col(3)).cwiseAbs().maxCoeff(), 1e-12);

  Eigen::VectorXd xt(n);
  klu.solve_transposed(b.col(0), xt);
  EXPECT_LT((dense.transpose() * xt - b.col(0)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(KluSolver, BlockedSolveRejectsTheWrongNumberOfRows) {
  const auto a = test_matrix(20);
  solver::KluSolver klu;
  klu.analyze(a, {});
  klu.factorize(a);
  Eigen::MatrixXd b = Eigen::MatrixXd::Ones(19, 2);
  try {
    klu.solve_in_place(b);
    FAIL() << "no exception";
  } catch (const solver::LinearSolverFailure& e) {
    EXPECT_NE(std::string(e.what()).find("wrong number of rows"), std::string::npos);
  }
}

TEST(KluSolver, UmfpackOrderingWithoutScalingSolvesTheSameSystems) {
  const int n = 60;
  const auto a = test_matrix(n);
  const Eigen::MatrixXd dense(a);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dense);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 5);
  solver::KluOptions o;
  o.ordering = solver::KluOptions::Ordering::umfpack;
  o.scaling = solver::KluOptions::Scaling::none;
  solver::KluSolver klu(o);
  klu.analyze(a, {});
  // A second matrix with the same pattern is refactored with the reference's pivots.
  solver::SparseMatrix a2 = a;
  for (int k = 0; k < a2.nonZeros(); ++k) a2.valuePtr()[k] *= 1.0 + 0.01 * std::sin(k);
  klu.factorize(a2);
  Eigen::MatrixXd x = b;
  klu.solve_in_place(x);
  const Eigen::MatrixXd dense2(a2);
  EXPECT_LT((dense2 * x - b).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd xt(n);
  klu.solve_transposed(b.col(1), xt);
  EXPECT_LT((dense2.transpose() * xt - b.col(1)).cwiseAbs().maxCoeff(), 1e-12);
  klu.factorize(a);
  x = b;
  klu.solve_in_place(x);
  EXPECT_LT((x - lu.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
}
