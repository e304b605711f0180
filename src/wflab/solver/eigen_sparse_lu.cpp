#include "wflab/solver/eigen_sparse_lu.hpp"

namespace wflab::solver {

void EigenSparseLuSolver::analyze(const SparseMatrix& pattern, const SaddlePointBlocks& /*blocks*/) {
  lu_.analyzePattern(pattern);
}

void EigenSparseLuSolver::factorize(const SparseMatrix& a) {
  lu_.factorize(a);
  if (lu_.info() != Eigen::Success)
    throw LinearSolverFailure("Eigen SparseLU factorization failed: " + lu_.lastErrorMessage());
}

void EigenSparseLuSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  x = lu_.solve(b);
  if (lu_.info() != Eigen::Success) throw LinearSolverFailure("Eigen SparseLU solve failed");
}

void EigenSparseLuSolver::solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  x = lu_.transpose().solve(b);
  if (lu_.info() != Eigen::Success) throw LinearSolverFailure("Eigen SparseLU transposed solve failed");
}

}  // namespace wflab::solver
