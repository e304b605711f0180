#include "wflab/solver/klu_solver.hpp"

#include <klu.h>

#include <cmath>
#include <string>

namespace wflab::solver {

struct KluSolver::Impl {
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  int n = 0;
  Eigen::VectorXd work;

  Impl() { klu_defaults(&common); }
  ~Impl() {
    if (numeric) klu_free_numeric(&numeric, &common);
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
};

KluSolver::KluSolver() : impl_(std::make_unique<Impl>()) {}
KluSolver::~KluSolver() = default;

void KluSolver::analyze(const SparseMatrix& pattern, const SaddlePointBlocks& /*blocks*/) {
  auto& s = *impl_;
  if (s.numeric) klu_free_numeric(&s.numeric, &s.common);
  if (s.symbolic) klu_free_symbolic(&s.symbolic, &s.common);
  s.n = static_cast<int>(pattern.rows());
  // klu_analyze takes non-const pointers but does not modify them.
  auto& m = const_cast<SparseMatrix&>(pattern);
  s.symbolic = klu_analyze(s.n, m.outerIndexPtr(), m.innerIndexPtr(), &s.common);
  if (!s.symbolic) throw LinearSolverFailure("KLU symbolic analysis failed (status " +
                                             std::to_string(s.common.status) + ")");
  s.work.resize(s.n);
}

void KluSolver::factorize(const SparseMatrix& a) {
  auto& s = *impl_;
  auto& m = const_cast<SparseMatrix&>(a);
  bool ok = false;
  if (s.numeric) {
    // Refactor keeps the pivot sequence; accept it only while the pivots stay healthy.
    ok = klu_refactor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), s.symbolic, s.numeric,
                      &s.common) == 1 &&
         klu_rcond(s.symbolic, s.numeric, &s.common) == 1 && s.common.rcond > 1e-12 &&
         std::isfinite(s.common.rcond);
    if (!ok) klu_free_numeric(&s.numeric, &s.common);
  }
  if (!ok) {
    s.numeric = klu_factor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), s.symbolic, &s.common);
    if (!s.numeric || s.common.status != KLU_OK) {
      if (s.numeric) klu_free_numeric(&s.numeric, &s.common);
      throw LinearSolverFailure("KLU factorization failed: matrix is singular (status " +
                                std::to_string(s.common.status) + ")");
    }
    klu_rcond(s.symbolic, s.numeric, &s.common);
    if (!(s.common.rcond > 0) || !std::isfinite(s.common.rcond)) {
      throw LinearSolverFailure("KLU factorization is singular (rcond = " +
                                std::to_string(s.common.rcond) + ")");
    }
  }
}

void KluSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  auto& s = *impl_;
  x = b;
  if (klu_solve(s.symbolic, s.numeric, s.n, 1, x.data(), &s.common) != 1)
    throw LinearSolverFailure("KLU solve failed (status " + std::to_string(s.common.status) + ")");
}

void KluSolver::solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  auto& s = *impl_;
  x = b;
  if (klu_tsolve(s.symbolic, s.numeric, s.n, 1, x.data(), &s.common) != 1)
    throw LinearSolverFailure("KLU transposed solve failed (status " +
                              std::to_string(s.common.status) + ")");
}

}  // namespace wflab::solver
