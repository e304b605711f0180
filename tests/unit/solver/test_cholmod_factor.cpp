// CHOLMOD's Cholesky factor (solver/cholmod_factor.hpp) against facts that do not come from it:
// it solves a symmetric positive definite system up to the single-precision rounding of the
// factor's values (residual ~1e-7 relative; two steps of iterative refinement with the true
// residual then reach 1e-13, which only a factor of A itself does), keeps solving after a
// refactorization with new values, and reports a matrix that is not positive definite.
#include <gtest/gtest.h>

#include <vector>

#include "wflab/solver/cholmod_factor.hpp"

using wflab::solver::CholmodFactor;
using wflab::solver::SparseMatrix;

namespace {
SparseMatrix laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double, int>> t;
  auto id = [&](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + shift + 0.01 * i);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
      if (i + 1 < n) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      if (j + 1 < n) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
    }
  SparseMatrix a(n * n, n * n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}
}  // namespace

TEST(CholmodFactor, SolvesAndRefactorsAndAliasesItsArguments) {
  for (int n : {5, 60}) {
    CholmodFactor chol;
    SparseMatrix a = laplacian(n, 0.0);
    chol.analyze(a);
    ASSERT_TRUE(chol.factorize(a));
    EXPECT_GE(chol.factor_nonzeros(), a.nonZeros() / 2);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n * n, -1.0, 3.0).array().sin();
    const auto refined = [&](const SparseMatrix& m, Eigen::VectorXd x) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd r = b - m * x;
        Eigen::VectorXd d(r.size());
        chol.solve(r.data(), d.data());
        x += d;
      }
      return x;
    };
    Eigen::VectorXd x(n * n);
    chol.solve(b.data(), x.data());
    EXPECT_LT((a * x - b).norm(), 1e-5 * b.norm()) << n;
    EXPECT_LT((a * refined(a, x) - b).norm(), 1e-13 * b.norm()) << n;
    const SparseMatrix a2 = laplacian(n, 0.7);  // same pattern, new values
    ASSERT_TRUE(chol.factorize(a2));
    Eigen::VectorXd y = b;
    chol.solve(y.data(), y.data());
    EXPECT_LT((a2 * y - b).norm(), 1e-5 * b.norm()) << n;
    EXPECT_LT((a2 * refined(a2, y) - b).norm(), 1e-13 * b.norm()) << n;
  }
}

TEST(CholmodFactor, ReportsAMatrixThatIsNotPositiveDefinite) {
  CholmodFactor chol;
  const SparseMatrix a = laplacian(20, 0.0);
  chol.analyze(a);
  EXPECT_FALSE(chol.factorize(laplacian(20, -6.0)));  // diagonal 4 − 6 < 0
  EXPECT_TRUE(chol.factorize(a));
}
