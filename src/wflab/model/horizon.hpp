#pragma once
/// @file Prediction over a horizon and the adjoint gradient of the cumulative farm power
/// (controllers.md §2.1–2.2), with the controller's own model instance.
///
///   X_0 = X̂,  E(X_j) X_{j+1} = A X_j + b(X_j, q_j),   𝒥(Q) = Σ_{j=0}^{Np-1} Σ_i P_i(X_j, q_j)
///
/// Adjoint (one transposed solve per step), with 𝒜_j = 𝒜(X_j, q_j; Y = X_{j+1}) (eq. 0.4):
///   ψ_{Np} = 0;  E(X_{j-1})ᵀ ψ_j = C_jᵀ 1 + 𝒜_jᵀ ψ_{j+1},  j = Np-1 .. 1;
///   ∂𝒥/∂q_j = D_jᵀ 1 + B_jᵀ ψ_{j+1},  j = 0 .. Np-1.
#include <span>
#include <vector>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::model {

/// Variants of the adjoint (controllers.md §2.2).
struct AdjointOptions {
  /// J_E at Y = X_{j+1} (exact gradient of the discrete map) or at Y = X_j (WFSim's cheaper
  /// linearisation; exact only to O(|X_{j+1} - X_j|)).
  bool convective_jacobian_at_next_state = true;
  /// false: the exact recursion above. true: the paper author's pairing of the power derivative
  /// at the state entering the step, C_{j-1}ᵀ 1, with 𝒜_j (a one-step index shift; for
  /// reproducing the author's numbers only).
  bool author_indexing = false;
};

class HorizonPredictor {
 public:
  HorizonPredictor(const ModelParams& params, const solver::SolverOptions& options);

  [[nodiscard]] std::size_t num_turbines() const { return model_.num_turbines(); }
  [[nodiscard]] const WindFarmModel& model() const { return model_; }

  /// WFSim's relaxation of the first step with one iteration, α = 1 − 0.9^1 (wfsim-model.md §5.2
  /// item 5): X_1 = (1 − α) X_0 + α X*_1, X*_1 the solve's solution.
  static constexpr double kWfsimFirstStepRelaxation = 1.0 - 0.9;
  /// on: the first step of every prediction is the model's own relaxed first step, as when each
  /// prediction is a fresh WFSim run (controllers.md §2.3a item 4); off (the default): never
  /// relaxed. gradient() differentiates the relaxed step (∂X_1/∂q_0 = α E(X_0)⁻¹ B_0).
  /// @throws ConfigError with `on` unless the model's first step is one relaxed iteration
  /// (start_uniform, max_it = 1), the only first step whose gradient this class knows.
  void set_first_step_relaxation(bool on);
  /// α of the first step of every prediction (1: not relaxed).
  [[nodiscard]] double first_step_relaxation() const noexcept { return relax_first_; }

  /// A terminal reward added to 𝒥 by simulate() and to ∂𝒥/∂q_{Np−1} by gradient() (beyond
  /// [BENCH], which has none; issue 10 item 4): T(Q) = w · sᵀ (q_{Np−1} − q_ref), s per unit C'_T
  /// and per radian of yaw [W], w in steps. With s = Sᵀ1, SFO's steady sensitivity at a predicted
  /// terminal state, and q_ref that prediction's last input, T is the first-order change of the
  /// steady power of holding the last input, counted w times (sequential linearisation: s and
  /// q_ref stay fixed until the next call).
  void set_terminal_reward(double weight, const Eigen::VectorXd& slope, const TurbineCommands& q_ref);
  void clear_terminal_reward() { terminal_weight_ = 0; }
  /// X_{Np−1} of the last simulate(store = true).
  [[nodiscard]] const FlowState& terminal_state() const;

  /// 𝒥(Q) [W·step] from x0 over Q.size() steps. Needs Q.size() - 1 linear solves (the last
  /// state's power needs no solve). With store = true the trajectory X_0..X_{Np-1} is kept for
  /// gradient(). The first step of a state that has never been stepped is not relaxed by the
  /// model here (unlike the plant's very first step, spec §5.2): predictions start from developed
  /// flows; set_first_step_relaxation() relaxes the first step of every prediction instead.
  /// guesses (optional, >= Q.size() - 1 entries): a reference trajectory G_1..G_{Np-1} (e.g. a
  /// neighbouring prediction) for the initial guesses of the solves; only the iterative backend
  /// uses them, and the result is a converged solve either way. With `shifted` the guess of
  /// X_{j+1} is G_{j+1} + (X_j − G_j) (G_0 = x0): the reference moved by this trajectory's
  /// current offset from it, which for a nearby input sequence is far closer than G_{j+1}; from
  /// j = 2 on the offset d_j = X_j − G_j is extrapolated one step, G_{j+1} + 2 d_j − d_{j−1}
  /// (issue 17: the offset changes smoothly along the horizon; unless
  /// set_offset_extrapolation(false)).
  /// solutions() afterwards holds X_1..X_{Np-1} of this simulation.
  /// With stop_at_reversal, the simulation ends at the first state whose rotor flow is reversed
  /// (min_rotor_velocity() <= 0 then; the returned sum and solutions() are partial, for a plan the
  /// caller rejects; nothing is stored for gradient()).
  /// @throws NumericalError from the model.
  double simulate(const FlowState& x0, std::span<const TurbineCommands> q, bool store,
                  const std::vector<Eigen::VectorXd>* guesses = nullptr, bool shifted = false,
                  bool stop_at_reversal = false);
  /// Shifted guesses with (true, the default) or without the extrapolation of the offset (for
  /// comparisons). Only the Krylov work depends on it, not the (converged) result.
  void set_offset_extrapolation(bool on) noexcept { extrapolate_offset_ = on; }
  /// The smallest rotor-averaged streamwise velocity of any turbine over the states X_0..X_{Np-1}
  /// of the last simulate() [m/s]; <= 0 means the prediction reverses the flow through a rotor.
  [[nodiscard]] double min_rotor_velocity() const noexcept { return min_rotor_u_; }
  /// The solutions of the last simulate(): solutions()[j] = X_{j+1}.
  [[nodiscard]] const std::vector<Eigen::VectorXd>& solutions() const { return solutions_; }

  /// ∂𝒥/∂q_j for the trajectory of the last simulate(store = true) with the same Q:
  /// grad[j] = (∂/∂C'_T,1..N, ∂/∂yaw_1..N [per rad]).
  /// helper (optional, another predictor of the same model, idle meanwhile): assembles the terms
  /// of the recursion that do not depend on ψ (B_j, 𝒜_j, C_jᵀ1, D_jᵀ1) on a second thread, a few
  /// steps ahead of the sweep; the result is the same with or without it.
  void gradient(std::span<const TurbineCommands> q, const AdjointOptions& options,
                std::vector<Eigen::VectorXd>& grad, HorizonPredictor* helper = nullptr);

  /// Warm starts for the next gradient(): ψ_j of the last gradient shifted by `shift` steps.
  void shift_adjoint_warm_start(std::size_t shift);

  /// Linear solves since construction (forward and transposed).
  [[nodiscard]] long linear_solves() const noexcept { return solves_; }
  /// Krylov iterations since construction (iterative backend), forward and transposed.
  [[nodiscard]] long krylov_iterations() const noexcept { return krylov_; }

 private:
  /// The ψ-independent terms of step j of the adjoint recursion (values of B_j and 𝒜_j in their
  /// fixed patterns).
  struct AdjointTerms {
    Eigen::VectorXd d1, c1;
    std::vector<double> b_values, a_values;
  };
  void adjoint_terms(std::span<const FlowState> traj, std::span<const TurbineCommands> q, const AdjointOptions& o,
                     std::size_t j, AdjointTerms& out);

  WindFarmModel model_;
  Linearization lin_;
  std::vector<FlowState> traj_;  // X_0 .. X_{Np-1}
  std::size_t stored_ = 0;
  FlowState work_;
  std::vector<Eigen::VectorXd> solutions_;
  std::vector<AdjointTerms> slots_;  // ring of the recursion's terms (gradient())
  std::vector<Eigen::VectorXd> psi_store_;  // ψ_1..ψ_{Np-1} of the last gradient, warm starts of the next
  Eigen::VectorXd psi_next_, psi_, psi_old_next_, rhs_, ones_, guess_;
  long solves_ = 0;
  long krylov_ = 0;
  double min_rotor_u_ = 0;
  bool params_start_uniform_;
  int first_step_iterations_;        // the model's Picard iterations of a fresh state's first step
  double terminal_weight_ = 0;       // w of the terminal reward (0: none)
  Eigen::VectorXd terminal_slope_;   // s (2N)
  TurbineCommands terminal_ref_;     // q_ref
  double relax_first_ = 1.0;         // α of the first step of every prediction
  bool extrapolate_offset_ = true;   // shifted guesses: G_{j+1} + 2 d_j − d_{j−1} (else + d_j)
  double relax_first_stored_ = 1.0;  // α of the stored trajectory (gradient())
};

}  // namespace wflab::model
