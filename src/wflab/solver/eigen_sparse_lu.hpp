#pragma once
/// @file Eigen SparseLU backend (COLAMD ordering, partial pivoting): the cross-check of KLU.
#include <Eigen/SparseLU>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

class EigenSparseLuSolver final : public LinearSolver {
 public:
  void analyze(const SparseMatrix& pattern, const SaddlePointBlocks& blocks) override;
  void factorize(const SparseMatrix& a) override;
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  void solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  [[nodiscard]] std::string_view name() const override { return "eigen_lu"; }

 private:
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
};

}  // namespace wflab::solver
