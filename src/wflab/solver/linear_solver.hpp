#pragma once
/// @file The small interface behind which every linear-solver backend sits (STYLE §3):
/// analyze(pattern) once, factorize(values) per step, solve(rhs) per right-hand side.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "wflab/solver/solver_options.hpp"

namespace wflab::solver {

/// Compressed-column sparse matrix with 32-bit indices (what KLU takes).
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Block sizes of the saddle-point system [[A_u,0,B1],[0,A_v,B2],[B1ᵀ,2B2ᵀ,0]]: the first
/// n_velocity unknowns are velocities, the remaining n_pressure pressures (spec §2.10).
struct SaddlePointBlocks {
  int n_velocity = 0;
  int n_pressure = 0;
};

/// A backend failed (singular or non-finite factorization, no convergence). The model turns it
/// into a NumericalError that names the step and time.
class LinearSolverFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the last solve() did (for stats and benchmarks).
struct SolveStats {
  int iterations = 0;       ///< Krylov iterations (0 for direct solves)
  double rel_residual = 0;  ///< ||b - A x|| / ||b|| where computed, else 0
  bool fell_back = false;   ///< iterative backend used its direct fallback
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Symbolic analysis of the sparsity pattern of `reference`; called once, later matrices keep
  /// this pattern. A backend that fixes its pivot sequence once (KLU) chooses it from the values
  /// of `reference`, so the reference must be a valid (non-singular) matrix of the problem.
  /// @throws LinearSolverFailure if the analysis fails.
  virtual void analyze(const SparseMatrix& reference, const SaddlePointBlocks& blocks) = 0;
  /// Numeric factorization (or preconditioner set-up) of a matrix with the analysed pattern.
  /// @throws LinearSolverFailure if the matrix is numerically singular.
  virtual void factorize(const SparseMatrix& a) = 0;
  /// Solve A x = b with the last factorized A. On entry x is an initial guess (used by iterative
  /// backends; direct ones overwrite it). @throws LinearSolverFailure on failure.
  virtual void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// Solve Aᵀ x = b with the same factorization (adjoints). @throws LinearSolverFailure.
  virtual void solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual SolveStats last_stats() const { return {}; }
};

/// The backend selected by options.linear_solver.
[[nodiscard]] std::unique_ptr<LinearSolver> make_linear_solver(const solver::SolverOptions& options);

}  // namespace wflab::solver
