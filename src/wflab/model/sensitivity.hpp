#pragma once
/// @file The steady-state sensitivity of the turbine powers to the inputs (controllers.md §1.2,
/// [BENCH] Eq. (8)–(9)):
///
///     S = C K⁻¹ B + D,    K = E(X̄) − 𝒜(X̄, q̄; X̄) = ∂F_ss/∂X,    B = ∂b/∂q,    C = ∂P/∂X,    D = ∂P/∂q,
///
/// evaluated at a point (X̄, q̄) that need not be steady ("sequential linearisation"). S is
/// N × 2N: columns 0..N−1 per unit C'_T, N..2N−1 per **radian** of yaw (a controller converts
/// to degrees, controllers.md §0.2). At a steady state of q̄ it is the implicit-function-theorem
/// derivative ∇h(q̄) of the steady input→power map (checked against brute-force steady states
/// in tests/physics/test_sfo_sensitivity.cpp).
///
/// Two ways to get what a gradient method needs (controllers.md §1.2):
/// * forward: K Z = B (2N right-hand sides, one blocked solve), S = C Z + D;
/// * adjoint: Kᵀ λ = Cᵀ w (one transposed solve), Sᵀ w = Bᵀ λ + Dᵀ w.
///
/// K is factorized with KLU. The first K given to linearize() is the reference: its symbolic
/// analysis and pivot sequence are chosen once and every later K is refactored with them
/// (KluSolver, reuse_pivots), so a result depends only on the reference and the current point,
/// never on the points in between. The ordering is UMFPACK's unsymmetric one, unscaled
/// (KluOptions; measured in bench/micro/sfo_benchmark.cpp: a refactor of the paper case's K
/// takes ~2.4 ms instead of ~3.8 ms with KLU's defaults).
#include <Eigen/Core>
#include <memory>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::solver {
class KluSolver;
}

namespace wflab::model {

class WindFarmModel;

/// Which power Jacobians C, D enter S (controllers.md §0.3).
enum class OutputJacobian {
  /// The exact Jacobians of the plant's power P_t = c_p ½ρA C'_T (1/n_t) Σ_J (cos γ_t U_J)³.
  exact,
  /// The author's surrogate ([SFO-code]) P_t ≈ c_p ½ρA C'_T (ū_t cos γ_t)³, ū_t the rotor mean
  /// of u: C has entries only on the rotor u cells, 3 c_p ½ρA C'_T ū_t² cos³γ_t / n_t, and
  /// D = (P̃_t / C'_T, −3 tan γ_t P̃_t) with P̃ the surrogate power.
  simplified,
};

/// How often K is factorized for adjoint solves (an extension, not in controllers.md).
struct AdjointRefinement {
  /// 1: every linearize() factorizes its K (exact, history-free: the default). R > 1: K is
  /// factorized at every R-th linearize(); in between adjoint() solves Kᵀλ = Cᵀw by iterative
  /// refinement, λ ← λ + K_f⁻ᵀ (Cᵀw − Kᵀλ) with the last factorized K_f, warm-started from the
  /// previous λ, until ‖Cᵀw − Kᵀλ‖ <= tol ‖Cᵀw‖; if that takes more than max_steps the current
  /// K is factorized and solved directly (and becomes K_f). The result then depends on the
  /// previous calls, at the level of tol (deterministic: a rerun repeats it bit for bit).
  /// forward() always factorizes the current K.
  int refactor_every = 1;
  double tol = 1e-12;
  int max_steps = 25;
};

/// S = C K⁻¹ B + D for one case: owns the Linearization and the factorization of K.
/// Not thread-safe; holds no flow state.
class SteadySensitivity {
 public:
  /// For the grid, parameters and rotor cells of `model` (the controller's own instance; only
  /// its geometry is used, it is never stepped).
  /// `terms`: which derivative terms K keeps (exact by default; DerivativeTerms::wfsim_linear()
  /// for WFSim's approximate linearisation, then S is that approximation, not ∇h).
  explicit SteadySensitivity(const WindFarmModel& model, OutputJacobian output = OutputJacobian::exact,
                             const AdjointRefinement& refinement = {}, const DerivativeTerms& terms = {});
  ~SteadySensitivity();
  SteadySensitivity(const SteadySensitivity&) = delete;
  SteadySensitivity& operator=(const SteadySensitivity&) = delete;

  [[nodiscard]] int num_turbines() const noexcept { return lin_.num_turbines(); }
  [[nodiscard]] OutputJacobian output_jacobian() const noexcept { return output_; }

  /// Assembles K, B, C, D at (at, commands) and factorizes K (the first call also analyses K
  /// and fixes the pivots, see the file comment). `at` must be ghost-consistent with at.x
  /// (a state from WindFarmModel::step or state_from_vector).
  /// @throws solver::LinearSolverFailure if K is singular.
  void linearize(const FlowState& at, const TurbineCommands& commands);

  /// Chooses K's orderings and pivot sequence (KluSolver::analyze: one UMFPACK and one KLU
  /// factorization) from the K at (at, commands), so that the first linearize() only refactors
  /// its own K with them (a controller's start, not its first update; SFO calls it from reset()
  /// with uniform flow). Without it the first linearize() does this with its own K.
  /// @throws solver::LinearSolverFailure if that K is singular.
  void prepare(const FlowState& at, const TurbineCommands& commands);

  /// S (N × 2N, yaw per radian) at the last linearize() point: one blocked solve with 2N
  /// right-hand sides. @pre linearize() was called. @throws solver::LinearSolverFailure.
  const Eigen::MatrixXd& forward();
  /// Sᵀ w (2N, yaw per radian) at the last linearize() point: one transposed solve.
  /// @pre linearize() was called, w.size() == N. @throws solver::LinearSolverFailure.
  const Eigen::VectorXd& adjoint(const Eigen::VectorXd& w);

  /// The thrust's sensitivity S_F = C_F K⁻¹ B + D_F (N × 2N, yaw per radian; C_F, D_F of
  /// Linearization::assemble_thrust_jacobians) at the last linearize() point, whose K it uses:
  /// call linearize_thrust() with the same point first.
  void linearize_thrust(const FlowState& at, const TurbineCommands& commands);
  /// S_F after forward() (reuses its K⁻¹ B). @pre forward() and linearize_thrust() at this point.
  const Eigen::MatrixXd& thrust_forward();
  /// S_Fᵀ w (2N, yaw per radian): one transposed solve with this point's K (factorized if it was
  /// not). @pre linearize_thrust() at this point, w.size() == N. @throws solver::LinearSolverFailure.
  const Eigen::VectorXd& thrust_adjoint(const Eigen::VectorXd& w);

  /// Right-hand sides solved with K or Kᵀ (or a refinement's K_f⁻ᵀ) since the last linearize()
  /// (forward: 2N, adjoint: 1, or the number of refinement steps).
  [[nodiscard]] int linear_solves() const noexcept { return solves_; }
  /// Whether the last linearize() (or a solve since) factorized its K.
  [[nodiscard]] bool factorized() const noexcept { return current_factorized_; }

  /// The pieces at the last linearize() point: K, B (yaw per radian), and the C, D in use
  /// (exact or simplified).
  [[nodiscard]] const solver::SparseMatrix& steady_jacobian() const noexcept { return lin_.steady_jacobian(); }
  [[nodiscard]] const solver::SparseMatrix& input_matrix() const noexcept { return lin_.input_matrix(); }
  [[nodiscard]] const solver::SparseMatrix& output_state_jacobian() const noexcept;
  [[nodiscard]] const Eigen::MatrixXd& output_input_jacobian() const noexcept;

 private:
  void assemble_simplified_outputs(const FlowState& at, const TurbineCommands& commands);
  void factorize_current();
  /// Iterative refinement of lambda_ for Kᵀλ = rhs_ with the last factorization; false if it
  /// did not converge in refinement_.max_steps.
  bool refine_adjoint();

  Linearization lin_;
  OutputJacobian output_;
  std::vector<RotorCells> rotors_;
  std::vector<int> rotor_u_unknowns_;  // u unknowns of the rotor cells, turbine by turbine
  std::vector<double> power_coefficient_;  // c_p ½ρA [kg/m] of each turbine
  std::unique_ptr<solver::KluSolver> klu_;
  AdjointRefinement refinement_;
  bool analyzed_ = false;
  bool linearized_ = false;
  bool current_factorized_ = false;  // the factorization is of the current K
  bool have_lambda_ = false;         // lambda_ holds a previous adjoint solution (warm start)
  int factor_age_ = 0;               // linearize() calls since the factorization in use
  int solves_ = 0;
  solver::SparseMatrix c_simplified_;  // N × n, pattern = rotor u cells
  Eigen::MatrixXd d_simplified_;       // N × 2N
  Eigen::MatrixXd z_;                  // K⁻¹ B (n × 2N)
  Eigen::MatrixXd s_;                  // S (N × 2N)
  Eigen::VectorXd rhs_;                // Cᵀ w (n)
  Eigen::VectorXd lambda_;             // K⁻ᵀ Cᵀ w (n)
  Eigen::VectorXd residual_;           // refinement scratch (n)
  Eigen::VectorXd correction_;         // refinement scratch (n)
  Eigen::VectorXd stw_;                // Sᵀ w (2N)
  bool thrust_linearized_ = false;     // linearize_thrust() since the last linearize()
  bool forward_done_ = false;          // z_ holds K⁻¹ B of the current K
  Eigen::MatrixXd s_thrust_;           // S_F (N × 2N)
  Eigen::VectorXd lambda_thrust_;      // K⁻ᵀ C_Fᵀ w (n)
  Eigen::VectorXd stw_thrust_;         // S_Fᵀ w (2N)
};

}  // namespace wflab::model
