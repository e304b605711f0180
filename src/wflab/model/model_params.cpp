#include "wflab/model/model_params.hpp"

namespace wflab::model {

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

}  // namespace wflab::model
