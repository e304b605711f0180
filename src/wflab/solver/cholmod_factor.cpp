#include "wflab/solver/cholmod_factor.hpp"

#include <cholmod.h>

#include <algorithm>
#include <vector>

#include "wflab/solver/level_schedule.hpp"

namespace wflab::solver {

struct CholmodFactor::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  SparseMatrix lower;  // the lower triangle CHOLMOD reads (values refreshed by factorize())
  cholmod_sparse view{};
  // The factor copied out for the solves: L by columns (diagonal first), its values in single
  // precision, and the fill-reducing permutation.
  std::vector<int> col, row, perm;
  std::vector<float> val;
  // The strictly lower part of L by rows as well, for the forward sweep (gathers).
  std::vector<int> lrow_start, lrow_col;
  std::vector<float> lrow_val;
  // Level schedules of the two sweeps (rows of one level are independent: many dependency chains
  // at once), computed once from the symbolic factor.
  std::vector<int> forward_order, backward_order;
  std::vector<double> inv_diag, work;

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
  m.forward_order.clear();  // the level schedules follow the new pattern's factor
  m.lower = a.triangularView<Eigen::Lower>();
  m.lower.makeCompressed();
  m.refresh_view();
  m.factor = cholmod_analyze(&m.view, &m.common);
  if (!m.factor || m.common.status < CHOLMOD_OK)
    throw LinearSolverFailure("cholmod: the analysis of the Schur complement failed");
}

bool CholmodFactor::factorize(const SparseMatrix& a) {
  Impl& m = *impl_;
  m.lower = a.triangularView<Eigen::Lower>();
  m.lower.makeCompressed();
  m.refresh_view();
  const int ok = cholmod_factorize(&m.view, m.factor, &m.common);
  if (!(ok != 0 && m.common.status == CHOLMOD_OK && m.factor->minor == m.factor->n)) return false;
  // Packed and monotonic (columns in order, no slack), then copied.
  cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, m.factor, &m.common);
  if (m.common.status != CHOLMOD_OK) return false;
  const cholmod_factor* f = m.factor;
  const std::size_t n = f->n;
  const int* p = static_cast<const int*>(f->p);
  const int* i = static_cast<const int*>(f->i);
  const double* x = static_cast<const double*>(f->x);
  const int* fp = static_cast<const int*>(f->Perm);
  m.col.assign(p, p + n + 1);
  m.row.assign(i, i + p[n]);
  m.val.resize(static_cast<std::size_t>(p[n]));
  for (int k = 0; k < p[n]; ++k) m.val[static_cast<std::size_t>(k)] = static_cast<float>(x[k]);
  m.perm.assign(fp, fp + n);
  m.lrow_start.assign(n + 1, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (int k = p[j] + 1; k < p[j + 1]; ++k) ++m.lrow_start[static_cast<std::size_t>(i[k]) + 1];
  for (std::size_t r = 0; r < n; ++r) m.lrow_start[r + 1] += m.lrow_start[r];
  m.lrow_col.resize(static_cast<std::size_t>(m.lrow_start[n]));
  m.lrow_val.resize(static_cast<std::size_t>(m.lrow_start[n]));
  if (m.forward_order.size() != n) {  // the pattern is fixed from analyze() on
    std::vector<int> level(n, 0);
    for (std::size_t j = 0; j < n; ++j)  // row i of L z = y waits for the columns j < i of its entries
      for (int k = p[j] + 1; k < p[j + 1]; ++k)
        level[static_cast<std::size_t>(i[k])] = std::max(level[static_cast<std::size_t>(i[k])], level[j] + 1);
    m.forward_order = rows_by_level(level);
    std::fill(level.begin(), level.end(), 0);
    for (std::size_t j = n; j-- > 0;)  // row j of Lᵀ w = z waits for the rows i > j of column j
      for (int k = p[j] + 1; k < p[j + 1]; ++k)
        level[j] = std::max(level[j], level[static_cast<std::size_t>(i[k])] + 1);
    m.backward_order = rows_by_level(level);
  }
  {
    std::vector<int> next(m.lrow_start.begin(), m.lrow_start.end() - 1);
    for (std::size_t j = 0; j < n; ++j)  // columns in order: each row's columns come out sorted
      for (int k = p[j] + 1; k < p[j + 1]; ++k) {
        const auto e = static_cast<std::size_t>(next[static_cast<std::size_t>(i[k])]++);
        m.lrow_col[e] = static_cast<int>(j);
        m.lrow_val[e] = static_cast<float>(x[k]);
      }
  }
  m.inv_diag.resize(n);
  for (std::size_t j = 0; j < n; ++j) m.inv_diag[j] = 1.0 / x[p[j]];
  m.work.resize(n);
  return true;
}

void CholmodFactor::solve(const double* b, double* x) {
  // A = Pᵀ L Lᵀ P: y = P b, L z = y (rows gathered), Lᵀ w = z (columns gathered; both with two
  // partial sums, in level schedules: every row after those it reads), x = Pᵀ w. The factor's values are floats (the solve is bound by reading them), the
  // vectors and sums doubles.
  Impl& m = *impl_;
  const int n = static_cast<int>(m.perm.size());
  const int* cp = m.col.data();
  const int* ri = m.row.data();
  const float* lv = m.val.data();
  const double* inv = m.inv_diag.data();
  double* y = m.work.data();
  for (int k = 0; k < n; ++k) y[k] = b[m.perm[static_cast<std::size_t>(k)]];
  const int* rs = m.lrow_start.data();
  const int* rc = m.lrow_col.data();
  const float* rv = m.lrow_val.data();
  for (const int i : m.forward_order) {
    double s0 = y[i], s1 = 0.0;
    int k = rs[i];
    const int end = rs[i + 1];
    for (; k + 1 < end; k += 2) {
      s0 -= static_cast<double>(rv[k]) * y[rc[k]];
      s1 -= static_cast<double>(rv[k + 1]) * y[rc[k + 1]];
    }
    if (k < end) s0 -= static_cast<double>(rv[k]) * y[rc[k]];
    y[i] = (s0 + s1) * inv[i];
  }
  for (const int j : m.backward_order) {
    double s0 = y[j], s1 = 0.0;
    int k = cp[j] + 1;
    const int end = cp[j + 1];
    for (; k + 1 < end; k += 2) {
      s0 -= static_cast<double>(lv[k]) * y[ri[k]];
      s1 -= static_cast<double>(lv[k + 1]) * y[ri[k + 1]];
    }
    if (k < end) s0 -= static_cast<double>(lv[k]) * y[ri[k]];
    y[j] = (s0 + s1) * inv[j];
  }
  for (int k = 0; k < n; ++k) x[m.perm[static_cast<std::size_t>(k)]] = y[k];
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
