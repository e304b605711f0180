#include "wflab/solver/gmres_block_solver.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wflab/solver/klu_solver.hpp"

namespace wflab::solver {

namespace {
// Position of entry (row, col) in a compressed-column matrix, or -1.
int find_slot(const SparseMatrix& m, int row, int col) {
  const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
  const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) return -1;
  return static_cast<int>(it - m.innerIndexPtr());
}
}  // namespace

GmresBlockSolver::GmresBlockSolver(const solver::SolverOptions& options)
    : tol_(options.krylov_rel_tol),
      max_iter_(options.krylov_max_iter),
      restart_(options.krylov_restart),
      kind_(options.krylov_preconditioner),
      schur_kind_(options.schur_solver),
      fallback_(std::make_unique<KluSolver>()) {}

GmresBlockSolver::~GmresBlockSolver() = default;

void GmresBlockSolver::analyze(const SparseMatrix& reference, const SaddlePointBlocks& blocks) {
  const SparseMatrix& pattern = reference;
  nvel_ = blocks.n_velocity;
  npres_ = blocks.n_pressure;
  const int n = nvel_ + npres_;
  if (pattern.rows() != n || pattern.cols() != n)
    throw LinearSolverFailure("gmres: block sizes do not match the matrix");

  diag_slot_.assign(static_cast<std::size_t>(nvel_), -1);
  using Triplet = Eigen::Triplet<double, int>;
  std::vector<Triplet> g_trip;
  std::vector<Triplet> h_trip;
  for (int c = 0; c < n; ++c) {
    for (int k = pattern.outerIndexPtr()[c]; k < pattern.outerIndexPtr()[c + 1]; ++k) {
      const int r = pattern.innerIndexPtr()[k];
      if (r < nvel_ && c == r) diag_slot_[r] = k;
      if (r < nvel_ && c >= nvel_) g_trip.emplace_back(r, c - nvel_, 1.0);
      if (r >= nvel_ && c < nvel_) h_trip.emplace_back(r - nvel_, c, 1.0);
      if (r >= nvel_ && c >= nvel_)
        throw LinearSolverFailure("gmres: the pressure block of the matrix must be empty");
    }
  }
  for (int r = 0; r < nvel_; ++r)
    if (diag_slot_[r] < 0) throw LinearSolverFailure("gmres: velocity row without a diagonal");

  g_.resize(nvel_, npres_);
  g_.setFromTriplets(g_trip.begin(), g_trip.end());
  h_.resize(npres_, nvel_);
  h_.setFromTriplets(h_trip.begin(), h_trip.end());
  g_from_.clear();
  for (int q = 0; q < npres_; ++q)
    for (int k = g_.outerIndexPtr()[q]; k < g_.outerIndexPtr()[q + 1]; ++k)
      g_from_.push_back(find_slot(pattern, g_.innerIndexPtr()[k], q + nvel_));
  h_from_.clear();
  for (int r = 0; r < nvel_; ++r)
    for (int k = h_.outerIndexPtr()[r]; k < h_.outerIndexPtr()[r + 1]; ++k)
      h_from_.push_back(find_slot(pattern, h_.innerIndexPtr()[k] + nvel_, r));

  // S = H D⁻¹ G: pattern and the list of products feeding each entry.
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> g_rows = g_;  // G by rows
  std::vector<Triplet> s_trip;
  struct Raw {
    int p, q, h_slot, g_slot, r;
  };
  std::vector<Raw> raw;
  for (int r = 0; r < nvel_; ++r) {
    for (int kh = h_.outerIndexPtr()[r]; kh < h_.outerIndexPtr()[r + 1]; ++kh) {
      const int p = h_.innerIndexPtr()[kh];
      for (Eigen::SparseMatrix<double, Eigen::RowMajor, int>::InnerIterator it(g_rows, r); it; ++it) {
        const int q = static_cast<int>(it.col());
        s_trip.emplace_back(p, q, 1.0);
        raw.push_back({p, q, find_slot(pattern, p + nvel_, r), find_slot(pattern, r, q + nvel_), r});
      }
    }
  }
  // G and H by rows as well, for their forward products in the preconditioners (gathers).
  g_rows_ = g_;
  h_rows_ = h_;
  auto row_slots = [&](const RowMatrix& m, int row_offset, int col_offset) {
    std::vector<int> from;
    for (int r = 0; r < m.rows(); ++r)
      for (int k = m.outerIndexPtr()[r]; k < m.outerIndexPtr()[r + 1]; ++k)
        from.push_back(find_slot(pattern, r + row_offset, m.innerIndexPtr()[k] + col_offset));
    return from;
  };
  g_rows_from_ = row_slots(g_rows_, 0, nvel_);
  h_rows_from_ = row_slots(h_rows_, nvel_, 0);
  s_.resize(npres_, npres_);
  s_.setFromTriplets(s_trip.begin(), s_trip.end());
  schur_terms_.clear();
  schur_terms_.reserve(raw.size());
  for (const auto& t : raw) schur_terms_.push_back({find_slot(s_, t.p, t.q), t.h_slot, t.g_slot, t.r});
  if (schur_kind_ == SchurSolver::cholesky) chol_.analyze(s_);
  if (kind_ == KrylovPreconditioner::lsc_ilu0) ilu_.analyze(pattern, nvel_);

  // KLU's analysis (an UMFPACK ordering and a reference factorization, seconds on large grids)
  // waits until a solve falls back, which most runs never do.
  reference_ = pattern;
  blocks_ = blocks;
  fallback_analyzed_ = false;
  fallback_factorized_ = false;

  // The matrix by rows for E x (a row-wise product gathers; the column-wise one scatters and was
  // a quarter slower): the pattern once, and where each value comes from.
  rows_ = pattern;
  rows_from_.resize(static_cast<std::size_t>(rows_.nonZeros()));
  for (int r = 0; r < n; ++r)
    for (int k = rows_.outerIndexPtr()[r]; k < rows_.outerIndexPtr()[r + 1]; ++k)
      rows_from_[static_cast<std::size_t>(k)] = find_slot(pattern, r, rows_.innerIndexPtr()[k]);

  const int m = std::max(2, restart_);
  basis_.resize(n, m + 1);
  zbasis_.resize(n, m);
  hess_.resize(m + 1, m);
  cs_.resize(m);
  sn_.resize(m);
  g_rhs_.resize(m + 1);
  y_.resize(m);
  w_.resize(n);
  r_.resize(n);
  tmp_u_.resize(nvel_);
  tmp_u2_.resize(nvel_);
  tmp_u3_.resize(nvel_);
  tmp_p_.resize(npres_);
  dinv_.resize(nvel_);
  a_ = &pattern;
  build_schur_ = true;
  build_preconditioner();
  build_schur_ = false;
  if (!preconditioner_ready_)
    throw LinearSolverFailure("gmres: no preconditioner for the reference matrix (Schur complement not positive "
                              "definite, or a zero ILU(0) pivot)");
}

void GmresBlockSolver::factorize(const SparseMatrix& a) {
  // Only record the matrix: the preconditioner is built in solve(), and only if the initial
  // guess does not already meet the tolerance (at a steady state it does). The result of a
  // solve thus depends on (A, b, x0) alone, never on earlier steps.
  a_ = &a;
  fallback_factorized_ = false;
  preconditioner_ready_ = false;
  diagonal_ready_ = false;
  column_blocks_ready_ = false;
  rows_ready_ = false;
}

void GmresBlockSolver::build_preconditioner() {
  build_diagonal();
  build_column_blocks();
  build_velocity_solve();
}

void GmresBlockSolver::build_column_blocks() {
  const double* av = a_->valuePtr();
  for (std::size_t k = 0; k < g_from_.size(); ++k) g_.valuePtr()[k] = av[g_from_[k]];
  for (std::size_t k = 0; k < h_from_.size(); ++k) h_.valuePtr()[k] = av[h_from_[k]];
  column_blocks_ready_ = true;
}

void GmresBlockSolver::build_diagonal() {
  const SparseMatrix& a = *a_;
  const double* av = a.valuePtr();
  for (int r = 0; r < nvel_; ++r) {
    const double d = av[diag_slot_[r]];
    if (!(std::abs(d) > 0) || !std::isfinite(d))
      throw LinearSolverFailure("gmres: zero or non-finite diagonal in velocity row " +
                                std::to_string(r));
    dinv_[r] = 1.0 / d;
  }
  for (std::size_t k = 0; k < g_rows_from_.size(); ++k) g_rows_.valuePtr()[k] = av[g_rows_from_[k]];
  for (std::size_t k = 0; k < h_rows_from_.size(); ++k) h_rows_.valuePtr()[k] = av[h_rows_from_[k]];
  diagonal_ready_ = true;
}

void GmresBlockSolver::build_velocity_solve() {
  const SparseMatrix& a = *a_;
  const double* av = a.valuePtr();
  if (kind_ == KrylovPreconditioner::lsc_ilu0 && !ilu_.factor(a)) {  // a zero pivot: KLU instead
    preconditioner_ready_ = false;
    return;
  }
  if (!build_schur_) {
    preconditioner_ready_ = true;
    return;
  }
  dref_inv_ = dinv_;
  double* sv = s_.valuePtr();
  std::fill(sv, sv + s_.nonZeros(), 0.0);
  for (const auto& t : schur_terms_) sv[t.s_slot] += av[t.h_slot] * dinv_[t.vel_row] * av[t.g_slot];
  schur_work_.resize(npres_);
  schur_work2_.resize(npres_);
  preconditioner_ready_ = schur_kind_ == SchurSolver::amg ? amg_.build(s_) : chol_.factorize(s_);
}

void GmresBlockSolver::schur_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (schur_kind_ == SchurSolver::cholesky) {
    chol_.solve(b.data(), x.data());
    return;
  }
  // Two V-cycles, x1 = M⁻¹ b, x = x1 + M⁻¹ (b − S x1): the error factor squared (0.36 → 0.13 per
  // solve on S_ref). One cycle needed 12–20 GMRES iterations per step, two 8–12, against 3–8
  // with the exact factor (docs/performance.md).
  amg_.vcycle(b.data(), schur_work_.data());
  schur_work2_.noalias() = s_ * schur_work_;
  schur_work2_ = b - schur_work2_;
  x = schur_work_;
  amg_.vcycle(schur_work2_.data(), schur_work_.data());
  x += schur_work_;
}

void GmresBlockSolver::lsc_schur_solve(Eigen::VectorXd& bx, bool transposed) {
  // S̃⁻¹ = S_ref⁻¹ H D_ref⁻¹ F D_ref⁻¹ G S_ref⁻¹; its transpose exchanges G and H and takes Fᵀ
  // (S_ref's factor is symmetric).
  schur_solve(bx, bx);
  if (transposed)
    tmp_u2_.noalias() = h_.transpose() * bx;
  else
    multiply_rows(g_rows_, bx, tmp_u2_);
  tmp_u2_.array() *= dref_inv_.array();
  if (transposed)
    ilu_.multiply_transposed(tmp_u2_.data(), tmp_u3_.data());
  else
    ilu_.multiply(tmp_u2_.data(), tmp_u3_.data());
  tmp_u3_.array() *= dref_inv_.array();
  if (transposed)
    bx.noalias() = g_.transpose() * tmp_u3_;
  else
    multiply_rows(h_rows_, tmp_u3_, bx);
  schur_solve(bx, bx);
}

void GmresBlockSolver::apply_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z) {
  if (kind_ == KrylovPreconditioner::simple) {
    tmp_u_ = dinv_.cwiseProduct(r.head(nvel_));
    multiply_rows(h_rows_, tmp_u_, tmp_p_);
    tmp_p_ -= r.tail(npres_);
    schur_solve(tmp_p_, tmp_p_);
    z.tail(npres_) = tmp_p_;
    multiply_rows(g_rows_, z.tail(npres_), z.head(nvel_));
    z.head(nvel_) = tmp_u_ - dinv_.cwiseProduct(z.head(nvel_));
    return;
  }
  ilu_.solve(r.data(), tmp_u_.data());  // z* = F̃⁻¹ r_u
  multiply_rows(h_rows_, tmp_u_, tmp_p_);
  tmp_p_ -= r.tail(npres_);
  lsc_schur_solve(tmp_p_, false);  // z_p
  z.tail(npres_) = tmp_p_;
  multiply_rows(g_rows_, tmp_p_, tmp_u2_);
  ilu_.solve(tmp_u2_.data(), tmp_u2_.data());
  z.head(nvel_) = tmp_u_ - tmp_u2_;
}

void GmresBlockSolver::apply_final_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z) {
  // P = [[D, G], [0, −S_ref]]: z_p = −S_ref⁻¹ r_p, z_u = D⁻¹ (r_u − G z_p).
  tmp_p_ = -r.tail(npres_);
  schur_solve(tmp_p_, tmp_p_);
  z.tail(npres_) = tmp_p_;
  multiply_rows(g_rows_, tmp_p_, tmp_u_);
  z.head(nvel_) = dinv_.cwiseProduct(r.head(nvel_) - tmp_u_);
}

void GmresBlockSolver::apply_transposed_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z) {
  if (kind_ == KrylovPreconditioner::simple) {
    // Pᵀ = [[D, Hᵀ], [Gᵀ, 0]]: the same SIMPLE steps with G and H exchanged; its Schur complement
    // Gᵀ D⁻¹ Hᵀ = (H D⁻¹ G)ᵀ is S_ref again (symmetric), so the one Cholesky factor serves both.
    tmp_u_ = dinv_.cwiseProduct(r.head(nvel_));
    tmp_p_.noalias() = g_.transpose() * tmp_u_;
    tmp_p_ -= r.tail(npres_);
    schur_solve(tmp_p_, tmp_p_);
    z.tail(npres_) = tmp_p_;
    z.head(nvel_).noalias() = h_.transpose() * z.tail(npres_);
    z.head(nvel_) = tmp_u_ - dinv_.cwiseProduct(z.head(nvel_));
    return;
  }
  // P⁻¹ = A3 A2 A1 with A1 r = (F̃⁻¹ r_u, H F̃⁻¹ r_u − r_p), A2 = diag(I, S̃⁻¹) and
  // A3 (z*, z_p) = (z* − F̃⁻¹ G z_p, z_p); so P⁻ᵀ r = A1ᵀ A2ᵀ A3ᵀ r:
  //   a_p = r_p − Gᵀ F̃⁻ᵀ r_u,   b_p = S̃⁻ᵀ a_p,   z_u = F̃⁻ᵀ (r_u + Hᵀ b_p),   z_p = −b_p.
  ilu_.solve_transposed(r.data(), tmp_u_.data());
  tmp_p_.noalias() = g_.transpose() * tmp_u_;
  tmp_p_ = r.tail(npres_) - tmp_p_;
  lsc_schur_solve(tmp_p_, true);
  tmp_u2_.noalias() = h_.transpose() * tmp_p_;
  tmp_u2_ += r.head(nvel_);
  ilu_.solve_transposed(tmp_u2_.data(), tmp_u2_.data());
  z.head(nvel_) = tmp_u2_;
  z.tail(npres_) = -tmp_p_;
}

void GmresBlockSolver::precondition(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z, bool transposed) {
  if (transposed)
    apply_transposed_preconditioner(r, z);
  else
    apply_preconditioner(r, z);
}

void GmresBlockSolver::multiply(const SparseMatrix& a, Eigen::Ref<const Eigen::VectorXd> x, Eigen::VectorXd& y, bool transposed) {
  if (transposed)  // column-major storage of a is the row-major storage of aᵀ
    multiply_rows(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), static_cast<int>(a.cols()), x, y);
  else  // the copy by rows of a (krylov_solve fills it)
    multiply_rows(rows_, x, y);
}

void GmresBlockSolver::multiply_rows(const RowMatrix& m, Eigen::Ref<const Eigen::VectorXd> x,
                                     Eigen::Ref<Eigen::VectorXd> y) {
  multiply_rows(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), static_cast<int>(m.rows()), x, y);
}

void GmresBlockSolver::multiply_rows(const int* outer, const int* inner, const double* val, int n,
                                     Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y) {
  // Row-wise with two partial sums per row (rows hold 4–7 entries here; one running sum, as in
  // Eigen's product, chains them on the add latency).
  const double* xv = x.data();
  double* yv = y.data();
  for (int r = 0; r < n; ++r) {
    double s0 = 0.0, s1 = 0.0;
    int k = outer[r];
    const int end = outer[r + 1];
    for (; k + 1 < end; k += 2) {
      s0 += val[k] * xv[inner[k]];
      s1 += val[k + 1] * xv[inner[k + 1]];
    }
    if (k < end) s0 += val[k] * xv[inner[k]];
    yv[r] = s0 + s1;
  }
}

long GmresBlockSolver::schur_factor_nonzeros() const {
  return schur_kind_ == SchurSolver::amg ? 0 : chol_.factor_nonzeros();
}

void GmresBlockSolver::fallback_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool transposed) {
  if (!fallback_analyzed_) {
    fallback_->analyze(reference_, blocks_);
    fallback_analyzed_ = true;
  }
  if (!fallback_factorized_) {
    fallback_->factorize(*a_);
    fallback_factorized_ = true;
  }
  if (transposed)
    fallback_->solve_transposed(b, x);
  else
    fallback_->solve(b, x);
}

void GmresBlockSolver::krylov_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool transposed) {
  stats_ = {};
  light_iterations_ = 0;
  const SparseMatrix& a = *a_;
  const int n = nvel_ + npres_;
  if (x.size() != n) x.setZero(n);
  const double bnorm = b.norm();
  if (bnorm == 0.0) {
    x.setZero();
    return;
  }
  const double target = tol_ * bnorm;
  const int m = static_cast<int>(hess_.cols());
  if (!transposed && !rows_ready_) {
    const double* av = a.valuePtr();
    double* rv = rows_.valuePtr();
    for (std::size_t k = 0; k < rows_from_.size(); ++k) rv[k] = av[rows_from_[k]];
    rows_ready_ = true;
  }

  multiply(a, x, r_, transposed);
  r_ = b - r_;
  double beta = r_.norm();
  int total = 0;
  int light = 0;
  // The last decades of a solve with lsc_ilu0 (forward), if set_final_ratio() enabled it: an
  // iteration that starts within final_ratio_ of the target uses the block-triangular preconditioner (one S_ref solve, no
  // F̃ solve), which brings it there as well in most steps: after the full iterations, the
  // Krylov space already holds the slow directions. The choice depends only on the residual
  // estimates, so a solve still depends on (A, b, x0) alone.
  const bool mixed = !transposed && kind_ == KrylovPreconditioner::lsc_ilu0;
  const double light_above = mixed ? final_ratio_ * target : 0.0;
  if (beta > target && !diagonal_ready_) build_diagonal();
  if (beta > target && transposed && !column_blocks_ready_) build_column_blocks();  // Gᵀ, Hᵀ products
  while (beta > target && total < max_iter_) {
    basis_.col(0) = r_ / beta;
    g_rhs_.setZero();
    g_rhs_[0] = beta;
    int used = 0;
    for (int j = 0; j < m && total < max_iter_; ++j) {
      // Flexible form: keep z_j = P⁻¹ v_j, so the update below needs no further preconditioning
      // (the same iterates as right-preconditioned GMRES with a fixed P).
      if (std::abs(g_rhs_[j]) <= light_above) {
        apply_final_preconditioner(basis_.col(j), zbasis_.col(j));
        ++light;
      } else {
        if (!preconditioner_ready_) {
          build_velocity_solve();
          if (!preconditioner_ready_) {  // a zero ILU(0) pivot: direct path
            fallback_solve(b, x, transposed);
            stats_.iterations = total;
            light_iterations_ = light;
            stats_.fell_back = true;
            return;
          }
        }
        precondition(basis_.col(j), zbasis_.col(j), transposed);
      }
      multiply(a, zbasis_.col(j), w_, transposed);
      for (int i = 0; i <= j; ++i) {  // modified Gram–Schmidt
        const double hij = w_.dot(basis_.col(i));
        hess_(i, j) = hij;
        w_ -= hij * basis_.col(i);
      }
      const double hnext = w_.norm();
      hess_(j + 1, j) = hnext;
      if (hnext > 0) basis_.col(j + 1) = w_ / hnext;
      for (int i = 0; i < j; ++i) {  // previous Givens rotations
        const double t = cs_[i] * hess_(i, j) + sn_[i] * hess_(i + 1, j);
        hess_(i + 1, j) = -sn_[i] * hess_(i, j) + cs_[i] * hess_(i + 1, j);
        hess_(i, j) = t;
      }
      const double den = std::hypot(hess_(j, j), hess_(j + 1, j));
      cs_[j] = hess_(j, j) / den;
      sn_[j] = hess_(j + 1, j) / den;
      hess_(j, j) = den;
      hess_(j + 1, j) = 0.0;
      g_rhs_[j + 1] = -sn_[j] * g_rhs_[j];
      g_rhs_[j] = cs_[j] * g_rhs_[j];
      ++total;
      used = j + 1;
      if (std::abs(g_rhs_[j + 1]) <= target || hnext == 0.0) break;
    }
    // y = R⁻¹ g, then x += P⁻¹ V y = Z y.
    for (int i = used - 1; i >= 0; --i) {
      double s = g_rhs_[i];
      for (int k = i + 1; k < used; ++k) s -= hess_(i, k) * y_[k];
      y_[i] = s / hess_(i, i);
    }
    x.noalias() += zbasis_.leftCols(used) * y_.head(used);
    multiply(a, x, r_, transposed);
  r_ = b - r_;
    beta = r_.norm();
  }
  stats_.iterations = total;
  light_iterations_ = light;
  stats_.rel_residual = beta / bnorm;
  if (!(beta <= target)) {  // includes NaN
    fallback_solve(b, x, transposed);
    stats_.fell_back = true;
  }
}

void GmresBlockSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) { krylov_solve(b, x, false); }

void GmresBlockSolver::solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) { krylov_solve(b, x, true); }

}  // namespace wflab::solver
