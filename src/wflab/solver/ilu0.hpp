#pragma once
/// @file Incomplete LU factorisation with zero fill, ILU(0), of the leading n x n block of a
/// sparse matrix: M = L U with L unit lower and U upper triangular on the block's own pattern,
/// so (L U)_ij = A_ij for every (i, j) in the pattern (Saad, Iterative Methods for Sparse Linear
/// Systems, 2nd ed., §10.3.2). The pattern and the elimination plan (which products update which
/// entry) are computed once in analyze(); factor() is then one pass over the plan. Used as the
/// velocity-block solve of the GMRES block preconditioner (gmres_block_solver.hpp).
#include <Eigen/SparseCore>
#include <vector>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

class Ilu0 {
 public:
  /// Pattern of the leading n x n block of `a` (compressed by columns), which every later
  /// factor() must share. @throws LinearSolverFailure if a row of the block has no diagonal.
  void analyze(const SparseMatrix& a, int n);
  /// Numeric ILU(0) of the leading block of `a` (same pattern as in analyze()).
  /// @return false on a zero or non-finite pivot (the factors are then unusable).
  [[nodiscard]] bool factor(const SparseMatrix& a);
  /// x = (L U)⁻¹ b; x may alias b.
  void solve(const double* b, double* x) const;
  /// x = (L U)⁻ᵀ b; x may alias b.
  void solve_transposed(const double* b, double* x) const;
  /// y = A x and y = Aᵀ x with the block's values of the last factor() (not the factors).
  void multiply(const double* x, double* y) const;
  void multiply_transposed(const double* x, double* y) const;
  [[nodiscard]] int size() const { return n_; }
  /// Nonzeros of the block (= of L + U).
  [[nodiscard]] long nonzeros() const { return static_cast<long>(inner_.size()); }
  /// Where the block splits into two uncoupled diagonal blocks (0 if it does not); the solves
  /// then interleave the two.
  [[nodiscard]] int split() const { return split_; }

 private:
  using Rows = std::vector<int>;
  int n_ = 0;
  int split_ = 0;
  Rows outer_;            // row starts (CSR) of the block's pattern
  Rows inner_;            // column of each entry, sorted within a row
  Rows diag_;             // entry of the diagonal of each row
  Rows from_;             // entry of `a`'s values feeding each entry
  Rows lower_order_;      // the rows level by level for the factorization and L y = b
  Rows upper_order_;      // the same for U x = y
  std::vector<double> a_;   // the block's values
  std::vector<double> lu_;  // L (strictly lower, unit diagonal implied) and U, in the same pattern
  std::vector<double> inv_diag_;  // 1 / U_ii
  // Elimination plan, row by row (IKJ order): for each strictly lower entry (i, k), multiply it by
  // 1 / U_kk, then subtract l_ik u_kj from every (i, j), j > k, in the pattern.
  struct Pivot {
    int lower;       // entry (i, k)
    int row;         // k
    int first_term;  // its updates: terms_[first_term .. next pivot's first_term)
  };
  struct Term {
    int target;  // entry (i, j)
    int upper;   // entry (k, j)
  };
  std::vector<Pivot> pivots_;  // in row order, then a sentinel whose first_term ends the last
  Rows row_pivots_;            // row i's pivots: pivots_[row_pivots_[i] .. row_pivots_[i + 1])
  std::vector<Term> terms_;
};

}  // namespace wflab::solver
