#pragma once
/// @file Sparse Cholesky factor of a symmetric positive definite matrix, for a preconditioner:
/// SuiteSparse CHOLMOD factors it (simplicial LLᵀ, postordered), with the fill-reducing ordering
/// chosen once in analyze() from AMD and METIS, whichever gives the sparser factor (AMD on the
/// paper grid, METIS on the large ones: 24 % fewer nonzeros at 400 x 200); factorize() is numeric
/// only. The factor is then copied with its values rounded to single precision, and solve() runs
/// its own triangular sweeps in double precision over them: the sweeps are bound by reading the
/// factor, and halving its values made a 400 x 200 plant step 18 % faster. The solve is thus
/// exact for a factor within float rounding of A's (residual ~1e-7 relative): right for a
/// preconditioner, not for a direct solve.
#include <Eigen/Core>
#include <memory>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Ordering and symbolic factor of the symmetric `a` (both triangles stored, the lower used).
  void analyze(const SparseMatrix& a);
  /// Numeric factor of `a` (the pattern of analyze()).
  /// @return false if `a` is not positive definite (the factor is then unusable).
  [[nodiscard]] bool factorize(const SparseMatrix& a);
  /// x = (L̃ L̃ᵀ)⁻¹ b with L̃ the factor rounded to float; x may alias b; allocates nothing.
  /// @pre factorize() returned true.
  void solve(const double* b, double* x);
  /// Nonzeros of the factor L.
  [[nodiscard]] long factor_nonzeros() const;
  /// "amd" or "metis": the ordering CHOLMOD chose.
  [[nodiscard]] const char* ordering() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wflab::solver
