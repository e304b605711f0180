#pragma once
/// @file The steady terminal cost of AMPC-RTI (issue 24 item 1; beyond [BENCH], whose horizon
/// problem has none): the value of holding the plan's last input q_N = q_{Np−1} forever,
///
///   steady_power:  T(q_N) = w_T · P_ss(q_N)                       [W·step]
///   sfo_cost:      T(q_N) = −w_T · P_ref · J(q_N)                 [W·step]
///
/// with P_ss(q) = 1ᵀh(q) the farm power of the steady state X(q), the zero of
/// F_ss(X, q) = (E(X) − A)X − b(X, q) (controllers.md eq. 0.2; Newton with K = ∂F_ss/∂X, as
/// `wflab optimize`), J SFO's regularised steady cost of controllers.md §1.1, and w_T the steps
/// (seconds at dt = 1 s) of steady operation the plan's end stands for. The gradient is exact: the
/// adjoint of the steady equations, ∇P_ss = Sᵀ1 = Bᵀλ + Dᵀ1 with Kᵀλ = Cᵀ1 at X(q) (SFO's
/// sensitivity at a steady state, model::SteadySensitivity), ∇J = 2(P_ss − P_ref)/P_ref² Sᵀ1 + (2μν,
/// 2μ_γγ) — the arithmetic of optim::SteadyObjective (which control/ may not include: the
/// layering, docs/architecture.md), from model::SteadySolver and model::SteadySensitivity.
///
/// Newton starts from a given state (an earlier steady state of a nearby input), so a value
/// depends only on q and that state (to the steady solve's tolerance, ‖F_ss‖ <= 1e-12 relative).
#include <Eigen/Core>
#include <memory>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
class SteadySolver;
class SteadySensitivity;
}  // namespace wflab::model

namespace wflab::control {

/// What the terminal cost is (AmpcRtiConfig::terminal_cost).
enum class TerminalCost {
  first_order,   ///< issue 10's reward w_T Sᵀ1 (q_N − q̄) with S at the predicted terminal state
  steady_power,  ///< w_T P_ss(q_N)
  sfo_cost,      ///< −w_T P_ref J(q_N)
};

/// T(q_N) and ∇T of the steady kinds (file comment). Owns its model and steady solver; not
/// thread-safe (one instance per thread).
class SteadyTerminalCost {
 public:
  /// @param kind steady_power or sfo_cost; weight_steps w_T > 0; p_ref_w, mu, mu_yaw_rad2 the
  ///   weights of J (sfo_cost only; μ_γ per rad²).
  SteadyTerminalCost(const model::ModelParams& params, const solver::SolverOptions& options, TerminalCost kind,
                     double weight_steps, double p_ref_w, double mu, double mu_yaw_rad2);
  ~SteadyTerminalCost();
  SteadyTerminalCost(const SteadyTerminalCost&) = delete;
  SteadyTerminalCost& operator=(const SteadyTerminalCost&) = delete;

  struct Value {
    double value = 0;          ///< T(q) [W·step]
    Eigen::VectorXd gradient;  ///< ∇_q T (2N: per unit C'_T, then per radian of yaw); empty without
    double farm_power_w = 0;   ///< P_ss(q) [W]
    model::FlowState steady;   ///< X(q)
    int newton_iterations = 0;
    long time_steps = 0;       ///< pseudo-transient steps of the steady solve
  };
  /// T(q) with Newton started from `from` (a state of this case's grid, ghost-consistent). With
  /// the gradient (the base plan's) the steady solve may time-step between Newton attempts (its
  /// pseudo-transient continuation, kMaxTimeSteps in all); without (a line-search trial, started
  /// from the base's steady state) Newton alone: a trial whose input has no steady state Newton
  /// reaches from there is rejected rather than searched for (measured on the paper case: a
  /// failed pseudo-transient search took up to 8 s of an update).
  /// @throws NumericalError if the steady solve does not converge or K is singular there.
  Value evaluate(const model::FlowState& from, const model::TurbineCommands& q, bool with_gradient);

  static constexpr long kMaxTimeSteps = 2000;

 private:
  TerminalCost kind_;
  double p_ref_w_, mu_, mu_yaw_rad2_;
  double scale_;  // T = −scale · f, f the objective (−P_ss or J)
  std::unique_ptr<model::WindFarmModel> model_;          // stepped by the pseudo-transient phases
  std::unique_ptr<model::SteadySolver> solver_;          // the base's (with gradient)
  std::unique_ptr<model::SteadySolver> trial_solver_;    // the trials' (Newton only)
  std::unique_ptr<model::SteadySensitivity> sensitivity_;
};

}  // namespace wflab::control
