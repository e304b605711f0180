#include "wflab/solver/solver_options.hpp"

namespace wflab::solver {

std::string_view to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::klu:
      return "klu";
    case LinearSolverKind::eigen_lu:
      return "eigen_lu";
    case LinearSolverKind::gmres:
      return "gmres";
  }
  return "";
}

const std::vector<std::string>& linear_solver_names() {
  static const std::vector<std::string> names{"klu", "eigen_lu", "gmres"};
  return names;
}

std::string_view to_string(KrylovPreconditioner kind) {
  switch (kind) {
    case KrylovPreconditioner::lsc_ilu0:
      return "lsc_ilu0";
    case KrylovPreconditioner::simple:
      return "simple";
  }
  return "";
}

const std::vector<std::string>& krylov_preconditioner_names() {
  static const std::vector<std::string> names{"lsc_ilu0", "simple"};
  return names;
}

std::string_view to_string(SchurSolver kind) {
  switch (kind) {
    case SchurSolver::cholesky:
      return "cholesky";
    case SchurSolver::amg:
      return "amg";
  }
  return "";
}

const std::vector<std::string>& schur_solver_names() {
  static const std::vector<std::string> names{"cholesky", "amg"};
  return names;
}

}  // namespace wflab::solver
