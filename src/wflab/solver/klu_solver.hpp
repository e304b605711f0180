#pragma once
/// @file SuiteSparse KLU backend: AMD ordering + BTF, symbolic analysis once.
///
/// With reuse_pivots (the default) the pivot sequence is chosen once, by a full factorization
/// of the reference matrix given to analyze(), and every later matrix is refactored with it
/// (klu_refactor, about 4x faster than klu_factor here). If a refactorization's pivots degrade
/// (rcond < 1e-12) that one matrix is factorized afresh, and the next one again tries the
/// reference pivots. A solve therefore depends only on the reference and the matrix itself,
/// never on earlier steps, so a run restarted from a checkpoint continues bit-identically.
/// Without reuse_pivots every matrix gets a full klu_factor.
#include <memory>

#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {

/// KLU settings. The defaults are the plant's (AMD, KLU's default max-row scaling).
struct KluOptions {
  bool reuse_pivots = true;  ///< refactor with the pivots of the reference (see the file comment)
  /// Fill-reducing ordering, chosen once in analyze():
  /// * amd: KLU's default, BTF then AMD on the pattern of A + Aᵀ of each block;
  /// * umfpack: the row and column permutations of one UMFPACK factorization of the reference
  ///   (COLAMD column pre-ordering, pivot rows chosen for sparsity), given to KLU (BTF kept).
  ///   For the unsymmetric saddle-point matrix K = ∂F_ss/∂X of the paper case this halves the
  ///   flops of a refactor (6.2e6 vs 9.4e6 with amd) and the fill (1.6e5 vs 1.9e5 entries).
  enum class Ordering { amd, umfpack } ordering = Ordering::amd;
  /// Row scaling of every factorization (klu_common.scale): max = divide each row by its largest
  /// |entry| (KLU's default), none = factor the matrix as given (about 10 % faster refactor).
  enum class Scaling { max, none } scaling = Scaling::max;
};

class KluSolver final : public LinearSolver {
 public:
  explicit KluSolver(bool reuse_pivots = true);
  explicit KluSolver(const KluOptions& options);
  ~KluSolver() override;
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  void analyze(const SparseMatrix& pattern, const SaddlePointBlocks& blocks) override;
  void factorize(const SparseMatrix& a) override;
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  void solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// Solves A X = B for all columns of B at once with the last factorization (KLU's blocked
  /// solve, faster than one solve() per column), in place: on entry `b` holds B (n rows), on
  /// exit X. For the forward SFO sensitivity K Z = [b_ct b_yaw] (controllers.md §1.2).
  /// @throws LinearSolverFailure if the solve fails.
  void solve_in_place(Eigen::MatrixXd& b);
  [[nodiscard]] std::string_view name() const override { return "klu"; }

 private:
  struct Impl;  // keeps klu.h out of this header (STYLE §8)
  std::unique_ptr<Impl> impl_;
  KluOptions options_;
};

}  // namespace wflab::solver
