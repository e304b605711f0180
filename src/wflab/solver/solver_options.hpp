#pragma once
/// @file How the per-step linear system is solved (spec §2.10, §5.2; WFSim solverSet_default):
/// the backend and its iteration settings. A solver knows matrices, not wind: nothing here
/// depends on the model.
#include <string>
#include <string_view>
#include <vector>

namespace wflab::solver {

/// Linear-solver backend for the per-step system E X = rhs (spec §2.10).
enum class LinearSolverKind {
  klu,       ///< SuiteSparse KLU, direct, symbolic analysis once + numeric refactor per step
  eigen_lu,  ///< Eigen SparseLU, direct, the cross-check backend
  gmres,     ///< right-preconditioned GMRES with a block preconditioner (KrylovPreconditioner): the fast path
};

/// Preconditioner of the gmres backend for the saddle-point system E = [[F, G], [H, 0]].
enum class KrylovPreconditioner {
  lsc_ilu0,  ///< block LU with ILU(0) of F and the least-squares-commutator Schur complement
  simple,    ///< SIMPLE: D = diag(F) for F and S_ref = H D_ref⁻¹ G (one Cholesky solve)
};

/// How the gmres preconditioners apply S_ref⁻¹, the reference pressure Schur complement's inverse.
enum class SchurSolver {
  cholesky,  ///< its sparse Cholesky factor (CHOLMOD, AMD or METIS), factored once, solved in float precision
  amg,       ///< approximate: two V-cycles of smoothed-aggregation multigrid (amg.hpp), O(n)
};

/// Config name of a backend: "klu", "eigen_lu", "gmres"
/// (its entry of linear_solver_names(); "" for a value outside the enum).
[[nodiscard]] std::string_view to_string(LinearSolverKind kind);
/// Every backend name, in enum order.
[[nodiscard]] const std::vector<std::string>& linear_solver_names();

/// Config name of a preconditioner: "lsc_ilu0", "simple"
/// (its entry of krylov_preconditioner_names(); "" for a value outside the enum).
[[nodiscard]] std::string_view to_string(KrylovPreconditioner kind);
/// Every preconditioner name, in enum order.
[[nodiscard]] const std::vector<std::string>& krylov_preconditioner_names();

/// Config name of a Schur solver: "cholesky", "amg"
/// (its entry of schur_solver_names(); "" for a value outside the enum).
[[nodiscard]] std::string_view to_string(SchurSolver kind);
/// Every Schur solver name, in enum order.
[[nodiscard]] const std::vector<std::string>& schur_solver_names();

/// How one time step is solved (spec §5.2, WFSim solverSet_default).
struct SolverOptions {
  LinearSolverKind linear_solver = LinearSolverKind::gmres;
  int max_it = 1;          ///< Picard iterations of the first step when start_uniform
  int max_it_steady = 50;  ///< Picard iterations of the first step when !start_uniform
  int max_it_dyn = 1;      ///< Picard iterations of every later step
  double conv_eps = 1e-6;  ///< Picard convergence threshold (spec §5.2 measure)
  double krylov_rel_tol = 1e-13;  ///< gmres: stop when ||r|| <= tol * ||rhs||
  int krylov_max_iter = 300;      ///< gmres: iteration cap; exceeding it falls back to KLU
  int krylov_restart = 60;        ///< gmres: Krylov basis size before a restart
  KrylovPreconditioner krylov_preconditioner = KrylovPreconditioner::lsc_ilu0;  ///< gmres: its preconditioner
  SchurSolver schur_solver = SchurSolver::cholesky;  ///< gmres: how its preconditioner applies S_ref⁻¹

  /// Exact, member-wise.
  friend bool operator==(const SolverOptions&, const SolverOptions&) = default;
};

}  // namespace wflab::solver
