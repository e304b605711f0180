#pragma once
/// @file The best steady inputs of the model: a bound-constrained optimisation over
/// q = (C'_T, yaw) of every turbine of a steady objective, with exact gradients.
///
/// For inputs q the steady state X(q) is the zero of F_ss(X, q) = (E(X) − A)X − b(X, q)
/// (controllers.md eq. 0.2), found by model::SteadySolver (Newton with K = ∂F_ss/∂X). The
/// steady powers h(q) = P(X(q), q) have the exact gradient Sᵀw = Bᵀλ + Dᵀw with Kᵀλ = Cᵀw
/// (model::SteadySensitivity, the SFO sensitivity of controllers.md eq. 1.2 at a steady state:
/// the implicit-function derivative). Two objectives, both minimised:
///
/// * power:    f(q) = −1ᵀh(q), the negative farm power [W];
/// * sfo_cost: f(q) = J = ((1ᵀh(q) − P_ref)/P_ref)² + μ‖ν‖² + μ_γ‖γ‖² (controllers.md §1.1, with
///   μ_γ per rad² here), ∇J = 2(1ᵀh − P_ref)/P_ref² · Sᵀ1 + (2μν, 2μ_γγ) (eq. 1.1).
///
/// The optimiser is NLopt's (Debian libnlopt-dev) L-BFGS with simple bounds by default
/// (Algorithm). Each start runs it from one initial q; the evaluations of a start warm-start
/// Newton from the steady state of the previous evaluation of the same start, and the first one
/// from the reference steady state (the first start's initial point). Each start has its own
/// objective (model, solvers, factorizations): no start sees another start's history, so the
/// starts can run on several threads (OptimizerOptions::threads) with results that do not
/// depend on the thread count. The variables NLopt sees are scaled to
/// [0, 1] over the bounds, so C'_T and yaw steps are balanced.
///
/// The steady map is only piecewise smooth (the upwind max(±F, 0) and the |Δu| of the mixing
/// length, controllers.md §0.3 "Checking S against brute force"), so a local optimum can sit on
/// a kink where the gradient jumps; the KKT residual reported with every result says how
/// stationary the returned point is.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/steady_state.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
class SteadySensitivity;
}  // namespace wflab::model

namespace wflab::optim {

/// What is minimised (file comment).
enum class Objective {
  power,     ///< −(farm power) [W]
  sfo_cost,  ///< SFO's regularised cost J of controllers.md §1.1 [-]
};

/// NLopt's gradient-based local algorithms that take simple bounds.
enum class Algorithm {
  lbfgs,  ///< NLOPT_LD_LBFGS: limited-memory BFGS with bounds (the default: fewest evaluations)
  slsqp,  ///< NLOPT_LD_SLSQP: sequential quadratic programming (dense BFGS)
  mma,    ///< NLOPT_LD_MMA: method of moving asymptotes (conservative, globally convergent)
};

/// Config names: "power"/"sfo_cost", "lbfgs"/"slsqp"/"mma".
[[nodiscard]] std::string_view to_string(Objective o);
[[nodiscard]] std::string_view to_string(Algorithm a);

/// The weights of J (controllers.md §1.1), yaw in radians (μ_γ,rad = μ_γ,deg (180/π)², §0.2).
struct CostWeights {
  double p_ref_w = 18e6;  ///< P_ref [W]
  double mu = 2.8e-3;     ///< μ [1/(C'_T)²]
  double mu_yaw = 0.0;    ///< μ_γ,rad [1/rad²]
};

/// One evaluation of the objective: the steady state of q and what follows from it.
struct Evaluation {
  model::TurbineCommands q;
  model::FlowState state;        ///< the steady state X(q)
  model::SteadyReport report;    ///< of the steady solve
  std::vector<double> power_w;   ///< h(q), per turbine [W]
  double farm_power_w = 0.0;     ///< 1ᵀh(q) [W]
  double cost = 0.0;             ///< J(q) (always computed, whatever the objective)
  double objective = 0.0;        ///< f(q) of the objective in use
  /// ∇f (2N: C'_T entries, then yaw entries per radian).
  Eigen::VectorXd gradient;
  double solve_seconds = 0.0;    ///< wall time of the steady solve
  double gradient_seconds = 0.0; ///< wall time of the linearisation and the adjoint solve
};

/// The steady objective of one case: its own model (never a plant), the steady solver and the
/// sensitivity. Not thread-safe: one instance per thread (clone()).
class SteadyObjective {
 public:
  /// @throws ConfigError if `params` has no turbine.
  SteadyObjective(const model::ModelParams& params, const solver::SolverOptions& options, Objective objective,
                  const CostWeights& weights = {}, const model::SteadyOptions& steady = {});
  ~SteadyObjective();
  SteadyObjective(const SteadyObjective&) = delete;
  SteadyObjective& operator=(const SteadyObjective&) = delete;

  [[nodiscard]] std::size_t num_turbines() const noexcept;
  [[nodiscard]] Objective objective() const noexcept { return objective_; }
  [[nodiscard]] const CostWeights& weights() const noexcept { return weights_; }
  [[nodiscard]] const model::WindFarmModel& model() const noexcept { return *model_; }

  /// A new objective of the same case, settings and objective, with its own model, steady
  /// solver and sensitivity (nothing shared with this one) and no warm state: the next
  /// evaluation cold-starts unless set_warm_state() is called.
  [[nodiscard]] std::unique_ptr<SteadyObjective> clone() const;

  /// The steady state of q, its powers, J, f and (if with_gradient) ∇f. Newton starts from the
  /// steady state of the previous successful evaluation. Before the first one succeeds, the
  /// model is first time-stepped from uniform flow with q held (at most kColdStartSteps steps,
  /// until no u, v changes by more than kColdStartSettled m/s in a step): Newton from uniform
  /// flow can step into a flow the time stepping cannot continue from (the paper case diverges).
  /// @throws NumericalError if the steady solve does not converge or a time step of its
  ///   pseudo-transient phase fails, or K is singular at the steady state.
  Evaluation evaluate(const model::TurbineCommands& q, bool with_gradient = true);

  /// The farm power after time-stepping the model `steps` steps from `from` with q held, and the
  /// largest relative change of the farm power over the last 100 of them; nullopt if a step
  /// fails (the flow diverges). Whether the plant reaches a steady state of q from `from`.
  /// With a constant inflow, once a step from x = x_prev returns x bit for bit (a fixed point of
  /// the time stepping: every later step would return it again), the steps left are not computed:
  /// the result is that of all `steps` steps bit for bit (state, time, step count, powers).
  struct TimeStepped {
    double farm_power_w = 0.0;
    double last_100_rel_change = 0.0;
    model::FlowState state;  ///< after the last step
    long skipped_steps = 0;  ///< steps at the fixed point not computed (see above)
  };
  [[nodiscard]] std::optional<TimeStepped> time_step(const model::FlowState& from, const model::TurbineCommands& q,
                                                     long steps);

  /// Makes the next evaluation start from `state` (a state of this model's grid, assumed near a
  /// steady state: no cold start).
  void set_warm_state(const model::FlowState& state) {
    warm_ = state;
    warm_is_steady_ = true;
  }
  /// Makes the next evaluation cold-start (from uniform flow), as a fresh objective's first one.
  void reset_warm_state();

  static constexpr long kColdStartSteps = 20000;
  static constexpr double kColdStartSettled = 1e-3;

 private:
  Objective objective_;
  CostWeights weights_;
  model::SteadyOptions steady_options_;
  std::unique_ptr<model::WindFarmModel> model_;
  std::unique_ptr<model::SteadySolver> solver_;
  std::unique_ptr<model::SteadySensitivity> sensitivity_;
  model::FlowState warm_;
  bool warm_is_steady_ = false;
};

/// A start of the multi-start optimisation.
struct Start {
  std::string name;          ///< "greedy", "random_3", "sfo_end_point", ...
  model::TurbineCommands q;  ///< projected onto the bounds before use
};

struct OptimizerOptions {
  Algorithm algorithm = Algorithm::lbfgs;
  control::Bounds bounds;
  /// Which of the 2N variables move (C'_T of turbine 1..N, then yaw 1..N); empty: all. A fixed
  /// variable keeps its start value.
  std::vector<bool> free;
  double x_tol_rel = 1e-10;  ///< NLopt xtol_rel on the scaled variables
  double f_tol_rel = 1e-13;  ///< NLopt ftol_rel
  int max_evaluations = 400; ///< per start
  /// Starts run at once, one thread each; capped at the number of starts. Every start has its
  /// own SteadyObjective (a clone of the one passed to optimize()), so the result does not
  /// depend on it, only the wall time does.
  int threads = 1;
  /// Time steps of the reachability check of every start's result (0: no check, every ok start
  /// counts as reachable). A Newton steady state need not be one the time stepping reaches (an
  /// unstable equilibrium): the paper case has such states above the reachable optimum.
  long verify_steps = 3000;
  double verify_rel_tol = 1e-4;
  /// Reachability checks of a start run at once, one thread each (the end point's, the
  /// bisection's midpoints and the ones the bisection may ask for next: optimize()); the result
  /// does not depend on it, only the wall time (and the checks run for nothing) do.
  int check_threads = 1;
  /// With check_threads > 1: run the bisection's first midpoint beside the end point's check
  /// (worth it where the end points are expected unreachable; wasted where they are reachable).
  bool speculate_bisection = false;
};

/// The result of one start.
struct StartResult {
  std::string name;
  model::TurbineCommands initial;
  model::TurbineCommands best;
  double initial_objective = 0.0;
  double initial_farm_power_w = 0.0;
  double initial_cost = 0.0;
  double objective = 0.0;
  double farm_power_w = 0.0;
  double cost = 0.0;
  std::vector<double> power_w;
  int evaluations = 0;
  /// Evaluations without a steady state (treated as a barrier: worse than every point seen,
  /// see optimize()), and the first one's error.
  int failed_evaluations = 0;
  std::string first_failure;
  std::string nlopt_status;  ///< NLopt's result code name ("XTOL_REACHED", ...)
  bool ok = false;           ///< false: a steady solve failed (failure says why) or NLopt failed
  std::string failure;
  double kkt_initial = 0.0;  ///< kkt_residual() at the start
  double kkt = 0.0;          ///< kkt_residual() at the returned point
  Eigen::VectorXd gradient;  ///< ∇f at the returned point (yaw per radian)
  double seconds = 0.0;                ///< wall time of the start, all of it
  double search_seconds = 0.0;         ///< of it: the initial point, NLopt, the best re-evaluated
  double reachability_seconds = 0.0;   ///< of it: the checks, the bisection, its point re-evaluated
  std::vector<double> solve_seconds;   ///< of every successful steady solve of this start
  double failed_solve_seconds = 0.0;   ///< in the evaluations without a steady state, in all
  double gradient_seconds = 0.0;       ///< in the linearisations and adjoint solves, in all
  double time_step_seconds = 0.0;      ///< in the time stepping of the reachability checks, in all
  /// The time-stepped check of `best` (OptimizerOptions::verify_steps from the first start's
  /// initial steady state): reachable when no step failed, the power settled (relative change
  /// over the last 100 steps < 1e-6) and it agrees with the steady power to verify_rel_tol.
  bool verified = false;
  bool reachable = false;
  std::optional<double> time_stepped_farm_power_w;
  std::string verify_note;
  /// If `best` is not reachable: the best reachable point on the start's path (the last of its
  /// improving evaluations that passes the check, found by bisection over them; each checked
  /// against the steady power the optimiser saw there), re-evaluated from the state its time
  /// stepping reached. Not a stationary point: it lies where the reachable steady states end.
  bool has_reachable_best = false;
  model::TurbineCommands reachable_best;
  double reachable_objective = 0.0;
  double reachable_farm_power_w = 0.0;
  double reachable_cost = 0.0;
  double reachable_kkt = 0.0;
  int reachability_checks = 0;  ///< checks the result used (the end point's and the bisection's)
  int checks_run = 0;           ///< checks run, with the ones run beside them and not needed
  long skipped_time_steps = 0;  ///< steps of the checks at a fixed point, not computed (time_step())
};

struct OptimumResult {
  std::vector<StartResult> starts;
  /// Index into starts: the ok start with the lowest objective (its best may be unreachable).
  std::size_t best_start = 0;
  bool best_reachable = false;  ///< starts[best_start].reachable
  /// The start with the lowest reachable objective (its `best` if reachable, else its
  /// reachable_best); none if no start has a reachable point.
  std::optional<std::size_t> best_reachable_start;
  /// Re-evaluated at the best reachable point if there is one (its state is the field), else at
  /// starts[best_start].best.
  Evaluation best;
  double seconds = 0.0;
};

/// The KKT residual of min f over a box at q: the ∞-norm of the projected gradient over the
/// free variables, each component scaled by its bound width (hi − lo), i.e. the largest
/// first-order change of f that moving one variable across its whole range could still give.
/// A component at a bound counts only if it points into the box: at lo only g < 0, at hi only
/// g > 0 (a variable counts as at a bound within 1e-9 of the width). In f's units.
/// @pre gradient.size() == 2N (yaw entries per radian), free empty or 2N.
[[nodiscard]] double kkt_residual(const model::TurbineCommands& q, const Eigen::VectorXd& gradient,
                                  const control::Bounds& bounds, const std::vector<bool>& free = {});

/// Seeded random starts: `count` points uniform in the box (same seed, same points on any
/// platform: the generator is std::mt19937_64 and the uniform map is written here). Variables
/// that are not free keep the value of `fixed`.
[[nodiscard]] std::vector<Start> random_starts(std::size_t count, std::uint64_t seed, const control::Bounds& bounds,
                                               const model::TurbineCommands& fixed, const std::vector<bool>& free = {});

/// Runs NLopt from every start and returns every start's result and the best one (with its steady
/// state). The reference steady state (of the first start whose initial point has one, cold
/// started from uniform flow) is computed first; then every start runs on a fresh clone of
/// `objective` (OptimizerOptions::threads at once), from the reference, with its reachability
/// check and bisection. `objective` itself is only the template: its warm state and solver
/// history do not enter the result. A trial point without a steady state (NumericalError from the solve)
/// is a barrier: NLopt is told an objective worse than every point seen (zero power, or twice the
/// best J) and steps back. A start whose initial point has no steady state ends with ok = false;
/// it never stops the other starts.
/// With `reference_guess` (a state of the objective's grid, e.g. the steady state of a nearby
/// problem with its inflow columns set to this case's inflow), the reference steady state is
/// Newton's from it instead of the cold start; if that solve fails, the cold start as without it.
/// @throws ConfigError if starts is empty, a start has the wrong number of turbines,
///   options.free has the wrong size or frees nothing, options.threads < 1 or options.check_threads < 1.
/// @throws NumericalError if no start succeeds.
OptimumResult optimize(SteadyObjective& objective, const std::vector<Start>& starts, const OptimizerOptions& options,
                       const model::FlowState* reference_guess = nullptr);

}  // namespace wflab::optim
