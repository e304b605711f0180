#include "wflab/solver/linear_solver.hpp"

#include "wflab/solver/eigen_sparse_lu.hpp"
#include "wflab/solver/gmres_block_solver.hpp"
#include "wflab/solver/klu_solver.hpp"

namespace wflab::solver {

std::unique_ptr<LinearSolver> make_linear_solver(const solver::SolverOptions& options) {
  switch (options.linear_solver) {
    case solver::LinearSolverKind::klu:
      return std::make_unique<KluSolver>();
    case solver::LinearSolverKind::eigen_lu:
      return std::make_unique<EigenSparseLuSolver>();
    case solver::LinearSolverKind::gmres:
      return std::make_unique<GmresBlockSolver>(options);
  }
  return nullptr;
}

}  // namespace wflab::solver
