#pragma once
/// @file Smoothed-aggregation algebraic multigrid for a symmetric positive definite sparse matrix,
/// used as an approximate inverse: one V-cycle (Vaněk, Mandel & Brezina, Computing 56 (1996)
/// 179–196; the setup as in Brandt–McCormick–Ruge's terms: strength of connection, aggregation,
/// tentative and smoothed prolongation, Galerkin coarse operators).
///
/// Setup, once per matrix (build()):
/// - strength: j is a strong neighbour of i if |a_ij| ≥ θ_l √(a_ii a_jj), θ_0 = 0.08 halved on each
///   coarser level;
/// - aggregation in three greedy passes in index order (a root and its free strong neighbours;
///   left-over points join a neighbouring aggregate; what remains forms new aggregates), so the
///   hierarchy depends on the matrix alone;
/// - prolongation P = (I − ω D⁻¹ A) P̂ with the piecewise-constant P̂ (the constant is the near
///   null space of a pressure Laplacian) and ω = 4 / (3 ρ̄), ρ̄ = max_i Σ_j |a_ij| / a_ii ≥ ρ(D⁻¹A);
/// - coarse matrices A_{l+1} = Pᵀ A_l P (symmetrised), down to ≤ coarse_size unknowns, which are
///   solved with a sparse Cholesky factor.
///
/// Apply (vcycle()): from x = 0, a forward Gauss–Seidel sweep, the coarse correction, and a
/// backward Gauss–Seidel sweep on each level. Backward is the adjoint of forward, so the cycle is
/// a symmetric positive definite linear operator M⁻¹ ≈ A⁻¹: the same call serves M⁻ᵀ, and a Krylov
/// method may use it as a fixed preconditioner. Everything is sequential and deterministic.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

class AmgHierarchy {
 public:
  struct Options {
    double strength = 0.08;  ///< θ_0 of the strength of connection
    int coarse_size = 300;   ///< stop coarsening at this many unknowns (then Cholesky)
    int max_levels = 25;
  };

  AmgHierarchy() = default;
  explicit AmgHierarchy(const Options& options) : options_(options) {}

  /// Builds the hierarchy of the symmetric matrix `a` (both triangles stored).
  /// @return false if `a` has a non-positive diagonal or its coarsest matrix is not positive
  ///         definite (the hierarchy is then unusable).
  [[nodiscard]] bool build(const SparseMatrix& a);
  /// x = M⁻¹ b, one V-cycle from x = 0; x must not alias b. @pre build() returned true.
  void vcycle(const double* b, double* x);
  /// Number of levels, the finest included.
  [[nodiscard]] int levels() const { return static_cast<int>(levels_.size()); }
  /// Unknowns on each level, finest first.
  [[nodiscard]] std::vector<int> level_sizes() const;
  /// Σ_l nnz(A_l) / nnz(A_0): the cost of a cycle's smoothing relative to the finest level.
  [[nodiscard]] double operator_complexity() const;

 private:
  using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  struct Level {
    RowMatrix a;                // this level's matrix, by rows
    std::vector<double> inv_diag;
    RowMatrix p;                // prolongation to this level from the next coarser one
    RowMatrix r;                // restriction Pᵀ, by rows
    std::vector<double> x, b, res;  // work vectors
  };
  void cycle(std::size_t l, const double* b, double* x);

  Options options_;
  std::vector<Level> levels_;
  Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> coarse_;
  Eigen::VectorXd coarse_b_, coarse_x_;
};

}  // namespace wflab::solver
