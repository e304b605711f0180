#pragma once
/// @file The fast path: restarted GMRES, right-preconditioned (z_j = P⁻¹ v_j kept, as in flexible
/// GMRES, so the update x += Z y needs no extra preconditioning) with a block preconditioner of
/// the saddle-point system E = [[F, G], [H, 0]] (spec §2.10), where F = blkdiag(A_u, A_v),
/// G = [B1; B2], H = [B1ᵀ, 2B2ᵀ]. Both preconditioners have the block-LU form
///
///   z* = F̃⁻¹ r_u,   z_p = S̃⁻¹ (H z* − r_p),   z_u = z* − F̃⁻¹ G z_p,
///
/// and share S_ref = H D_ref⁻¹ G, the Schur complement of the reference matrix given to analyze()
/// with D = diag(F) (symmetric positive definite; factored once with CHOLMOD and solved with the
/// factor in single precision, cholmod_factor.hpp, or with `schur_solver: amg` approximated by
/// two multigrid V-cycles, amg.hpp):
///
/// - `simple` (SIMPLE): F̃ = D = diag(F) of the current matrix, S̃ = S_ref. Cheap, but its
///   approximation degrades as the time term ρΔxΔy/τ that makes D dominant shrinks against the
///   convective terms (finer grids): the iterations grow from 9 to 25 per transient step between
///   50 x 25 and 400 x 200 cells.
/// - `lsc_ilu0` (the default): F̃ = ILU(0) of the current F (ilu0.hpp), and the least-squares
///   commutator S̃⁻¹ = S_ref⁻¹ (H D_ref⁻¹ F D_ref⁻¹ G) S_ref⁻¹ (Elman, Silvester & Wathen,
///   Finite Elements and Fast Iterative Solvers, 2nd ed., §9.2, with the scaling D_ref as in
///   Elman et al. 2006), which follows the convective part of the true Schur complement
///   H F⁻¹ G. Two Cholesky and two ILU solves per application; 3 to 8 iterations over the same
///   grids (docs/performance.md).
///
/// Optionally (set_final_ratio(), off by default) the forward solve with lsc_ilu0 is flexible
/// GMRES with two preconditioners: an iteration that starts with the residual within that ratio
/// of the target uses the block-triangular P_final = [[D, G], [0, −S_ref]] (one S_ref solve and a
/// product with G: a quarter of the cost of lsc_ilu0's application), the others lsc_ilu0. It
/// meets the same tolerance in fewer full iterations, but stops just below it where a full
/// iteration overshoots it by decades: its solutions differ from a direct solve's 10 x more
/// (2.5e-10 against 2.3e-11 relative after the yaw step), and the powers of AMPC-RTI's replayed
/// inputs drift 2.5e-9 from f1e7234's, so it is not the default (docs/performance.md, issue 28).
/// ILU(0) of F is built only when a full iteration needs it. Transposed solves never use it.
///
/// The preconditioner depends only on the reference and the current matrix, and the choice
/// between the two only on the solve's own residual estimates, never on earlier steps (a run
/// resumed from a checkpoint is bit-identical to an uninterrupted one).
///
/// The Krylov iteration starts from the caller's x (the previous step's solution) and stops at
/// ||b − E x|| <= tol·||b|| (the true residual, checked after each restart cycle). If it does not
/// converge in max_iter iterations, or the preconditioner of the current matrix cannot be built (a
/// zero ILU(0) pivot), the system is solved with KLU instead (recorded in last_stats().fell_back),
/// so every result is a converged one. The Schur complement S_ref is factorized once, in
/// analyze(), from the reference matrix; if that fails (S_ref not positive definite, or a zero
/// ILU(0) pivot of the reference) analyze() throws LinearSolverFailure: there is no KLU
/// fallback for it, choose linear_solver klu for such a case.
#include <memory>
#include <vector>

#include "wflab/solver/amg.hpp"
#include "wflab/solver/cholmod_factor.hpp"
#include "wflab/solver/ilu0.hpp"
#include "wflab/solver/linear_solver.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::solver {

class KluSolver;

class GmresBlockSolver final : public LinearSolver {
 public:
  explicit GmresBlockSolver(const solver::SolverOptions& options);
  ~GmresBlockSolver() override;
  GmresBlockSolver(const GmresBlockSolver&) = delete;
  GmresBlockSolver& operator=(const GmresBlockSolver&) = delete;

  void analyze(const SparseMatrix& pattern, const SaddlePointBlocks& blocks) override;
  /// Records A (which must outlive the following solves); the preconditioner is set up lazily.
  void factorize(const SparseMatrix& a) override;
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  /// GMRES on Aᵀ with the transposed preconditioner (same S_ref factor); x is the initial guess.
  void solve_transposed(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  [[nodiscard]] std::string_view name() const override { return "gmres"; }
  [[nodiscard]] SolveStats last_stats() const override { return stats_; }
  /// Of last_stats().iterations, those with apply_final_preconditioner.
  [[nodiscard]] int last_light_iterations() const { return light_iterations_; }
  /// Builds D⁻¹ for the recorded matrix (and, inside analyze(), S_ref and its Cholesky factor);
  /// solve() calls it when needed; public for benchmarks.
  /// @throws LinearSolverFailure on a zero or non-finite diagonal.
  void build_preconditioner();
  /// z = P⁻¹ r with the block preconditioner (public for benchmarks and tests).
  /// @pre build_preconditioner() was called for the current matrix.
  void apply_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z);
  /// z = P_final⁻¹ r with P_final = [[D, G], [0, −S_ref]] (D = diag(F)), the preconditioner of
  /// the last iterations of a forward lsc_ilu0 solve (public for benchmarks and tests).
  /// @pre build_preconditioner() was called for the current matrix.
  void apply_final_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z);
  /// A forward lsc_ilu0 iteration whose starting residual is at most `ratio` times the target
  /// uses apply_final_preconditioner; 0 (the default) never. 100 was the fastest of 10, 30, 100,
  /// 300 on the paper case's transients (docs/performance.md).
  void set_final_ratio(double ratio) { final_ratio_ = ratio; }
  /// z = P⁻ᵀ r, the transpose of apply_preconditioner (public for tests).
  /// @pre build_preconditioner() was called for the current matrix.
  void apply_transposed_preconditioner(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z);
  /// Whether the preconditioner of the current matrix could be built (false: KLU is used).
  [[nodiscard]] bool preconditioner_ready() const { return preconditioner_ready_; }
  /// Number of nonzeros of the Cholesky factor of the Schur complement (0 with amg).
  [[nodiscard]] long schur_factor_nonzeros() const;
  /// x ≈ S_ref⁻¹ b with the single-precision Cholesky factor (relative error ~1e-6 on the paper
  /// grid), or by two AMG V-cycles (schur_solver: amg). x may alias b.
  void schur_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// The multigrid hierarchy of S_ref (schur_solver: amg; for tests and benchmarks).
  [[nodiscard]] const AmgHierarchy& schur_multigrid() const { return amg_; }
  /// The Cholesky factor of S_ref (schur_solver: cholesky; for tests and benchmarks).
  [[nodiscard]] const CholmodFactor& schur_factor() const { return chol_; }
  /// S_ref, the reference Schur complement (for tests).
  [[nodiscard]] const SparseMatrix& schur_matrix() const { return s_; }

 private:
  /// D⁻¹ and the values of G and H by rows for the recorded matrix (all P_final needs).
  void build_diagonal();
  /// The values of g_ and h_ (by columns: the transposed products) for the recorded matrix.
  void build_column_blocks();
  /// The rest of build_preconditioner(): ILU(0) of F (and, inside analyze(), S_ref).
  void build_velocity_solve();
  void fallback_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool transposed);
  void krylov_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool transposed);
  /// x = S̃⁻¹ b (or S̃⁻ᵀ b) of the LSC preconditioner; x may alias b.
  void lsc_schur_solve(Eigen::VectorXd& bx, bool transposed);
  void precondition(Eigen::Ref<const Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> z, bool transposed);
  void multiply(const SparseMatrix& a, Eigen::Ref<const Eigen::VectorXd> x, Eigen::VectorXd& y, bool transposed);
  using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  /// y = M x for M stored by rows (outer: n + 1 row starts; inner: column indices).
  static void multiply_rows(const int* outer, const int* inner, const double* val, int n,
                            Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y);
  static void multiply_rows(const RowMatrix& m, Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> y);

  double tol_;
  int max_iter_;
  int restart_;
  KrylovPreconditioner kind_;
  SchurSolver schur_kind_;
  int nvel_ = 0;
  int npres_ = 0;
  const SparseMatrix* a_ = nullptr;  // the matrix of the last factorize() (owned by the caller)
  SparseMatrix g_;                   // G = E[vel, pres] (constant pattern)
  SparseMatrix h_;                   // H = E[pres, vel]
  RowMatrix g_rows_;                 // G and H by rows (their forward products)
  RowMatrix h_rows_;
  std::vector<int> g_rows_from_;     // matrix value of each entry of g_rows_
  std::vector<int> h_rows_from_;     // matrix value of each entry of h_rows_
  SparseMatrix s_;                   // reference Schur complement H D_ref⁻¹ G
  Eigen::VectorXd dinv_;             // 1 / diag(F)
  Eigen::VectorXd dref_inv_;         // 1 / diag(F) of the reference matrix (LSC's scaling)
  Ilu0 ilu_;                         // ILU(0) of F (lsc_ilu0)
  CholmodFactor chol_;  // cholesky
  AmgHierarchy amg_;    // amg
  std::unique_ptr<KluSolver> fallback_;
  SparseMatrix reference_;        // the matrix given to analyze(), for the fallback's analysis
  SaddlePointBlocks blocks_;
  bool fallback_analyzed_ = false;  // KLU analyses on the first fallback only
  bool fallback_factorized_ = false;
  bool preconditioner_ready_ = false;
  bool diagonal_ready_ = false;  // build_diagonal() done for the recorded matrix
  bool column_blocks_ready_ = false;  // build_column_blocks() done for it
  bool build_schur_ = false;  // true only while analyze() builds S_ref
  SolveStats stats_;
  int light_iterations_ = 0;
  double final_ratio_ = 0.0;  // set_final_ratio()
  // Assembly plans from the analysed pattern: which value of the matrix feeds which block entry.
  struct SchurTerm {
    int s_slot;   // entry of s_
    int h_slot;   // value of H(p, r) in the matrix
    int g_slot;   // value of G(r, q) in the matrix
    int vel_row;  // r
  };
  std::vector<int> diag_slot_;  // matrix value of F(r, r), r < nvel
  std::vector<int> g_from_;     // matrix value of each entry of g_, in g_'s storage order
  std::vector<int> h_from_;     // matrix value of each entry of h_
  std::vector<SchurTerm> schur_terms_;
  // Krylov workspace, allocated once in analyze().
  Eigen::MatrixXd basis_;
  Eigen::MatrixXd zbasis_;  // P⁻¹ times each basis vector (flexible GMRES storage)
  Eigen::MatrixXd hess_;
  Eigen::VectorXd cs_, sn_, g_rhs_, y_, w_, r_, tmp_u_, tmp_u2_, tmp_u3_, tmp_p_, schur_work_, schur_work2_;
  RowMatrix rows_;               // the recorded matrix by rows (forward products)
  std::vector<int> rows_from_;   // value of rows_ entry k = value rows_from_[k] of the matrix
  bool rows_ready_ = false;      // rows_ holds the values of the recorded matrix
};

}  // namespace wflab::solver
