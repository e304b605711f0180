#include "wflab/solver/ilu0.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wflab/solver/level_schedule.hpp"

namespace wflab::solver {

namespace {
// The sweeps are chains of dependent multiply-adds (each row waits for the rows before it). With
// two uncoupled blocks, rows [0, s) and [s, n), one row of each is processed per loop step: two
// independent chains, which the core overlaps (latency, not bandwidth, bounds these loops). Each
// block still sees its rows in order, so its result is that of the block alone, bit for bit.
template <typename Row>
void rows_ascending(int s, int n, Row&& row) {
  const int m = std::min(s, n - s);
  for (int i = 0; i < m; ++i) {
    row(i);
    row(s + i);
  }
  for (int r = m; r < s; ++r) row(r);
  for (int r = s + m; r < n; ++r) row(r);
}

template <typename Row>
void rows_descending(int s, int n, Row&& row) {
  const int m = std::min(s, n - s);
  for (int r = n - 1; r >= s + m; --r) row(r);
  for (int r = s - 1; r >= m; --r) row(r);
  for (int i = m - 1; i >= 0; --i) {
    row(s + i);
    row(i);
  }
}
}  // namespace

void Ilu0::analyze(const SparseMatrix& a, int n) {
  n_ = n;
  // The block by rows: count, then fill (columns come out sorted because columns are visited in
  // order).
  outer_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int c = 0; c < n; ++c)
    for (int k = a.outerIndexPtr()[c]; k < a.outerIndexPtr()[c + 1]; ++k)
      if (const int r = a.innerIndexPtr()[k]; r < n) ++outer_[static_cast<std::size_t>(r) + 1];
  for (int r = 0; r < n; ++r) outer_[static_cast<std::size_t>(r) + 1] += outer_[static_cast<std::size_t>(r)];
  inner_.assign(static_cast<std::size_t>(outer_.back()), 0);
  from_.assign(inner_.size(), 0);
  Rows next(outer_.begin(), outer_.end() - 1);
  for (int c = 0; c < n; ++c)
    for (int k = a.outerIndexPtr()[c]; k < a.outerIndexPtr()[c + 1]; ++k)
      if (const int r = a.innerIndexPtr()[k]; r < n) {
        const auto e = static_cast<std::size_t>(next[static_cast<std::size_t>(r)]++);
        inner_[e] = c;
        from_[e] = k;
      }
  diag_.assign(static_cast<std::size_t>(n), -1);
  for (int r = 0; r < n; ++r) {
    for (int k = outer_[static_cast<std::size_t>(r)]; k < outer_[static_cast<std::size_t>(r) + 1]; ++k)
      if (inner_[static_cast<std::size_t>(k)] == r) diag_[static_cast<std::size_t>(r)] = k;
    if (diag_[static_cast<std::size_t>(r)] < 0)
      throw LinearSolverFailure("ILU(0): row " + std::to_string(r) + " of the block has no diagonal entry");
  }
  // The plan: row i, each lower entry (i, k) in increasing k, then its updates (i, j), j > k,
  // where (k, j) is in the pattern.
  pivots_.clear();
  terms_.clear();
  row_pivots_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    row_pivots_[static_cast<std::size_t>(i)] = static_cast<int>(pivots_.size());
    const int row_end = outer_[static_cast<std::size_t>(i) + 1];
    for (int ik = outer_[static_cast<std::size_t>(i)]; ik < diag_[static_cast<std::size_t>(i)]; ++ik) {
      const int k = inner_[static_cast<std::size_t>(ik)];
      pivots_.push_back({ik, k, static_cast<int>(terms_.size())});
      const int* kbegin = inner_.data() + diag_[static_cast<std::size_t>(k)] + 1;
      const int* kend = inner_.data() + outer_[static_cast<std::size_t>(k) + 1];
      for (int ij = ik + 1; ij < row_end; ++ij) {
        const int j = inner_[static_cast<std::size_t>(ij)];
        const int* it = std::lower_bound(kbegin, kend, j);
        if (it != kend && *it == j) terms_.push_back({ij, static_cast<int>(it - inner_.data())});
      }
    }
  }
  row_pivots_[static_cast<std::size_t>(n)] = static_cast<int>(pivots_.size());
  // A sentinel pivot ends the last one's terms.
  pivots_.push_back({0, 0, static_cast<int>(terms_.size())});
  a_.assign(inner_.size(), 0.0);
  lu_.assign(inner_.size(), 0.0);
  inv_diag_.assign(static_cast<std::size_t>(n), 0.0);
  // A split into two uncoupled diagonal blocks (F = blkdiag(A_u, A_v)): the split s closest to
  // n / 2 with no entry of rows < s in columns >= s and none of rows >= s in columns < s.
  std::vector<int> max_before(static_cast<std::size_t>(n) + 1, -1);  // max column of rows < r
  for (int r = 0; r < n; ++r)
    max_before[static_cast<std::size_t>(r) + 1] =
        std::max(max_before[static_cast<std::size_t>(r)],
                 outer_[static_cast<std::size_t>(r) + 1] > outer_[static_cast<std::size_t>(r)]
                     ? inner_[static_cast<std::size_t>(outer_[static_cast<std::size_t>(r) + 1]) - 1]
                     : -1);
  std::vector<int> min_after(static_cast<std::size_t>(n) + 1, n);  // min column of rows >= r
  for (int r = n - 1; r >= 0; --r)
    min_after[static_cast<std::size_t>(r)] =
        std::min(min_after[static_cast<std::size_t>(r) + 1], inner_[static_cast<std::size_t>(outer_[static_cast<std::size_t>(r)])]);
  split_ = 0;
  for (int r = 1; r < n; ++r)
    if (max_before[static_cast<std::size_t>(r)] < r && min_after[static_cast<std::size_t>(r)] >= r &&
        std::abs(2 * r - n) < std::abs(2 * split_ - n))
      split_ = r;
  // Level schedules. Row i of the factorization and of L y = b needs the rows k < i of its lower
  // entries finished, row i of U x = y the rows k > i of its upper ones: its level is one more
  // than theirs. Rows of one level are independent, so visiting the rows level by level (in
  // increasing row order within a level) gives the core many dependency chains at once instead
  // of one (on a 5-point stencil a level is an anti-diagonal of the grid), with the arithmetic of
  // every row, and so the result, that of the plain row order.
  std::vector<int> level(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < n; ++r)
    for (int k = outer_[static_cast<std::size_t>(r)]; k < diag_[static_cast<std::size_t>(r)]; ++k)
      level[static_cast<std::size_t>(r)] = std::max(level[static_cast<std::size_t>(r)], level[static_cast<std::size_t>(inner_[static_cast<std::size_t>(k)])] + 1);
  lower_order_ = rows_by_level(level);
  std::fill(level.begin(), level.end(), 0);
  for (int r = n - 1; r >= 0; --r)
    for (int k = diag_[static_cast<std::size_t>(r)] + 1; k < outer_[static_cast<std::size_t>(r) + 1]; ++k)
      level[static_cast<std::size_t>(r)] = std::max(level[static_cast<std::size_t>(r)], level[static_cast<std::size_t>(inner_[static_cast<std::size_t>(k)])] + 1);
  upper_order_ = rows_by_level(level);
}

bool Ilu0::factor(const SparseMatrix& a) {
  const double* av = a.valuePtr();
  double* v = lu_.data();
  for (std::size_t e = 0; e < from_.size(); ++e) v[e] = a_[e] = av[from_[e]];
  const Pivot* pivots = pivots_.data();
  const Term* terms = terms_.data();
  const int* first = row_pivots_.data();
  bool ok = true;
  // Rows in the level schedule: row k of U and 1 / U_kk are final before row i uses them. One
  // division per row (1 / U_ii, as the U sweep multiplies by it), not one per pivot.
  double* inv = inv_diag_.data();
  for (const int i : lower_order_) {
    for (int p = first[i]; p < first[i + 1]; ++p) {
      const Pivot& pv = pivots[p];
      const double l = v[pv.lower] * inv[pv.row];
      v[pv.lower] = l;
      for (int t = pv.first_term; t < pivots[p + 1].first_term; ++t) v[terms[t].target] -= l * v[terms[t].upper];
    }
    const double d = v[diag_[static_cast<std::size_t>(i)]];
    if (!(std::abs(d) > 0) || !std::isfinite(d)) ok = false;
    inv[i] = 1.0 / d;
  }
  return ok;
}


void Ilu0::solve(const double* b, double* x) const {
  const int* o = outer_.data();
  const int* in = inner_.data();
  const int* dg = diag_.data();
  const double* v = lu_.data();
  const double* inv = inv_diag_.data();
  for (const int r : lower_order_) {  // L y = b (unit diagonal), in the level schedule
    double acc = b[r];
    for (int k = o[r]; k < dg[r]; ++k) acc -= v[k] * x[in[k]];
    x[r] = acc;
  }
  for (const int r : upper_order_) {  // U x = y
    double acc = x[r];
    for (int k = dg[r] + 1; k < o[r + 1]; ++k) acc -= v[k] * x[in[k]];
    x[r] = acc * inv[r];
  }
}

void Ilu0::solve_transposed(const double* b, double* x) const {
  // (L U)ᵀ = Uᵀ Lᵀ: Uᵀ y = b, then Lᵀ x = y. A row of U (of L) is a column of Uᵀ (of Lᵀ), so each
  // unknown, once known, is scattered into the ones after it (before it).
  const int* o = outer_.data();
  const int* in = inner_.data();
  const int* dg = diag_.data();
  const double* v = lu_.data();
  const double* inv = inv_diag_.data();
  if (x != b) std::copy(b, b + n_, x);
  rows_ascending(split_, n_, [&](int r) {
    const double yr = x[r] * inv[r];
    x[r] = yr;
    for (int k = dg[r] + 1; k < o[r + 1]; ++k) x[in[k]] -= v[k] * yr;
  });
  rows_descending(split_, n_, [&](int r) {
    const double xr = x[r];
    for (int k = o[r]; k < dg[r]; ++k) x[in[k]] -= v[k] * xr;
  });
}

void Ilu0::multiply(const double* x, double* y) const {
  const int* o = outer_.data();
  const int* in = inner_.data();
  const double* v = a_.data();
  for (int r = 0; r < n_; ++r) {
    double acc = 0.0;
    for (int k = o[r]; k < o[r + 1]; ++k) acc += v[k] * x[in[k]];
    y[r] = acc;
  }
}

void Ilu0::multiply_transposed(const double* x, double* y) const {
  const int* o = outer_.data();
  const int* in = inner_.data();
  const double* v = a_.data();
  std::fill(y, y + n_, 0.0);
  for (int r = 0; r < n_; ++r) {
    const double xr = x[r];
    for (int k = o[r]; k < o[r + 1]; ++k) y[in[k]] += v[k] * xr;
  }
}

}  // namespace wflab::solver
