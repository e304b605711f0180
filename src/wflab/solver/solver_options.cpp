#include "wflab/solver/solver_options.hpp"

namespace wflab::solver {

// One table per enum, in enum order: to_string and the readers of the names (io/case_schema.hpp's
// enum_from_name) both use it, so a name is spelled once.

const std::vector<std::string>& linear_solver_names() {
  static const std::vector<std::string> names{"klu", "eigen_lu", "gmres"};
  return names;
}

const std::vector<std::string>& krylov_preconditioner_names() {
  static const std::vector<std::string> names{"lsc_ilu0", "simple"};
  return names;
}

const std::vector<std::string>& schur_solver_names() {
  static const std::vector<std::string> names{"cholesky", "amg"};
  return names;
}

namespace {
// The entry of `names` for `kind`; "" for a value outside the enum (a cast from a bad integer).
template <typename E>
std::string_view name_of(E kind, const std::vector<std::string>& names) {
  const auto i = static_cast<std::size_t>(kind);
  return i < names.size() ? std::string_view(names[i]) : std::string_view();
}
}  // namespace

std::string_view to_string(LinearSolverKind kind) { return name_of(kind, linear_solver_names()); }
std::string_view to_string(KrylovPreconditioner kind) { return name_of(kind, krylov_preconditioner_names()); }
std::string_view to_string(SchurSolver kind) { return name_of(kind, schur_solver_names()); }

}  // namespace wflab::solver
