// ILU(0) (solver/ilu0.hpp) against facts that do not come from it: with no fill (a tridiagonal
// matrix) it is the exact LU; on a 2-D five-point operator L U equals A on A's pattern (its
// defining property, checked through the dense inverse of the solve); the transposed solve is
// the adjoint of the solve; a zero pivot is reported.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <vector>

#include "wflab/solver/ilu0.hpp"

using namespace wflab;
using solver::SparseMatrix;

namespace {
// A bordered matrix [[A, B], [C, 0]] whose leading block A (n x n) is what ILU(0) sees.
SparseMatrix bordered(const std::vector<Eigen::Triplet<double, int>>& a_entries, int n, int extra) {
  std::vector<Eigen::Triplet<double, int>> t = a_entries;
  for (int k = 0; k < extra; ++k) {
    t.emplace_back(k % n, n + k, 1.5);
    t.emplace_back(n + k, (3 * k) % n, -0.5);
  }
  SparseMatrix m(n + extra, n + extra);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

// Upwind convection-diffusion on an nx x ny grid (row-major numbering, flow in +x): a
// non-symmetric M-matrix with the five-point pattern of the momentum blocks.
std::vector<Eigen::Triplet<double, int>> convection_diffusion(int nx, int ny) {
  std::vector<Eigen::Triplet<double, int>> t;
  auto id = [&](int i, int j) { return i * ny + j; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double west = 1.0 + 3.0 + 0.1 * j, east = 1.0, south = 0.7 + 0.05 * i, north = 0.9;
      t.emplace_back(id(i, j), id(i, j), west + east + south + north + 0.3);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -west);
      if (i + 1 < nx) t.emplace_back(id(i, j), id(i + 1, j), -east);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -south);
      if (j + 1 < ny) t.emplace_back(id(i, j), id(i, j + 1), -north);
    }
  return t;
}

Eigen::VectorXd test_vector(int n, double phase) {
  return (Eigen::VectorXd::LinSpaced(n, 0.0, 5.0).array() + phase).sin() + 0.3;
}
}  // namespace

TEST(Ilu0, WithoutFillItIsTheExactLu) {
  const int n = 40;
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 + 0.1 * i);
    if (i > 0) t.emplace_back(i, i - 1, -1.0 - 0.02 * i);
    if (i + 1 < n) t.emplace_back(i, i + 1, -0.5);
  }
  const SparseMatrix m = bordered(t, n, 5);
  const SparseMatrix a = m.topLeftCorner(n, n);
  solver::Ilu0 ilu;
  ilu.analyze(m, n);
  ASSERT_TRUE(ilu.factor(m));
  const Eigen::VectorXd b = test_vector(n, 0.4);
  Eigen::VectorXd x(n);
  ilu.solve(b.data(), x.data());
  EXPECT_LT((a * x - b).norm(), 1e-13 * b.norm());
  ilu.solve_transposed(b.data(), x.data());
  EXPECT_LT((a.transpose() * x - b).norm(), 1e-13 * b.norm());
}

TEST(Ilu0, ProductOfTheFactorsEqualsTheMatrixOnItsPattern) {
  const int nx = 7, ny = 5, n = nx * ny;
  const SparseMatrix m = bordered(convection_diffusion(nx, ny), n, 4);
  const Eigen::MatrixXd a = Eigen::MatrixXd(SparseMatrix(m.topLeftCorner(n, n)));
  solver::Ilu0 ilu;
  ilu.analyze(m, n);
  ASSERT_TRUE(ilu.factor(m));
  Eigen::MatrixXd inv(n, n);  // M⁻¹ column by column, then M = (M⁻¹)⁻¹
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j);
    ilu.solve(e.data(), inv.col(j).data());
  }
  const Eigen::MatrixXd lu = inv.inverse();
  double on_pattern = 0.0, off_pattern = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (a(i, j) != 0.0)
        on_pattern = std::max(on_pattern, std::abs(lu(i, j) - a(i, j)));
      else
        off_pattern = std::max(off_pattern, std::abs(lu(i, j)));
    }
  EXPECT_LT(on_pattern, 1e-11 * a.cwiseAbs().maxCoeff());
  EXPECT_GT(off_pattern, 1e-3);  // the dropped fill: ILU(0) is not the exact LU here
  // Products with the block's own values.
  const Eigen::VectorXd x = test_vector(n, 1.1);
  Eigen::VectorXd y(n);
  ilu.multiply(x.data(), y.data());
  EXPECT_LT((y - a * x).norm(), 1e-14 * (a * x).norm());
  ilu.multiply_transposed(x.data(), y.data());
  EXPECT_LT((y - a.transpose() * x).norm(), 1e-14 * (a.transpose() * x).norm());
}

TEST(Ilu0, TransposedSolveIsTheAdjointOfTheSolve) {
  const int nx = 9, ny = 6, n = nx * ny;
  const SparseMatrix m = bordered(convection_diffusion(nx, ny), n, 3);
  solver::Ilu0 ilu;
  ilu.analyze(m, n);
  ASSERT_TRUE(ilu.factor(m));
  const Eigen::VectorXd r = test_vector(n, 0.2), s = test_vector(n, 2.3);
  Eigen::VectorXd mr(n), mts(n);
  ilu.solve(r.data(), mr.data());
  ilu.solve_transposed(s.data(), mts.data());
  EXPECT_NEAR(mr.dot(s), r.dot(mts), 1e-13 * std::abs(mr.dot(s)));
  Eigen::VectorXd in_place = r;  // x may alias b
  ilu.solve(in_place.data(), in_place.data());
  EXPECT_EQ((in_place - mr).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Ilu0, AZeroPivotIsReported) {
  const int n = 3;
  // Row 1's pivot becomes 2 − (1·2)/1 = 0 after eliminating row 0.
  const std::vector<Eigen::Triplet<double, int>> t{{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.0}, {1, 1, 2.0},
                                                   {1, 2, 1.0}, {2, 1, 1.0}, {2, 2, 3.0}};
  const SparseMatrix m = bordered(t, n, 1);
  solver::Ilu0 ilu;
  ilu.analyze(m, n);
  EXPECT_FALSE(ilu.factor(m));
}

TEST(Ilu0, ARowWithoutADiagonalIsRefused) {
  const std::vector<Eigen::Triplet<double, int>> t{{0, 0, 1.0}, {1, 0, 1.0}, {0, 1, 1.0}};
  const SparseMatrix m = bordered(t, 2, 1);
  solver::Ilu0 ilu;
  EXPECT_THROW(ilu.analyze(m, 2), solver::LinearSolverFailure);
}

// F = blkdiag(A_u, A_v): the solves interleave the two uncoupled blocks (two dependency chains at
// once). Each block's answer must be the same, bit for bit, as that of an ILU(0) of the block
// alone, whichever block is larger; and the transposed solve stays the adjoint.
TEST(Ilu0, UncoupledBlocksAreSolvedAsIfAlone) {
  for (const bool larger_first : {true, false}) {
    const int n1 = larger_first ? 35 : 24, n2 = larger_first ? 24 : 35, n = n1 + n2;
    auto t = larger_first ? convection_diffusion(7, 5) : convection_diffusion(6, 4);
    for (const auto& e : larger_first ? convection_diffusion(6, 4) : convection_diffusion(7, 5))
      t.emplace_back(e.row() + n1, e.col() + n1, 0.7 * e.value());
    const SparseMatrix m = bordered(t, n, 4);
    solver::Ilu0 ilu;
    ilu.analyze(m, n);
    EXPECT_EQ(ilu.split(), n1);
    ASSERT_TRUE(ilu.factor(m));
    const Eigen::VectorXd b = test_vector(n, 0.9);
    Eigen::VectorXd x(n), xt(n);
    ilu.solve(b.data(), x.data());
    ilu.solve_transposed(b.data(), xt.data());
    for (int block = 0; block < 2; ++block) {
      const int off = block == 0 ? 0 : n1, size = block == 0 ? n1 : n2;
      const SparseMatrix alone = bordered({}, size, 0) + SparseMatrix(m.block(off, off, size, size));
      solver::Ilu0 single;
      single.analyze(alone, size);
      EXPECT_EQ(single.split(), 0);
      ASSERT_TRUE(single.factor(alone));
      Eigen::VectorXd y(size), yt(size);
      const Eigen::VectorXd bb = b.segment(off, size);
      single.solve(bb.data(), y.data());
      single.solve_transposed(bb.data(), yt.data());
      EXPECT_EQ((x.segment(off, size) - y).cwiseAbs().maxCoeff(), 0.0) << block << larger_first;
      EXPECT_EQ((xt.segment(off, size) - yt).cwiseAbs().maxCoeff(), 0.0) << block << larger_first;
    }
    const Eigen::VectorXd s = test_vector(n, 2.0);
    Eigen::VectorXd mts(n);
    ilu.solve_transposed(s.data(), mts.data());
    EXPECT_NEAR(x.dot(s), b.dot(mts), 1e-13 * std::abs(x.dot(s)));
  }
}
