#include "wflab/solver/amg.hpp"

#include <algorithm>
#include <cmath>

namespace wflab::solver {

namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Aggregates of the strong-connection graph of `a` (symmetric, by rows); returns their number.
int aggregate(const RowMatrix& a, const std::vector<double>& diag, double theta, std::vector<int>& agg) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  // Strong neighbours of each point, by rows (the diagonal excluded).
  std::vector<int> s_outer(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> s_inner;
  std::vector<double> s_val;
  s_inner.reserve(static_cast<std::size_t>(a.nonZeros()));
  s_val.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (int i = 0; i < n; ++i) {
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int j = inner[k];
      if (j == i) continue;
      if (std::abs(val[k]) >= theta * std::sqrt(diag[static_cast<std::size_t>(i)] * diag[static_cast<std::size_t>(j)])) {
        s_inner.push_back(j);
        s_val.push_back(std::abs(val[k]));
      }
    }
    s_outer[static_cast<std::size_t>(i) + 1] = static_cast<int>(s_inner.size());
  }
  const auto begin = [&](int i) { return s_outer[static_cast<std::size_t>(i)]; };
  const auto end = [&](int i) { return s_outer[static_cast<std::size_t>(i) + 1]; };

  agg.assign(static_cast<std::size_t>(n), -1);
  int count = 0;
  // 1: a free point whose strong neighbours are all free is a root: it and they form an aggregate.
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0 || begin(i) == end(i)) continue;
    bool free = true;
    for (int k = begin(i); k < end(i) && free; ++k) free = agg[static_cast<std::size_t>(s_inner[static_cast<std::size_t>(k)])] < 0;
    if (!free) continue;
    agg[static_cast<std::size_t>(i)] = count;
    for (int k = begin(i); k < end(i); ++k) agg[static_cast<std::size_t>(s_inner[static_cast<std::size_t>(k)])] = count;
    ++count;
  }
  // 2: a left-over point joins the aggregate of its strongest neighbour from pass 1.
  const std::vector<int> first = agg;
  for (int i = 0; i < n; ++i) {
    if (first[static_cast<std::size_t>(i)] >= 0) continue;
    double best = -1.0;
    for (int k = begin(i); k < end(i); ++k) {
      const int j = s_inner[static_cast<std::size_t>(k)];
      if (first[static_cast<std::size_t>(j)] >= 0 && s_val[static_cast<std::size_t>(k)] > best) {
        best = s_val[static_cast<std::size_t>(k)];
        agg[static_cast<std::size_t>(i)] = first[static_cast<std::size_t>(j)];
      }
    }
  }
  // 3: what is left forms aggregates with its free strong neighbours (a point without any is alone).
  for (int i = 0; i < n; ++i) {
    if (agg[static_cast<std::size_t>(i)] >= 0) continue;
    agg[static_cast<std::size_t>(i)] = count;
    for (int k = begin(i); k < end(i); ++k) {
      const int j = s_inner[static_cast<std::size_t>(k)];
      if (agg[static_cast<std::size_t>(j)] < 0) agg[static_cast<std::size_t>(j)] = count;
    }
    ++count;
  }
  return count;
}

// y = M x for M by rows.
void multiply_rows(const RowMatrix& m, const double* x, double* y) {
  const int* outer = m.outerIndexPtr();
  const int* inner = m.innerIndexPtr();
  const double* val = m.valuePtr();
  const int n = static_cast<int>(m.rows());
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += val[k] * x[inner[k]];
    y[i] = s;
  }
}

// One Gauss–Seidel sweep, forward or backward, in correction form:
// x_i += (b_i − Σ_j a_ij x_j) / a_ii.
void gauss_seidel(const RowMatrix& a, const std::vector<double>& inv_diag, const double* b, double* x, bool forward) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  const int n = static_cast<int>(a.rows());
  for (int step = 0; step < n; ++step) {
    const int i = forward ? step : n - 1 - step;
    double s = b[i];
    for (int k = outer[i]; k < outer[i + 1]; ++k) s -= val[k] * x[inner[k]];
    x[i] += s * inv_diag[static_cast<std::size_t>(i)];
  }
}

}  // namespace

bool AmgHierarchy::build(const SparseMatrix& a0) {
  levels_.clear();
  RowMatrix a = a0;
  double theta = options_.strength;
  while (true) {
    Level level;
    const int n = static_cast<int>(a.rows());
    std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i)
      for (RowMatrix::InnerIterator it(a, i); it; ++it)
        if (it.col() == i) diag[static_cast<std::size_t>(i)] = it.value();
    level.inv_diag.resize(static_cast<std::size_t>(n));
    double rho = 0.0;  // max_i Σ_j |a_ij| / a_ii, a bound on ρ(D⁻¹A)
    for (int i = 0; i < n; ++i) {
      const double d = diag[static_cast<std::size_t>(i)];
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      level.inv_diag[static_cast<std::size_t>(i)] = 1.0 / d;
      double row = 0.0;
      for (RowMatrix::InnerIterator it(a, i); it; ++it) row += std::abs(it.value());
      rho = std::max(rho, row / d);
    }
    level.x.assign(static_cast<std::size_t>(n), 0.0);
    level.b.assign(static_cast<std::size_t>(n), 0.0);
    level.res.assign(static_cast<std::size_t>(n), 0.0);

    std::vector<int> agg;
    const bool last = n <= options_.coarse_size || static_cast<int>(levels_.size()) + 1 >= options_.max_levels;
    const int nc = last ? n : aggregate(a, diag, theta, agg);
    if (last || nc >= n) {  // coarsest (or coarsening stalled): a direct solve here
      coarse_.compute(SparseMatrix(a));
      if (coarse_.info() != Eigen::Success) return false;
      coarse_b_.resize(n);
      coarse_x_.resize(n);
      level.a = std::move(a);
      levels_.push_back(std::move(level));
      return true;
    }
    std::vector<Eigen::Triplet<double, int>> trip;
    trip.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) trip.emplace_back(i, agg[static_cast<std::size_t>(i)], 1.0);
    RowMatrix tentative(n, nc);
    tentative.setFromTriplets(trip.begin(), trip.end());
    const double omega = 4.0 / (3.0 * rho);
    Eigen::VectorXd scale(n);
    for (int i = 0; i < n; ++i) scale[i] = omega * level.inv_diag[static_cast<std::size_t>(i)];
    RowMatrix ap = a * tentative;
    RowMatrix p = tentative - RowMatrix(scale.asDiagonal() * ap);
    p.prune(0.0);
    RowMatrix r = p.transpose();
    RowMatrix ac = RowMatrix(r * a) * p;
    RowMatrix act = ac.transpose();
    RowMatrix coarse = 0.5 * (ac + act);  // exactly symmetric, so the cycle is
    coarse.makeCompressed();
    level.a = std::move(a);
    level.p = std::move(p);
    level.r = std::move(r);
    levels_.push_back(std::move(level));
    a = std::move(coarse);
    theta *= 0.5;
  }
}

void AmgHierarchy::cycle(std::size_t l, const double* b, double* x) {
  Level& level = levels_[l];
  const int n = static_cast<int>(level.a.rows());
  if (l + 1 == levels_.size()) {
    for (int i = 0; i < n; ++i) coarse_b_[i] = b[i];
    coarse_x_ = coarse_.solve(coarse_b_);
    for (int i = 0; i < n; ++i) x[i] = coarse_x_[i];
    return;
  }
  std::fill(x, x + n, 0.0);
  gauss_seidel(level.a, level.inv_diag, b, x, true);
  double* res = level.res.data();
  multiply_rows(level.a, x, res);
  for (int i = 0; i < n; ++i) res[i] = b[i] - res[i];
  Level& next = levels_[l + 1];
  multiply_rows(level.r, res, next.b.data());
  cycle(l + 1, next.b.data(), next.x.data());
  multiply_rows(level.p, next.x.data(), res);
  for (int i = 0; i < n; ++i) x[i] += res[i];
  gauss_seidel(level.a, level.inv_diag, b, x, false);
}

void AmgHierarchy::vcycle(const double* b, double* x) { cycle(0, b, x); }

std::vector<int> AmgHierarchy::level_sizes() const {
  std::vector<int> sizes;
  for (const auto& level : levels_) sizes.push_back(static_cast<int>(level.a.rows()));
  return sizes;
}

double AmgHierarchy::operator_complexity() const {
  if (levels_.empty()) return 0.0;
  double total = 0.0;
  for (const auto& level : levels_) total += static_cast<double>(level.a.nonZeros());
  return total / static_cast<double>(levels_.front().a.nonZeros());
}

}  // namespace wflab::solver
