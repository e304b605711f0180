// Smoothed-aggregation multigrid (solver/amg.hpp) against facts that do not come from it: as a
// stationary iteration on the 2-D Poisson problem a V-cycle reduces the error by a factor that
// stays bounded under grid refinement (multigrid's defining property; a smoother alone, or a
// broken coarse correction, degrades like 1 − O(h²)); the cycle is a symmetric positive definite
// operator (backward Gauss–Seidel is the adjoint of forward); with a single level it is the exact
// inverse; a matrix that is not positive definite is refused.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "wflab/solver/amg.hpp"

using namespace wflab;
using solver::AmgHierarchy;
using solver::SparseMatrix;

namespace {
// Five-point −∇² on an n x n grid with Dirichlet boundaries, optionally anisotropic
// (−eps ∂xx − ∂yy) and with a smoothly varying coefficient, like S_ref = H D⁻¹ G.
SparseMatrix poisson(int n, double eps = 1.0, bool varying = false) {
  std::vector<Eigen::Triplet<double, int>> t;
  auto id = [&](int i, int j) { return i * n + j; };
  auto coef = [&](double x) { return varying ? 1.0 + 0.8 * std::sin(3.0 * x) : 1.0; };
  // A face between two cells (or a cell and the Dirichlet boundary) couples them symmetrically.
  auto face = [&](int p, int q, double c) {
    t.emplace_back(p, p, c);
    if (q < 0) return;
    t.emplace_back(q, q, c);
    t.emplace_back(p, q, -c);
    t.emplace_back(q, p, -c);
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < n; ++j) {  // faces normal to x at x = i / n
      const double c = eps * coef(static_cast<double>(i) / n) * (1.0 + 0.5 * coef(static_cast<double>(j) / n));
      if (i == 0) face(id(0, j), -1, c);
      else if (i == n) face(id(n - 1, j), -1, c);
      else face(id(i - 1, j), id(i, j), c);
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n; ++j) {  // faces normal to y
      const double c = coef(static_cast<double>(j) / n + 0.3);
      if (j == 0) face(id(i, 0), -1, c);
      else if (j == n) face(id(i, n - 1), -1, c);
      else face(id(i, j - 1), id(i, j), c);
    }
  SparseMatrix a(n * n, n * n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// Average error reduction per cycle of x += M⁻¹(b − A x), over cycles 3..12 (in the A-norm).
double convergence_factor(const SparseMatrix& a, AmgHierarchy& amg) {
  const int n = static_cast<int>(a.rows());
  const Eigen::VectorXd exact = random_vector(n, 7);
  const Eigen::VectorXd b = a * exact;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), z(n);
  auto energy = [&](const Eigen::VectorXd& e) { return std::sqrt(e.dot(a * e)); };
  double e3 = 0.0;
  for (int k = 1; k <= 12; ++k) {
    const Eigen::VectorXd r = b - a * x;
    amg.vcycle(r.data(), z.data());
    x += z;
    if (k == 3) e3 = energy(x - exact);
  }
  return std::pow(energy(x - exact) / e3, 1.0 / 9.0);
}
}  // namespace

TEST(Amg, PoissonConvergenceDoesNotDegradeUnderRefinement) {
  std::vector<double> rho;
  for (int n : {32, 64, 128}) {
    const SparseMatrix a = poisson(n);
    AmgHierarchy amg;
    ASSERT_TRUE(amg.build(a));
    EXPECT_GE(amg.levels(), n == 32 ? 2 : 3) << n;
    EXPECT_LT(amg.operator_complexity(), 2.0) << n;
    rho.push_back(convergence_factor(a, amg));
    std::printf("%d x %d: %d levels, operator complexity %.2f, error factor %.3f per cycle\n", n, n, amg.levels(),
                amg.operator_complexity(), rho.back());
    EXPECT_LT(rho.back(), 0.45) << "n = " << n;
  }
  // Gauss–Seidel alone would slow from about 1 − π²/32² to 1 − π²/128² per sweep (0.990 → 0.9994);
  // the V-cycle's factor may drift only slightly with a 16 times finer grid.
  EXPECT_LT(rho[2], rho[0] + 0.08);
}

TEST(Amg, VaryingAndAnisotropicCoefficientsStillConverge) {
  for (double eps : {1.0, 0.1}) {
    const SparseMatrix a = poisson(96, eps, true);
    AmgHierarchy amg;
    ASSERT_TRUE(amg.build(a));
    EXPECT_LT(convergence_factor(a, amg), 0.6) << "eps = " << eps;
  }
}

TEST(Amg, CycleIsSymmetricPositiveDefinite) {
  const SparseMatrix a = poisson(50, 0.5, true);
  AmgHierarchy amg;
  ASSERT_TRUE(amg.build(a));
  ASSERT_GE(amg.levels(), 3);
  const int n = static_cast<int>(a.rows());
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd r = random_vector(n, seed), s = random_vector(n, seed + 10);
    Eigen::VectorXd mr(n), ms(n);
    amg.vcycle(r.data(), mr.data());
    amg.vcycle(s.data(), ms.data());
    EXPECT_NEAR(mr.dot(s), r.dot(ms), 1e-12 * mr.norm() * s.norm());
    EXPECT_GT(mr.dot(r), 0.0);
  }
}

TEST(Amg, SingleLevelIsTheExactInverse) {
  const SparseMatrix a = poisson(12, 1.0, true);  // 144 unknowns ≤ coarse_size
  AmgHierarchy amg;
  ASSERT_TRUE(amg.build(a));
  EXPECT_EQ(amg.levels(), 1);
  const Eigen::VectorXd b = random_vector(144, 3);
  Eigen::VectorXd x(144);
  amg.vcycle(b.data(), x.data());
  EXPECT_LT((a * x - b).norm(), 1e-12 * b.norm());
}

TEST(Amg, RefusesAMatrixThatIsNotPositiveDefinite) {
  SparseMatrix a = poisson(40);
  a.coeffRef(100, 100) = -1.0;  // a negative diagonal
  AmgHierarchy amg;
  EXPECT_FALSE(amg.build(a));
  SparseMatrix small = poisson(10);  // one level: the Cholesky factor sees it
  small = -small;
  EXPECT_FALSE(amg.build(small));
}
