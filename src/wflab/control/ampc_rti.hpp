#pragma once
/// @file Adjoint economic MPC with real-time iteration (controllers.md §2; [BENCH] §3.2).
///
/// At every update: shift the stored input sequence (§2.4), predict the horizon with the
/// controller's own model from the flow estimate, get the adjoint gradient of the cumulative
/// power (§2.2), then one projected-gradient step with the author's halving line search (§2.3),
/// and apply the first input. One RTI iteration per sampling step.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/control/ampc_terminal.hpp"
#include "wflab/control/controller.hpp"
#include "wflab/control/settings.hpp"
#include "wflab/model/horizon.hpp"
#include "wflab/model/sensitivity.hpp"

namespace wflab::control {

/// The update rule (controllers.md §2.3): the author's halving line search, or one fixed step.
enum class StepRule { line_search, fixed };
/// What the no-change shortcut does when it fires (AmpcRtiConfig::freeze_rule).
enum class FreezeRule { author, shift };
/// How the first step sizes are normalised (AmpcRtiConfig::step_normalisation).
enum class StepNormalisation { separate, shared };
/// Indexing of the adjoint recursion (controllers.md §2.2): exact, or the author's shifted one.
enum class AdjointIndexing { exact, author };
/// Where the convective Jacobian of the adjoint is taken (controllers.md §2.2).
enum class ConvectiveJacobianAt { next_state, same_state };
/// Whether the first step of every prediction is WFSim's relaxed first step (controllers.md §2.3a
/// item 4): auto = yes where the case's first step is that one (time.start_uniform with
/// solver.max_it 1, as the paper case), no elsewhere; true = yes (refused on other cases); false = no.
enum class FirstStepRelaxation { automatic, relaxed, unrelaxed };
/// The first plan (issue 24 item 2): the inputs held before t = 0 ([BENCH] §4.1), given inputs
/// (e.g. `wflab optimize`'s optimum.json), or a fresh local steady optimisation of the
/// controller's model at the first update (from the inputs applied then; its time is that update's).
enum class InitialGuess { held, given, steady_optimum };
/// The steady objective of initial_guess steady_optimum: the farm power, or SFO's regularised cost J
/// (controllers.md §1.1, the weights terminal_p_ref_w, terminal_mu, terminal_mu_yaw_per_deg2).
enum class GuessObjective { power, sfo_cost };
/// What the steady optimiser of initial_guess steady_optimum is asked for.
struct SteadyOptimumRequest {
  GuessObjective objective = GuessObjective::power;
  double p_ref_w = 18e6;       ///< sfo_cost: P_ref [W]
  double mu = 2.8e-3;          ///< sfo_cost: μ
  double mu_yaw_per_rad2 = 0;  ///< sfo_cost: μ_γ [1/rad²]
  /// Time steps of the reachability check (docs/optimum.md) from the steady state of `start`: 0 =
  /// none (the local optimum, reachable or not); > 0: the best reachable point of the optimiser's
  /// path (its optimum if reachable, else the last reachable point of the path by bisection).
  long verify_steps = 0;
};
/// The local steady optimisation of initial_guess steady_optimum: the best steady inputs of the
/// model (params, solver options) in the bounds, from `start`. optim/ (NLopt) sits above control/
/// in the layering (docs/architecture.md), so the program registers it: `wflab`'s main() does
/// (apps/wflab/steady_optimiser.cpp, optim::optimize with one start). @throws NumericalError (also
/// when verify_steps > 0 and no point of the path is reachable).
using SteadyOptimiser = std::function<model::TurbineCommands(
    const model::ModelParams& params, const solver::SolverOptions& options, const Bounds& bounds,
    const model::TurbineCommands& start, const SteadyOptimumRequest& request)>;
/// Registers the optimiser of initial_guess steady_optimum (once, before any controller runs).
void set_steady_optimiser(SteadyOptimiser f);
/// Whether one is registered (initial_guess steady_optimum is refused at reset() without).
[[nodiscard]] bool have_steady_optimiser();

/// What a shift repeats at the plan's end (controllers.md §2.4): the last input, or the initial guess.
enum class ShiftFill { last, initial_guess };

/// The config names of the choices (the YAML and --set values, config_json()).
[[nodiscard]] std::string_view to_string(StepRule r);
[[nodiscard]] std::string_view to_string(FreezeRule r);
[[nodiscard]] std::string_view to_string(StepNormalisation n);
[[nodiscard]] std::string_view to_string(AdjointIndexing i);
[[nodiscard]] std::string_view to_string(ConvectiveJacobianAt c);
[[nodiscard]] std::string_view to_string(FirstStepRelaxation r);
[[nodiscard]] std::string_view to_string(TerminalCost t);
[[nodiscard]] std::string_view to_string(InitialGuess g);
[[nodiscard]] std::string_view to_string(ShiftFill f);
[[nodiscard]] std::string_view to_string(GuessObjective o);

/// The defaults are the configuration of `wflab bench`'s ampc_rti row (issue 24 item 5): the
/// author's rule of controllers.md §2.3a (one α with δ_ν = 4, the no-change freeze at dp_norm
/// 0.002, the C'_T rate limit 0.4 per step, the relaxed first prediction step). The spec's §2.3
/// proposal (separate α, δ_ν = 1, δ_γ = 10°, no freeze, no rate limit) is the named configuration
/// cases/controllers/ampc_rti_spec_delta.yaml (the bench's ampc_rti_spec_delta row; it diverges on
/// the paper case).
struct AmpcRtiConfig {
  long horizon_steps = 200;          ///< N_p
  long control_horizon_steps = 200;  ///< N_c <= N_p; q_j = q_{Nc-1} beyond
  long receding_steps = 1;           ///< N_r: inputs applied per optimisation
  StepRule step_rule = StepRule::line_search;  ///< line_search (the author's) | fixed
  double init_step_ct = 4.0;         ///< δ_ν: first C'_T step [-] (the author's α = 1/max|g̃_β|)
  double init_step_yaw_deg = 10.0;   ///< δ_γ: first yaw step [deg] (step_normalisation separate only)
  long max_trials = 20;              ///< m_max
  double dp_norm = 0.002;            ///< author's no-change shortcut (relative); 0 = off
  /// What the no-change shortcut does when it fires (dp_norm > 0; controllers.md §2.3a item 2):
  /// author = [AMPC-code] AMPC.m's freeze: apply q_0 of the current sequence (held for the N_r
  /// steps), do not shift the sequence before the next call, α back to α_0; shift = hold the
  /// sequence for this call only (no line search, α back to α_0), shifted as usual next call.
  FreezeRule freeze_rule = FreezeRule::author;
  /// separate = the paper's Eq. (13): α_ν = δ_ν / max|g̃_ν|, α_γ = δ_γ / max|g̃_γ|;
  /// shared = [AMPC-code]'s one α (controllers.md §2.3a item 1): α_ν = δ_ν / max|g̃_ν| and
  /// α_γ = α_ν / 16 (the author steps β = C'_T/4 and the yaw in degrees with the same α; the
  /// author's α = 1/max|g̃_β| is δ_ν = 4), init_step_yaw_deg unused.
  StepNormalisation step_normalisation = StepNormalisation::shared;
  /// |C'_T,j+1 − C'_T,j| per step along every trial sequence, from the last applied input
  /// ([AMPC-code] 469ea29 update_beta.m/betalim.m: |Δβ| <= 0.1, i.e. 0.4 in C'_T; controllers.md
  /// §2.3a item 3): clamp, clip to the bounds, clamp again. 0 = off. Not on the fallback plans.
  double ct_rate_limit_per_step = 0.4;
  /// The first step of every prediction is WFSim's relaxed first step (α = 0.1), as when each
  /// prediction is a fresh WFSim run (controllers.md §2.3a item 4); the adjoint includes it.
  /// auto: where the case's own first step is that one (FirstStepRelaxation).
  FirstStepRelaxation prediction_first_step_relaxed = FirstStepRelaxation::automatic;
  /// Terminal cost weight w_T [steps] (beyond [BENCH]): the steps of steady operation the plan's
  /// last input stands for. 0 = none.
  double terminal_weight = 0.0;
  /// The terminal cost (control/ampc_terminal.hpp): steady_power = w_T P_ss(q_N), the steady farm
  /// power of holding the last input, with its exact adjoint gradient, in the base's and every
  /// trial's value (issue 24 item 1); sfo_cost = −w_T P_ref J(q_N), SFO's regularised steady cost;
  /// first_order = issue 10's reward, w_T times the first-order change of the steady power from
  /// SFO's S at the base prediction's terminal state (model/horizon.hpp set_terminal_reward).
  TerminalCost terminal_cost = TerminalCost::steady_power;
  double terminal_p_ref_w = 18e6;            ///< sfo_cost: P_ref [W] (SFO's)
  double terminal_mu = 2.8e-3;               ///< sfo_cost: μ (SFO's)
  double terminal_mu_yaw_per_deg2 = 1.5e-5;  ///< sfo_cost: μ_γ [1/deg²] (SFO's)
  InitialGuess initial_guess = InitialGuess::held;  ///< the first plan (InitialGuess)
  std::vector<double> initial_guess_ct_prime;       ///< initial_guess given: C'_T per turbine
  std::vector<double> initial_guess_yaw_deg;        ///< initial_guess given: yaw per turbine [deg]
  ShiftFill shift_fill = ShiftFill::last;           ///< initial_guess: every shift appends the guess
  /// initial_guess steady_optimum: what the steady optimisation maximises (power) or minimises
  /// (sfo_cost: J with the terminal_p_ref_w, terminal_mu, terminal_mu_yaw_per_deg2 weights).
  GuessObjective initial_guess_objective = GuessObjective::power;
  /// initial_guess steady_optimum: the reachability check's time steps (SteadyOptimumRequest); 0 = none.
  long initial_guess_verify_steps = 0;
  /// Gradient steps (prediction, adjoint, line search) per sampling step (RTI: 1). The later ones
  /// start from the accepted plan's trajectory and the adjoint of the step before (warm starts).
  long iterations_per_update = 1;
  AdjointIndexing adjoint_indexing = AdjointIndexing::exact;                       ///< exact | author
  ConvectiveJacobianAt convective_jacobian_at = ConvectiveJacobianAt::next_state;  ///< next_state | same_state
  double fixed_step_ct = 0.05;       ///< step_rule fixed: C'_T step [-]
  double fixed_step_yaw_deg = 0.5;   ///< step_rule fixed: yaw step [deg]
  long threads = 2;                  ///< line-search trials evaluated concurrently (1 or 2)
  /// Relative residual of the prediction's and adjoint's iterative solves (GMRES backend);
  /// 0 = the case's solver.krylov_rel_tol (the plant's, 1e-13). 1e-10 needs a third fewer Krylov
  /// iterations; on the paper case the closed loop equals the 1e-13 one to 2.4e-9 in power and
  /// 1.4e-6 deg in yaw over 100 s (1e-8: 4e-6 and 0.02 deg).
  double krylov_rel_tol = 1e-10;
  /// wflab's safeguard (not in [BENCH]): a plan whose prediction reverses the flow through a rotor
  /// (rotor-averaged u <= 0) is rejected like one that breaks the model down. WFSim's power
  /// c_p ½ρA C'_T |U_e|³ counts reversed flow as power, and the reversal runs away (the actuator
  /// force does not turn with the flow); false = the paper's rule as is.
  bool reject_reversed_flow = true;
};

/// Counters of one update (stats()).
struct AmpcRtiStats {
  long forward_simulations = 0;
  long trials = 0;            ///< L
  long linear_solves = 0;
  long accepted_trial = 0;    ///< m of the accepted trial; 0 = none (no change, or step_rule fixed: no trial)
  double horizon_power = 0;   ///< 𝒥_0 of the shifted sequence [W·step]
  /// 𝒥 of the accepted sequence [W·step]; NaN with step_rule fixed (the plan is applied unsimulated)
  double accepted_power = 0;
  double forward_s = 0, adjoint_s = 0, line_search_s = 0;
  long krylov_forward = 0, krylov_adjoint = 0;  ///< Krylov iterations of the base prediction / adjoint
  long krylov_trials = 0;     ///< Krylov iterations of all line-search trials
  long failed_trials = 0;     ///< trial predictions that broke down numerically (rejected)
  long reversed_trials = 0;   ///< trial predictions rejected for reversing a rotor's flow
  long frozen = 0;            ///< 1: the no-change shortcut fired (no line search this call)
  long iterations = 0;        ///< gradient steps taken this update (iterations_per_update, fewer if one accepts nothing)
  double terminal_value = 0;  ///< T(q_N) of the base plan [W·step] (steady terminal costs; 0 otherwise)
  double terminal_power = 0;  ///< P_ss(q_N) of the base plan [W] (steady terminal costs; 0 otherwise)
  long terminal_failures = 0; ///< steady solves of the terminal cost that failed (base: no terminal this call; trial: rejected)
  double initial_guess_s = 0; ///< time of the steady optimisation of initial_guess steady_optimum (first update)
  long base_failures = 0;     ///< the kept plan broke down: replaced by holding the last inputs (1) or by greedy (2); 3: greedy breaks down too and is applied without an optimisation
};

class AmpcRti final : public Controller {
 public:
  explicit AmpcRti(Settings& settings);
  ~AmpcRti() override;
  [[nodiscard]] std::string_view name() const override { return "ampc_rti"; }
  [[nodiscard]] bool needs_flow_estimate() const override { return true; }
  void reset(const ControlSetup& setup) override;
  model::TurbineCommands update(const Measurements& m) override;
  [[nodiscard]] std::vector<std::string> signal_names() const override;
  void signals(std::span<double> out) const override;
  [[nodiscard]] nlohmann::json stats() const override;
  [[nodiscard]] nlohmann::json config_json() const override;
  [[nodiscard]] int threads() const override { return static_cast<int>(config_.threads); }

  /// The stored decision sequence (N_c entries), for tests.
  [[nodiscard]] const std::vector<model::TurbineCommands>& sequence() const { return seq_; }
  /// Drops the first N_r inputs and repeats the last N_r times (§2.4).
  static void shift(std::vector<model::TurbineCommands>& seq, long receding_steps);
  [[nodiscard]] const AmpcRtiStats& last_stats() const { return stats_; }

 private:
  /// One thread's share of the work: its own predictor (model, linear solver, scratch) and the
  /// buffers of the prediction it runs. Worker 0 runs the base prediction and the adjoint (worker 1
  /// helps it assemble); in the line search worker w runs trial m + w. No worker is touched by two
  /// threads at once.
  struct Worker {
    std::unique_ptr<model::HorizonPredictor> predictor;
    std::vector<model::TurbineCommands> full;  // the decision sequence expanded to N_p
    std::vector<Eigen::VectorXd> guess;        // the trial's initial guesses
    long failed_trials = 0;                    // this call's trials that broke the model down
    long reversed_trials = 0;                  // this call's trials that reversed a rotor's flow
    long terminal_failures = 0;                // this call's trials whose steady terminal solve failed
    std::unique_ptr<SteadyTerminalCost> terminal;  // the steady terminal cost (its own model)
  };
  /// What the line search (or the fixed step) decided.
  struct Step {
    std::vector<model::TurbineCommands> plan;  // the new decision sequence (empty: keep the base)
    double power = 0;                          // its 𝒥 (the base's if none; NaN if not simulated)
    double lambda = 0;                         // step length of the accepted trial (0: none)
    bool from_trial = false;                   // warm_ holds the accepted trial's trajectory
  };

  /// `shifted`: the sequence was shifted since the last call (not after an author freeze).
  /// Runs predict_base(), adjoint_gradient() and line_search() (or the author's freeze).
  void optimise(const model::FlowState& x0, const model::TurbineCommands& applied, bool shifted);
  /// 𝒥_0 of the shifted sequence on worker 0 (its trajectory kept for the adjoint), or of the
  /// fallback plan if it breaks the model down or reverses a rotor's flow (stats_.base_failures).
  /// k0: worker 0's Krylov count before the call.
  double predict_base(const model::FlowState& x0, const model::TurbineCommands& applied, bool shifted, long k0);
  /// grad_ = ∂𝒥/∂q_j of the base prediction per decision variable (yaw per degree), with the
  /// terminal cost if configured; worker 1, if any, assembles ahead of the sweep. Returns the
  /// steady terminal cost of the base plan (0 for none or first_order, or if its solve fails).
  double adjoint_gradient();
  /// The steady terminal cost of worker 0's plan and its gradient (into grad_full_.back()); sets
  /// the anchor the trials' steady solves start from. 0 and no terminal this call if it fails.
  double steady_terminal_at_base();
  /// The first plan's inputs of initial_guess steady_optimum: the registered SteadyOptimiser from
  /// `applied` (wflab's: L-BFGS, optim::optimize as `wflab optimize` with one start; its reference
  /// steady state cold-started from uniform flow). Keeps the held inputs if it fails.
  void optimise_initial_guess(const model::TurbineCommands& applied);
  /// The halving line search of §2.3 (trials two at a time on two workers), or step_rule fixed's
  /// one unsimulated step.
  Step line_search(const model::FlowState& x0, double j0);
  /// Linear solves of every worker so far.
  [[nodiscard]] long linear_solves() const;
  /// The counters every update reports (trials rejected, linear solves), whichever way it ends.
  void finish_stats(long solves0);
  [[nodiscard]] model::HorizonPredictor& base() { return *workers_.front().predictor; }
  /// The C'_T rate limit along `seq` from the last applied input (ct_rate_limit_per_step).
  void limit_ct_rate(std::vector<model::TurbineCommands>& seq) const;
  /// Worker 0's last prediction reversed a rotor's flow and reject_reversed_flow is on.
  [[nodiscard]] bool base_reversed() const;
  /// Base prediction of the fallback plans (hold the applied inputs, then greedy); sets seq_.
  double fall_back(const model::FlowState& x0, const model::TurbineCommands& applied);
  void expand(const std::vector<model::TurbineCommands>& decision, std::vector<model::TurbineCommands>& full) const;
  /// 𝒥 of a trial on worker `w` from its guesses w.guess (−∞ if rejected), its trajectory into
  /// `solutions`. Touches only `w` and `solutions`: safe on one thread per worker.
  double evaluate(Worker& w, const model::FlowState& x0, const std::vector<model::TurbineCommands>& decision,
                  std::vector<Eigen::VectorXd>& solutions) const;
  /// Initial guesses (X_1..X_{Np-1}) for the trial at step length `lambda` (model/horizon.hpp,
  /// shifted): the base trajectory moved along the trajectory's tangent in the step length,
  /// estimated from the trials already simulated in this call (quadratic through the base and the
  /// last two) or else from the previous call's accepted step (secant); the base alone if neither.
  /// Only the iterative solves' starting points depend on it, never a result.
  void trial_guess(double lambda, const std::vector<std::pair<double, const std::vector<Eigen::VectorXd>*>>& known,
                   std::vector<Eigen::VectorXd>& out) const;
  void trial_sequence(double alpha_ct, double alpha_yaw, std::vector<model::TurbineCommands>& out) const;

  AmpcRtiConfig config_;
  model::AdjointOptions adjoint_;
  ControlSetup setup_;
  std::vector<Worker> workers_;                                    // one per thread
  std::unique_ptr<model::SteadySensitivity> steady_;               // terminal reward's S (terminal_weight > 0)
  std::vector<model::TurbineCommands> seq_;                        // decision sequence q_0..q_{Nc-1}
  std::vector<Eigen::VectorXd> grad_full_;
  std::vector<Eigen::VectorXd> base_solutions_;  // X_1..X_{Np-1} of the base prediction: the trials' guesses
  std::vector<Eigen::VectorXd> prev_base_solutions_;  // the previous call's base (for the secant guess)
  double prev_step_ = 0;  // step length λ the previous call accepted (0: none, no secant guess)
  std::vector<std::vector<Eigen::VectorXd>> trial_solutions_;  // X_1..X_{Np-1} of each trial
  std::vector<Eigen::VectorXd> warm_;  // trajectory of the sequence kept: the next base prediction's guesses
  std::vector<Eigen::VectorXd> grad_;                              // per decision variable (yaw per deg)
  double alpha_ct_ = 0, alpha_yaw_ = 0, alpha_ct0_ = 0, alpha_yaw0_ = 0;
  bool first_ = true;
  bool terminal_active_ = false;      // this call's trials add the steady terminal cost
  model::FlowState terminal_anchor_;  // steady state of the base plan's last input (the trials' Newton start)
  bool have_anchor_ = false;
  model::TurbineCommands guess_;      // the initial guess (initial_guess given / steady_optimum)
  bool have_guess_ = false;
  bool relaxed_first_step_ = false;  // prediction_first_step_relaxed as resolved for the case at reset()
  double prev_base_ = 0;
  bool hold_next_ = false;  // an author freeze fired: do not shift before the next call
  model::TurbineCommands applied_;  // the inputs applied last (start of the C'_T rate limit)
  long since_optimise_ = 0;
  std::size_t apply_index_ = 0;
  AmpcRtiStats stats_;
};

}  // namespace wflab::control
