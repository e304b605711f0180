#include "wflab/solver/cholmod_factor.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cstring>

namespace wflab::solver {

struct CholmodFactor::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  cholmod_dense* b = nullptr;
  cholmod_dense* x = nullptr;  // solve2's reusable result and workspaces
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  SparseMatrix lower;  // the lower triangle CHOLMOD reads (values refreshed by factorize())
  cholmod_sparse view{};

  Impl() {
    cholmod_start(&common);
    common.supernodal = CHOLMOD_SIMPLICIAL;  // the supernodal solve was slower here (2 x at 400 x 200)
    common.final_ll = 1;
    common.nmethods = 2;  // AMD and METIS; CHOLMOD keeps the one with the fewest nonzeros in L
    common.method[0].ordering = CHOLMOD_AMD;
    common.method[1].ordering = CHOLMOD_METIS;
    common.postorder = 1;
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Impl() {
    release();
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  void release() {
    if (factor) cholmod_free_factor(&factor, &common);
    for (cholmod_dense** d : {&b, &x, &y, &e})
      if (*d) cholmod_free_dense(d, &common);
  }
  void refresh_view() {
    view.nrow = static_cast<std::size_t>(lower.rows());
    view.ncol = static_cast<std::size_t>(lower.cols());
    view.nzmax = static_cast<std::size_t>(lower.nonZeros());
    view.p = lower.outerIndexPtr();
    view.i = lower.innerIndexPtr();
    view.nz = nullptr;
    view.x = lower.valuePtr();
    view.z = nullptr;
    view.stype = -1;  // symmetric, lower triangle stored
    view.itype = CHOLMOD_INT;
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = 1;
    view.packed = 1;
  }
};

CholmodFactor::CholmodFactor() : impl_(std::make_unique<Impl>()) {}

CholmodFactor::~CholmodFactor() = default;

void CholmodFactor::analyze(const SparseMatrix& a) {
  Impl& m = *impl_;
  m.release();
  m.lower = a.triangularView<Eigen::Lower>();
  m.lower.makeCompressed();
  m.refresh_view();
  m.factor = cholmod_analyze(&m.view, &m.common);
  if (!m.factor || m.common.status < CHOLMOD_OK)
    throw LinearSolverFailure("cholmod: the analysis of the Schur complement failed");
  m.b = cholmod_zeros(static_cast<std::size_t>(a.rows()), 1, CHOLMOD_REAL, &m.common);
}

bool CholmodFactor::factorize(const SparseMatrix& a) {
  Impl& m = *impl_;
  m.lower = a.triangularView<Eigen::Lower>();
  m.lower.makeCompressed();
  m.refresh_view();
  const int ok = cholmod_factorize(&m.view, m.factor, &m.common);
  return ok != 0 && m.common.status == CHOLMOD_OK && m.factor->minor == m.factor->n;
}

void CholmodFactor::solve(const double* b, double* x) {
  Impl& m = *impl_;
  const std::size_t n = m.factor->n;
  std::memcpy(m.b->x, b, n * sizeof(double));
  cholmod_solve2(CHOLMOD_A, m.factor, m.b, nullptr, &m.x, nullptr, &m.y, &m.e, &m.common);
  std::memcpy(x, m.x->x, n * sizeof(double));
}

long CholmodFactor::factor_nonzeros() const {
  const cholmod_factor* f = impl_->factor;
  if (!f) return 0;
  const int* colcount = static_cast<const int*>(f->ColCount);
  long total = 0;
  for (std::size_t j = 0; j < f->n; ++j) total += colcount[j];
  return total;
}

const char* CholmodFactor::ordering() const {
  const cholmod_factor* f = impl_->factor;
  return f && f->ordering == CHOLMOD_METIS ? "metis" : "amd";
}

}  // namespace wflab::solver
