#include "wflab/solver/solution_projection.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "wflab/core/assert.hpp"

namespace wflab::solver {

bool SolutionProjection::guess(const RowMatrix& a, const Eigen::VectorXd& b,
                               std::span<const Eigen::VectorXd* const> solutions, double tol,
                               Eigen::VectorXd& x0) {
  switch (solutions.size()) {
    case 4: return guess_q<4>(a, b, solutions, tol, x0);
    case 5: return guess_q<5>(a, b, solutions, tol, x0);
    case 6: return guess_q<6>(a, b, solutions, tol, x0);
    case 7: return guess_q<7>(a, b, solutions, tol, x0);
    case 8: return guess_q<8>(a, b, solutions, tol, x0);
    default: WFLAB_DEMAND(false && "SolutionProjection::guess takes 4 to 8 solutions");
  }
  return false;
}

template <int Q>
bool SolutionProjection::guess_q(const RowMatrix& a, const Eigen::VectorXd& b,
                                 std::span<const Eigen::VectorXd* const> solutions, double tol,
                                 Eigen::VectorXd& x0) {
  constexpr int m = Q - 1;  // free coefficients
  const Eigen::Index n = b.size();
  WFLAB_DEMAND(a.rows() == n && a.cols() == n && a.isCompressed());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  const double* xs[Q];
  for (int j = 0; j < Q; ++j) {
    WFLAB_DEMAND(solutions[static_cast<std::size_t>(j)]->size() == n);
    xs[j] = solutions[static_cast<std::size_t>(j)]->data();
  }
  // p_0 = x_e, p_j = X_{j−1} − X_j, interleaved by rows; then the images W = A P row by row
  // (A by rows: a gather, the q sums in registers) with the normal equations accumulated as
  // each row of W is done.
  const auto nq = static_cast<std::size_t>(n) * Q;
  p_.resize(nq);
  double* pp = p_.data();
  for (Eigen::Index c = 0; c < n; ++c) {
    double* pc = pp + static_cast<std::size_t>(c) * Q;
    pc[0] = 3.0 * (xs[0][c] - xs[1][c]) + xs[2][c];
    for (int j = 1; j < Q; ++j) pc[j] = xs[j - 1][c] - xs[j][c];
  }
  // Normal equations of min ‖r_e − W_{1..m} c‖, r_e = b − A x_e; and ‖b − A X_0‖ with
  // A X_0 = W_0 − 2 W_1 + W_2.
  using Mat = Eigen::Matrix<double, m, m>;
  using Vec = Eigen::Matrix<double, m, 1>;
  Mat gram = Mat::Zero();
  Vec rhs = Vec::Zero();
  double bb = 0.0;
  double r0r0 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double wr[Q] = {};
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const double* pc = pp + static_cast<std::size_t>(inner[k]) * Q;
      const double v = val[k];
      for (int j = 0; j < Q; ++j) wr[j] += v * pc[j];
    }
    const double bi = b[i];
    const double re = bi - wr[0];
    const double r0 = re + 2.0 * wr[1] - wr[2];
    bb += bi * bi;
    r0r0 += r0 * r0;
    const Eigen::Map<const Vec> wv(wr + 1);
    rhs += wv * re;
    gram.noalias() += wv * wv.transpose();
  }
  if (r0r0 <= tol * tol * bb) {
    x0 = *solutions[0];
    return true;
  }
  Vec c = Vec::Zero();
  Vec scale;
  for (int j = 0; j < m; ++j) scale[j] = gram(j, j) > 0.0 ? 1.0 / std::sqrt(gram(j, j)) : 0.0;
  const Mat scaled = scale.asDiagonal() * gram * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Mat> eig(scaled);
  if (eig.info() == Eigen::Success) {
    const double largest = eig.eigenvalues().maxCoeff();
    Vec t = eig.eigenvectors().transpose() * scale.cwiseProduct(rhs);
    for (int j = 0; j < m; ++j)
      t[j] = largest > 0.0 && eig.eigenvalues()[j] > 1e-14 * largest ? t[j] / eig.eigenvalues()[j] : 0.0;
    c = scale.cwiseProduct(eig.eigenvectors() * t);
    if (!c.allFinite()) c.setZero();
  }
  // x0 as a combination of the solutions: x_e = 3 X_0 − 3 X_1 + X_2, p_j = X_{j−1} − X_j.
  double coef[Q] = {};
  coef[0] = 3.0;
  coef[1] = -3.0;
  coef[2] = 1.0;
  for (int j = 1; j < Q; ++j) {
    coef[j - 1] += c[j - 1];
    coef[j] -= c[j - 1];
  }
  x0.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double x = 0.0;
    for (int j = 0; j < Q; ++j) x += coef[j] * xs[j][i];
    x0[i] = x;
  }
  return false;
}

}  // namespace wflab::solver
