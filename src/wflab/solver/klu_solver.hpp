#pragma once
/// @file SuiteSparse KLU backend: AMD ordering + BTF, symbolic analysis once, klu_refactor per
/// step (same pivot sequence), with a full klu_factor when the refactored pivots get poor.
#include <memory>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

class KluSolver final : public LinearSolver {
 public:
  KluSolver();
  ~KluSolver() override;
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  void analyze(const SparseMatrix& pattern, const SaddlePointBlocks& blocks) override;
  void factorize(const SparseMatrix& a) override;
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  void solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  [[nodiscard]] std::string_view name() const override { return "klu"; }

 private:
  struct Impl;  // keeps klu.h out of this header (STYLE §8)
  std::unique_ptr<Impl> impl_;
};

}  // namespace wflab::solver
