#include "wflab/solver/klu_solver.hpp"

#include <klu.h>
#include <umfpack.h>

#include <cmath>
#include <string>
#include <vector>

namespace wflab::solver {

struct KluSolver::Impl {
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  klu_numeric* reference = nullptr;  // refactored with the reference pivots
  klu_numeric* fresh = nullptr;      // a full factorization, when the reference pivots fail
  klu_numeric* active = nullptr;     // the factorization the solves use
  int n = 0;

  Impl() { klu_defaults(&common); }
  ~Impl() {
    free_numeric(reference);
    free_numeric(fresh);
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
  void free_numeric(klu_numeric*& num) {
    if (num) klu_free_numeric(&num, &common);
    num = nullptr;
  }
  // Full factorization with its own pivots. klu takes non-const pointers but does not modify them.
  klu_numeric* factor(const SparseMatrix& a) {
    auto& m = const_cast<SparseMatrix&>(a);
    klu_numeric* num = klu_factor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), symbolic, &common);
    if (!num || common.status != KLU_OK) {
      free_numeric(num);
      throw LinearSolverFailure("KLU factorization failed: matrix is singular (status " +
                                std::to_string(common.status) + ")");
    }
    check_rcond(num);
    return num;
  }
  bool healthy(klu_numeric* num) {
    return klu_rcond(symbolic, num, &common) == 1 && std::isfinite(common.rcond) && common.rcond > 1e-12;
  }
  void check_rcond(klu_numeric*& num) {
    if (klu_rcond(symbolic, num, &common) != 1 || !(common.rcond > 0) || !std::isfinite(common.rcond)) {
      const double rc = common.rcond;
      free_numeric(num);
      throw LinearSolverFailure("KLU factorization is singular (rcond = " + std::to_string(rc) + ")");
    }
  }
};

namespace {
// Row permutation P and column permutation Q of one UMFPACK LU of `a` (P A Q = L U).
void umfpack_permutations(const SparseMatrix& a, std::vector<int>& p, std::vector<int>& q) {
  const int n = static_cast<int>(a.rows());
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
  umfpack_di_defaults(control);
  void* symbolic = nullptr;
  void* numeric = nullptr;
  int status = umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), &symbolic, control, info);
  if (status == UMFPACK_OK)
    status = umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic, &numeric, control, info);
  p.assign(static_cast<std::size_t>(n), 0);
  q.assign(static_cast<std::size_t>(n), 0);
  int do_recip = 0;
  if (status == UMFPACK_OK)
    status = umfpack_di_get_numeric(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, p.data(), q.data(), nullptr,
                                    &do_recip, nullptr, numeric);
  if (numeric) umfpack_di_free_numeric(&numeric);
  if (symbolic) umfpack_di_free_symbolic(&symbolic);
  if (status != UMFPACK_OK)
    throw LinearSolverFailure("UMFPACK ordering of the reference matrix failed (status " + std::to_string(status) + ")");
}
}  // namespace

KluSolver::KluSolver(bool reuse_pivots) : KluSolver(KluOptions{.reuse_pivots = reuse_pivots}) {}
KluSolver::KluSolver(const KluOptions& options) : impl_(std::make_unique<Impl>()), options_(options) {
  impl_->common.scale = options.scaling == KluOptions::Scaling::max ? 2 : -1;
}
KluSolver::~KluSolver() = default;

void KluSolver::analyze(const SparseMatrix& reference, const SaddlePointBlocks& /*blocks*/) {
  auto& s = *impl_;
  s.free_numeric(s.reference);
  s.free_numeric(s.fresh);
  s.active = nullptr;
  if (s.symbolic) klu_free_symbolic(&s.symbolic, &s.common);
  s.n = static_cast<int>(reference.rows());
  auto& m = const_cast<SparseMatrix&>(reference);
  if (options_.ordering == KluOptions::Ordering::umfpack) {
    std::vector<int> p;
    std::vector<int> q;
    umfpack_permutations(reference, p, q);
    s.symbolic = klu_analyze_given(s.n, m.outerIndexPtr(), m.innerIndexPtr(), p.data(), q.data(), &s.common);
  } else {
    s.symbolic = klu_analyze(s.n, m.outerIndexPtr(), m.innerIndexPtr(), &s.common);
  }
  if (!s.symbolic)
    throw LinearSolverFailure("KLU symbolic analysis failed (status " + std::to_string(s.common.status) + ")");
  if (options_.reuse_pivots) s.reference = s.factor(reference);
}

void KluSolver::factorize(const SparseMatrix& a) {
  auto& s = *impl_;
  s.free_numeric(s.fresh);
  if (options_.reuse_pivots) {
    auto& m = const_cast<SparseMatrix&>(a);
    if (klu_refactor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), s.symbolic, s.reference,
                     &s.common) == 1 &&
        s.healthy(s.reference)) {
      s.active = s.reference;
      return;
    }
  }
  s.fresh = s.factor(a);
  s.active = s.fresh;
}

void KluSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  auto& s = *impl_;
  x = b;
  if (klu_solve(s.symbolic, s.active, s.n, 1, x.data(), &s.common) != 1)
    throw LinearSolverFailure("KLU solve failed (status " + std::to_string(s.common.status) + ")");
}

void KluSolver::solve_in_place(Eigen::MatrixXd& b) {
  auto& s = *impl_;
  if (b.rows() != s.n) throw LinearSolverFailure("KLU solve: right-hand sides have the wrong number of rows");
  if (b.cols() == 0) return;
  if (klu_solve(s.symbolic, s.active, s.n, static_cast<int>(b.cols()), b.data(), &s.common) != 1)
    throw LinearSolverFailure("KLU solve failed (status " + std::to_string(s.common.status) + ")");
}

void KluSolver::solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  auto& s = *impl_;
  x = b;
  if (klu_tsolve(s.symbolic, s.active, s.n, 1, x.data(), &s.common) != 1)
    throw LinearSolverFailure("KLU transposed solve failed (status " +
                              std::to_string(s.common.status) + ")");
}

}  // namespace wflab::solver
