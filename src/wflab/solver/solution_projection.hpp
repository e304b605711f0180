#pragma once
/// @file The initial guess of an iterative solve from the solutions of the systems before it: the
/// combination of the last q solutions with the smallest residual in the current system (a
/// projection for successive right-hand sides, P. F. Fischer, Comput. Methods Appl. Mech. Engrg.
/// 163 (1998) 193–204, here with the current matrix instead of a fixed one: the q images are
/// recomputed, in one pass over the matrix by rows, for every system).
///
/// With X_0 … X_{q−1} the earlier solutions, newest first, the guess is
///
///   x0 = x_e + Σ_j c_j (X_{j−1} − X_j),  j = 1 … q−1,   x_e = 3 (X_0 − X_1) + X_2,
///
/// with c minimising ‖b − A x0‖ (normal equations of the q−1 columns A (X_{j−1} − X_j),
/// scaled to a unit diagonal and solved by an eigendecomposition that drops directions below
/// 1e-14 of the largest: the columns are nearly parallel in a smooth transient). The affine
/// space holds x_e (the quadratic extrapolation in time), X_0 and the linear extrapolation, so
/// the guess's residual is at most theirs (to rounding). If X_0 already meets the tolerance
/// (‖b − A X_0‖ <= tol ‖b‖, computed from the same images), the guess is X_0 itself: a steady
/// state stays bit-for-bit stationary. The arithmetic is sequential in a fixed order: the guess
/// depends only on A, b and the solutions, bit for bit on every run and thread count.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace wflab::solver {

class SolutionProjection {
 public:
  using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  /// The largest q guess() takes.
  static constexpr int kMaxSolutions = 8;
  /// x0 = the guess above from `solutions` (q = solutions.size(), 4 <= q <= kMaxSolutions, each
  /// of b's size). Returns true if it is X_0 (X_0 met tol).
  bool guess(const RowMatrix& a, const Eigen::VectorXd& b,
             std::span<const Eigen::VectorXd* const> solutions, double tol, Eigen::VectorXd& x0);

 private:
  template <int Q>
  bool guess_q(const RowMatrix& a, const Eigen::VectorXd& b,
               std::span<const Eigen::VectorXd* const> solutions, double tol, Eigen::VectorXd& x0);
  std::vector<double> p_;  // the q vectors p_j, interleaved by rows (n x q, row-major)
};

}  // namespace wflab::solver
