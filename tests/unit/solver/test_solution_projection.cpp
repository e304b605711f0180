// The initial guess from earlier solutions (solver/solution_projection.hpp) against facts that do
// not come from it: its residual is the least-squares optimum over the affine space the header
// names (computed here densely by Householder QR), hence at most the residuals of X_0 and of the
// quadratic extrapolation; a solution that lies in that space (the cubic extrapolation of a
// cubic sequence) is found to rounding; X_0 is returned bit for bit when it meets the tolerance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "wflab/solver/solution_projection.hpp"

using namespace wflab;
using solver::SparseMatrix;

namespace {
using Rows = solver::SolutionProjection::RowMatrix;

// A nonsymmetric sparse n x n matrix: a convection-diffusion-like band plus a few far entries.
SparseMatrix test_matrix(int n) {
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 + 0.01 * i);
    if (i > 0) t.emplace_back(i, i - 1, -1.7);
    if (i + 1 < n) t.emplace_back(i, i + 1, -0.6);
    if (i + 9 < n) t.emplace_back(i, i + 9, 0.3 * std::sin(i));
    if (i >= 13) t.emplace_back(i, i - 13, -0.4);
  }
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

Eigen::VectorXd wave(int n, double f, double phase) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = std::cos(f * i + phase);
  return v;
}

double residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return (b - a * x).norm() / b.norm();
}
}  // namespace

TEST(SolutionProjection, GivesTheLeastSquaresOptimumOverTheAffineSpace) {
  const int n = 300;
  const SparseMatrix a = test_matrix(n);
  for (const int q : {4, 5, 8}) {
    // Solutions of a moving system: smooth in the step index j with a non-polynomial part.
    std::vector<Eigen::VectorXd> xs;
    for (int j = 0; j < q; ++j)
      xs.push_back(wave(n, 0.05, 0.0) + 0.1 * j * wave(n, 0.2, 1.0) + 0.02 * std::exp(-0.7 * j) * wave(n, 0.9, 2.0));
    std::vector<const Eigen::VectorXd*> ptr;
    for (const auto& x : xs) ptr.push_back(&x);
    const Eigen::VectorXd b = a * (xs[0] - 0.1 * wave(n, 0.2, 1.0) + 0.001 * wave(n, 1.3, 0.5));
    solver::SolutionProjection proj;
    Eigen::VectorXd x0;
    EXPECT_FALSE(proj.guess(Rows(a), b, ptr, 1e-13, x0));
    // The dense least-squares problem: x = x_e + D c, D = [X_0 − X_1, …].
    const Eigen::VectorXd xe = 3.0 * (xs[0] - xs[1]) + xs[2];
    Eigen::MatrixXd d(n, q - 1);
    for (int j = 1; j < q; ++j) d.col(j - 1) = xs[static_cast<std::size_t>(j - 1)] - xs[static_cast<std::size_t>(j)];
    const Eigen::MatrixXd ad = Eigen::MatrixXd(a) * d;
    const Eigen::VectorXd c = ad.householderQr().solve(b - a * xe);
    const double best = residual(a, b, xe + d * c);
    EXPECT_NEAR(residual(a, b, x0), best, 1e-6 * best) << "q = " << q;
    EXPECT_LT(residual(a, b, x0), residual(a, b, xe)) << "q = " << q;
    EXPECT_LT(residual(a, b, x0), residual(a, b, xs[0])) << "q = " << q;
    EXPECT_LT(residual(a, b, x0), residual(a, b, 2.0 * xs[0] - xs[1])) << "q = " << q;
  }
}

TEST(SolutionProjection, FindsASolutionThatLiesInTheSpace) {
  // X_j = P(j) for a cubic P: the cubic extrapolation P(−1) = 4 X_0 − 6 X_1 + 4 X_2 − X_3 is in
  // the space of q = 4 solutions; with b = A P(−1) the guess is the solution.
  const int n = 300;
  const SparseMatrix a = test_matrix(n);
  const Eigen::VectorXd p0 = wave(n, 0.05, 0.0), p1 = wave(n, 0.2, 1.0), p2 = wave(n, 0.7, 2.0), p3 = wave(n, 1.1, 0.3);
  std::vector<Eigen::VectorXd> xs;
  for (int j = 0; j < 4; ++j) {
    const double s = j;
    xs.push_back(p0 + 0.1 * s * p1 + 0.01 * s * s * p2 + 0.003 * s * s * s * p3);
  }
  const Eigen::VectorXd exact = p0 - 0.1 * p1 + 0.01 * p2 - 0.003 * p3;
  const Eigen::VectorXd b = a * exact;
  const std::array<const Eigen::VectorXd*, 4> ptr{&xs[0], &xs[1], &xs[2], &xs[3]};
  solver::SolutionProjection proj;
  Eigen::VectorXd x0;
  proj.guess(Rows(a), b, ptr, 1e-15, x0);
  EXPECT_LT(residual(a, b, x0), 1e-12);
  EXPECT_LT((x0 - exact).norm() / exact.norm(), 1e-11);
  // The quadratic extrapolation alone misses it by the cubic term.
  EXPECT_GT(residual(a, b, 3.0 * (xs[0] - xs[1]) + xs[2]), 1e-4);
}

TEST(SolutionProjection, KeepsX0WhereItMeetsTheTolerance) {
  const int n = 300;
  const SparseMatrix a = test_matrix(n);
  std::vector<Eigen::VectorXd> xs;
  for (int j = 0; j < 5; ++j) xs.push_back(wave(n, 0.05, 0.0) + 1e-3 * j * wave(n, 0.3, 0.0));
  const std::array<const Eigen::VectorXd*, 5> ptr{&xs[0], &xs[1], &xs[2], &xs[3], &xs[4]};
  Eigen::VectorXd b = a * xs[0];
  b[7] *= 1.0 + 1e-15;  // X_0's residual ~1e-16 relative: within 1e-13
  solver::SolutionProjection proj;
  Eigen::VectorXd x0;
  EXPECT_TRUE(proj.guess(Rows(a), b, ptr, 1e-13, x0));
  EXPECT_EQ(std::memcmp(x0.data(), xs[0].data(), sizeof(double) * n), 0);
  // A tolerance X_0 does not meet: the guess is the projection, not X_0.
  b[7] += 1e-6;
  EXPECT_FALSE(proj.guess(Rows(a), b, ptr, 1e-13, x0));
  EXPECT_LT(residual(a, b, x0), residual(a, b, xs[0]));
}
