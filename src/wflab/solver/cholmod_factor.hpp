#pragma once
/// @file Sparse Cholesky factor of a symmetric positive definite matrix with SuiteSparse CHOLMOD
/// (simplicial LLᵀ, postordered). The fill-reducing ordering is chosen once in analyze() by
/// CHOLMOD from AMD and METIS, whichever gives the sparser factor (AMD on small grids, METIS
/// from about 100 x 50 cells up: 24 % fewer nonzeros at 400 x 200); factorize() is numeric only.
/// Solves reuse CHOLMOD's workspaces, so they allocate nothing after the first.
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
  /// x = A⁻¹ b; x may alias b. @pre factorize() returned true.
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
