// CHOLMOD's Cholesky factor (solver/cholmod_factor.hpp) against facts that do not come from it:
// it solves a symmetric positive definite system up to the single-precision rounding of the
// factor's values, keeps solving after a refactorization with new values, and reports a matrix
// that is not positive definite. What tells a factor of A (rounded to float) from a merely good
// preconditioner is the contraction: one solve leaves a relative residual of float rounding
// (measured 8e-8 and 2.3e-7 for n = 5, 60; bound 2e-6, about 30 float epsilons), and ONE step of
// iterative refinement with the true residual multiplies it by that again, to 1e-13 (measured
// 2.5e-15, 4.7e-15). A preconditioner that leaves 1e-5 needs three steps to get there.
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
    const auto refined = [&](const SparseMatrix& m, Eigen::VectorXd x) {  // one step
      for (int k = 0; k < 1; ++k) {
        const Eigen::VectorXd r = b - m * x;
        Eigen::VectorXd d(r.size());
        chol.solve(r.data(), d.data());
        x += d;
      }
      return x;
    };
    Eigen::VectorXd x(n * n);
    chol.solve(b.data(), x.data());
    EXPECT_LT((a * x - b).norm(), 2e-6 * b.norm()) << n;
    EXPECT_LT((a * refined(a, x) - b).norm(), 1e-13 * b.norm()) << n;
    const SparseMatrix a2 = laplacian(n, 0.7);  // same pattern, new values
    ASSERT_TRUE(chol.factorize(a2));
    Eigen::VectorXd y = b;
    chol.solve(y.data(), y.data());
    EXPECT_LT((a2 * y - b).norm(), 2e-6 * b.norm()) << n;
    EXPECT_LT((a2 * refined(a2, y) - b).norm(), 1e-13 * b.norm()) << n;
  }
}

TEST(CholmodFactor, TheBoundsAboveRefuseAGoodPreconditioner) {
  // The factor of a nearby matrix (the diagonal 1e-6 larger) is a very good preconditioner of A,
  // not its factor: it fails both bounds of SolvesAndRefactorsAndAliasesItsArguments (measured:
  // one solve 4.1e-6, one refinement step 3.2e-11), while it passed the earlier ones (one solve
  // below 1e-5, three refinement steps below 1e-13: 1.4e-15). With the diagonal 1e-7 larger
  // the refinement step still fails (3.7e-13).
  const int n = 60;
  const SparseMatrix a = laplacian(n, 0.0);
  CholmodFactor chol;
  chol.analyze(a);
  ASSERT_TRUE(chol.factorize(laplacian(n, 1e-6)));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n * n, -1.0, 3.0).array().sin();
  Eigen::VectorXd x(n * n), d(n * n);
  chol.solve(b.data(), x.data());
  EXPECT_GT((a * x - b).norm(), 2e-6 * b.norm());
  const Eigen::VectorXd r = b - a * x;
  chol.solve(r.data(), d.data());
  EXPECT_GT((a * (x + d) - b).norm(), 1e-13 * b.norm());
}

TEST(CholmodFactor, ReportsAMatrixThatIsNotPositiveDefinite) {
  CholmodFactor chol;
  const SparseMatrix a = laplacian(20, 0.0);
  chol.analyze(a);
  EXPECT_FALSE(chol.factorize(laplacian(20, -6.0)));  // diagonal 4 − 6 < 0
  EXPECT_TRUE(chol.factorize(a));
}
