#include "wflab/control/ampc_rti.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <cmath>
#include <numbers>
#include <thread>
#include <tuple>
#include <utility>

#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"

namespace wflab::control {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// [AMPC-code] steps β = C'_T/4 and the yaw [deg] with one α: ΔC'_T = 4 α ∂J/∂β = 16 α ∂J/∂C'_T,
// Δγ = α ∂J/∂γ, so in C'_T units α_γ = α_ν / 16 (controllers.md §2.3a item 1).
constexpr double kSharedYawAlphaRatio = 1.0 / 16.0;

std::vector<double> yaw_deg(const model::TurbineCommands& q) {
  std::vector<double> d;
  for (double y : q.yaw) d.push_back(y / kDeg);
  return d;
}

double max_abs(const std::vector<Eigen::VectorXd>& g, Eigen::Index from, Eigen::Index count) {
  double m = 0;
  for (const auto& v : g) m = std::max(m, v.segment(from, count).cwiseAbs().maxCoeff());
  return m;
}
}  // namespace

namespace {
/// One choice option: the config names in enum order, read with Settings::get_choice.
template <typename E, std::size_t N>
E read_choice(Settings& s, const std::string& key, E fallback, const std::array<std::string_view, N>& names) {
  const std::vector<std::string> allowed(names.begin(), names.end());
  const std::string v = s.get_choice(key, std::string(names[static_cast<std::size_t>(fallback)]), allowed);
  const auto it = std::find(allowed.begin(), allowed.end(), v);
  return it == allowed.end() ? fallback : static_cast<E>(it - allowed.begin());
}
constexpr std::array<std::string_view, 2> kStepRules = {"line_search", "fixed"};
constexpr std::array<std::string_view, 2> kFreezeRules = {"author", "shift"};
constexpr std::array<std::string_view, 2> kNormalisations = {"separate", "shared"};
constexpr std::array<std::string_view, 2> kIndexings = {"exact", "author"};
constexpr std::array<std::string_view, 2> kJacobianAt = {"next_state", "same_state"};
constexpr std::array<std::string_view, 3> kFirstStep = {"auto", "true", "false"};
constexpr std::array<std::string_view, 3> kTerminalCosts = {"first_order", "steady_power", "sfo_cost"};
constexpr std::array<std::string_view, 3> kInitialGuesses = {"held", "given", "steady_optimum"};
constexpr std::array<std::string_view, 2> kShiftFills = {"last", "initial_guess"};
constexpr std::array<std::string_view, 2> kGuessObjectives = {"power", "sfo_cost"};
}  // namespace

namespace {
SteadyOptimiser& steady_optimiser() {
  static SteadyOptimiser f;
  return f;
}
}  // namespace

void set_steady_optimiser(SteadyOptimiser f) { steady_optimiser() = std::move(f); }
bool have_steady_optimiser() { return static_cast<bool>(steady_optimiser()); }

std::string_view to_string(StepRule r) { return kStepRules[static_cast<std::size_t>(r)]; }
std::string_view to_string(FreezeRule r) { return kFreezeRules[static_cast<std::size_t>(r)]; }
std::string_view to_string(StepNormalisation n) { return kNormalisations[static_cast<std::size_t>(n)]; }
std::string_view to_string(AdjointIndexing i) { return kIndexings[static_cast<std::size_t>(i)]; }
std::string_view to_string(ConvectiveJacobianAt c) { return kJacobianAt[static_cast<std::size_t>(c)]; }
std::string_view to_string(FirstStepRelaxation r) { return kFirstStep[static_cast<std::size_t>(r)]; }
std::string_view to_string(TerminalCost t) { return kTerminalCosts[static_cast<std::size_t>(t)]; }
std::string_view to_string(InitialGuess g) { return kInitialGuesses[static_cast<std::size_t>(g)]; }
std::string_view to_string(ShiftFill f) { return kShiftFills[static_cast<std::size_t>(f)]; }
std::string_view to_string(GuessObjective o) { return kGuessObjectives[static_cast<std::size_t>(o)]; }

AmpcRti::AmpcRti(Settings& s) {
  auto& c = config_;
  c.horizon_steps = s.get_int("horizon_steps", c.horizon_steps);
  c.control_horizon_steps = s.get_int("control_horizon_steps", c.control_horizon_steps);
  c.receding_steps = s.get_int("receding_steps", c.receding_steps);
  c.step_rule = read_choice(s, "step_rule", c.step_rule, kStepRules);
  c.init_step_ct = s.get_double("init_step_ct", c.init_step_ct);
  c.init_step_yaw_deg = s.get_double("init_step_yaw_deg", c.init_step_yaw_deg);
  c.max_trials = s.get_int("max_trials", c.max_trials);
  c.dp_norm = s.get_double("dp_norm", c.dp_norm);
  c.freeze_rule = read_choice(s, "freeze_rule", c.freeze_rule, kFreezeRules);
  c.step_normalisation = read_choice(s, "step_normalisation", c.step_normalisation, kNormalisations);
  c.ct_rate_limit_per_step = s.get_double("ct_rate_limit_per_step", c.ct_rate_limit_per_step);
  c.prediction_first_step_relaxed = read_choice(s, "prediction_first_step_relaxed", c.prediction_first_step_relaxed, kFirstStep);
  c.terminal_weight = s.get_double("terminal_weight", c.terminal_weight);
  c.terminal_cost = read_choice(s, "terminal_cost", c.terminal_cost, kTerminalCosts);
  c.terminal_p_ref_w = s.get_double("terminal_p_ref_w", c.terminal_p_ref_w);
  c.terminal_mu = s.get_double("terminal_mu", c.terminal_mu);
  c.terminal_mu_yaw_per_deg2 = s.get_double("terminal_mu_yaw_per_deg2", c.terminal_mu_yaw_per_deg2);
  c.initial_guess = read_choice(s, "initial_guess", c.initial_guess, kInitialGuesses);
  c.initial_guess_ct_prime = s.get_double_list("initial_guess_ct_prime", c.initial_guess_ct_prime);
  c.initial_guess_yaw_deg = s.get_double_list("initial_guess_yaw_deg", c.initial_guess_yaw_deg);
  c.shift_fill = read_choice(s, "shift_fill", c.shift_fill, kShiftFills);
  c.initial_guess_objective = read_choice(s, "initial_guess_objective", c.initial_guess_objective, kGuessObjectives);
  c.initial_guess_verify_steps = s.get_int("initial_guess_verify_steps", c.initial_guess_verify_steps);
  c.iterations_per_update = s.get_int("iterations_per_update", c.iterations_per_update);
  c.adjoint_indexing = read_choice(s, "adjoint_indexing", c.adjoint_indexing, kIndexings);
  c.convective_jacobian_at = read_choice(s, "convective_jacobian_at", c.convective_jacobian_at, kJacobianAt);
  c.fixed_step_ct = s.get_double("fixed_step_ct", c.fixed_step_ct);
  c.fixed_step_yaw_deg = s.get_double("fixed_step_yaw_deg", c.fixed_step_yaw_deg);
  c.threads = s.get_int("threads", c.threads);
  c.krylov_rel_tol = s.get_double("krylov_rel_tol", c.krylov_rel_tol);
  c.reject_reversed_flow = s.get_bool("reject_reversed_flow", c.reject_reversed_flow);
  auto str = [](auto v) { return std::to_string(v); };
  if (c.horizon_steps < 1) s.add_issue("horizon_steps", str(c.horizon_steps), "an integer >= 1 (N_p)");
  if (c.control_horizon_steps < 1 || c.control_horizon_steps > c.horizon_steps)
    s.add_issue("control_horizon_steps", str(c.control_horizon_steps), "an integer in [1, horizon_steps] (N_c <= N_p)");
  if (c.receding_steps < 1 || c.receding_steps > c.control_horizon_steps)
    s.add_issue("receding_steps", str(c.receding_steps), "an integer in [1, control_horizon_steps]");
  if (!(c.init_step_ct >= 0)) s.add_issue("init_step_ct", str(c.init_step_ct), "a step >= 0 (0 keeps C'_T fixed)");
  if (!(c.init_step_yaw_deg >= 0)) s.add_issue("init_step_yaw_deg", str(c.init_step_yaw_deg), "a step in degrees >= 0");
  if (c.max_trials < 2) s.add_issue("max_trials", str(c.max_trials), "an integer >= 2 (the line search compares consecutive trials)");
  if (!(c.dp_norm >= 0)) s.add_issue("dp_norm", str(c.dp_norm), "a relative change >= 0 (0 disables the shortcut)");
  if (!(c.ct_rate_limit_per_step >= 0) || !std::isfinite(c.ct_rate_limit_per_step))
    s.add_issue("ct_rate_limit_per_step", str(c.ct_rate_limit_per_step),
                "a C'_T change per step > 0 (the author's 0.4), or 0 for no rate limit");
  if (!(c.terminal_weight >= 0) || !std::isfinite(c.terminal_weight))
    s.add_issue("terminal_weight", str(c.terminal_weight), "a weight in steps >= 0 (0: no terminal reward)");
  if (!(c.terminal_p_ref_w > 0) || !std::isfinite(c.terminal_p_ref_w))
    s.add_issue("terminal_p_ref_w", str(c.terminal_p_ref_w), "a reference power > 0 [W]");
  if (!(c.terminal_mu >= 0) || !std::isfinite(c.terminal_mu)) s.add_issue("terminal_mu", str(c.terminal_mu), "a weight >= 0");
  if (!(c.terminal_mu_yaw_per_deg2 >= 0) || !std::isfinite(c.terminal_mu_yaw_per_deg2))
    s.add_issue("terminal_mu_yaw_per_deg2", str(c.terminal_mu_yaw_per_deg2), "a weight >= 0 [1/deg^2]");
  const bool lists = !c.initial_guess_ct_prime.empty() || !c.initial_guess_yaw_deg.empty();
  if (c.initial_guess == InitialGuess::given &&
      (c.initial_guess_ct_prime.empty() || c.initial_guess_ct_prime.size() != c.initial_guess_yaw_deg.size()))
    s.add_issue("initial_guess", "given",
                "given with initial_guess_ct_prime and initial_guess_yaw_deg, one value per turbine each (e.g. an "
                "optimum.json's best ct and yaw_deg)");
  if (c.initial_guess != InitialGuess::given && lists)
    s.add_issue("initial_guess", std::string(to_string(c.initial_guess)),
                "given when initial_guess_ct_prime or initial_guess_yaw_deg is set");
  if (c.shift_fill == ShiftFill::initial_guess && c.initial_guess == InitialGuess::held)
    s.add_issue("shift_fill", "initial_guess", "last, or initial_guess with initial_guess given or steady_optimum");
  if (c.initial_guess_verify_steps < 0)
    s.add_issue("initial_guess_verify_steps", str(c.initial_guess_verify_steps),
                "an integer >= 0 (time steps of the reachability check; 0: none)");
  const bool optimum_keys = c.initial_guess_objective != GuessObjective::power || c.initial_guess_verify_steps != 0;
  if (optimum_keys && c.initial_guess != InitialGuess::steady_optimum)
    s.add_issue("initial_guess", std::string(to_string(c.initial_guess)),
                "steady_optimum when initial_guess_objective or initial_guess_verify_steps is set");
  if (c.iterations_per_update < 1 || c.iterations_per_update > 64)
    s.add_issue("iterations_per_update", str(c.iterations_per_update), "an integer in [1, 64] (RTI: 1)");
  if (c.iterations_per_update > 1 && c.step_rule == StepRule::fixed)
    s.add_issue("iterations_per_update", str(c.iterations_per_update), "1 with step_rule fixed (no line search)");
  if (!(c.fixed_step_ct >= 0)) s.add_issue("fixed_step_ct", str(c.fixed_step_ct), "a step >= 0");
  if (!(c.fixed_step_yaw_deg >= 0)) s.add_issue("fixed_step_yaw_deg", str(c.fixed_step_yaw_deg), "a step in degrees >= 0");
  if (c.threads < 1 || c.threads > 2) s.add_issue("threads", str(c.threads), "1 or 2");
  if (!(c.krylov_rel_tol == 0 || (c.krylov_rel_tol >= 1e-16 && c.krylov_rel_tol <= 1e-4)))
    s.add_issue("krylov_rel_tol", str(c.krylov_rel_tol), "0 (the case's solver.krylov_rel_tol) or a relative residual in [1e-16, 1e-4]");
  adjoint_.author_indexing = c.adjoint_indexing == AdjointIndexing::author;
  adjoint_.convective_jacobian_at_next_state = c.convective_jacobian_at == ConvectiveJacobianAt::next_state;
}

AmpcRti::~AmpcRti() = default;

void AmpcRti::reset(const ControlSetup& setup) {
  setup_ = setup;
  workers_.clear();
  solver::SolverOptions options = setup.solver_options;
  if (config_.krylov_rel_tol > 0) options.krylov_rel_tol = config_.krylov_rel_tol;
  workers_.resize(static_cast<std::size_t>(config_.threads));
  for (auto& w : workers_) w.predictor = std::make_unique<model::HorizonPredictor>(setup.model_params, options);
  // auto: relaxed where the case's own first step is WFSim's relaxed one (HorizonPredictor's condition).
  relaxed_first_step_ = config_.prediction_first_step_relaxed == FirstStepRelaxation::relaxed ||
                        (config_.prediction_first_step_relaxed == FirstStepRelaxation::automatic &&
                         setup.model_params.start_uniform && options.max_it == 1);
  for (auto& w : workers_) {
    try {
      w.predictor->set_first_step_relaxation(relaxed_first_step_);
    } catch (const ConfigError&) {
      throw ConfigError("ampc_rti.prediction_first_step_relaxed", "true",
                        "false or auto for this case: the relaxed first step is WFSim's first step of a uniform start with one "
                        "iteration (time.start_uniform: true, solver.max_it: 1)");
    }
  }
  if (base().num_turbines() != setup.n_turbines)
    throw ConfigError("ampc_rti", std::to_string(setup.n_turbines) + " turbines",
                      "a case whose model has the controller's number of turbines (" +
                          std::to_string(base().num_turbines()) + ")");
  steady_.reset();
  const bool steady_terminal = config_.terminal_weight > 0 && config_.terminal_cost != TerminalCost::first_order;
  if (config_.terminal_weight > 0 && !steady_terminal) steady_ = std::make_unique<model::SteadySensitivity>(base().model());
  constexpr double kDeg2PerRad2 = (180.0 / std::numbers::pi) * (180.0 / std::numbers::pi);
  for (auto& w : workers_)
    w.terminal = steady_terminal ? std::make_unique<SteadyTerminalCost>(setup.model_params, options, config_.terminal_cost,
                                                                        config_.terminal_weight, config_.terminal_p_ref_w,
                                                                        config_.terminal_mu,
                                                                        config_.terminal_mu_yaw_per_deg2 * kDeg2PerRad2)
                                 : nullptr;
  terminal_active_ = false;
  have_anchor_ = false;
  // [BENCH] §4.1: the sequence starts greedy (the inputs held before t = 0), unless an initial guess is given.
  have_guess_ = false;
  if (config_.initial_guess == InitialGuess::given) {
    if (config_.initial_guess_ct_prime.size() != setup.n_turbines)
      throw ConfigError("ampc_rti.initial_guess_ct_prime", std::to_string(config_.initial_guess_ct_prime.size()) + " values",
                        "one C'_T and one yaw per turbine of the case (" + std::to_string(setup.n_turbines) + ")");
    guess_.ct_prime = config_.initial_guess_ct_prime;
    guess_.yaw.clear();
    for (double y : config_.initial_guess_yaw_deg) guess_.yaw.push_back(y * kDeg);
    project_onto_bounds(guess_, setup.bounds);
    have_guess_ = true;
  }
  if (config_.initial_guess == InitialGuess::steady_optimum && !have_steady_optimiser())
    throw ConfigError("ampc_rti.initial_guess", "steady_optimum",
                      "held or given in this program: it has no steady optimiser registered "
                      "(control::set_steady_optimiser; the wflab CLI has one)");
  seq_.assign(static_cast<std::size_t>(config_.control_horizon_steps), have_guess_ ? guess_ : setup.initial_commands);
  project_onto_bounds(seq_.front(), setup.bounds);
  for (auto& q : seq_) q = seq_.front();
  base_solutions_.clear();
  prev_base_solutions_.clear();
  prev_step_ = 0;
  warm_.clear();
  first_ = true;
  since_optimise_ = 0;
  apply_index_ = 0;
  prev_base_ = 0;
  hold_next_ = false;
}

void AmpcRti::shift(std::vector<model::TurbineCommands>& seq, long nr) {
  const auto r = static_cast<std::size_t>(std::min<long>(nr, static_cast<long>(seq.size())));
  std::rotate(seq.begin(), seq.begin() + static_cast<std::ptrdiff_t>(r), seq.end());
  const model::TurbineCommands last = seq[seq.size() - 1 - r];
  for (std::size_t j = seq.size() - r; j < seq.size(); ++j) seq[j] = last;
}

void AmpcRti::expand(const std::vector<model::TurbineCommands>& decision,
                     std::vector<model::TurbineCommands>& full) const {
  full.resize(static_cast<std::size_t>(config_.horizon_steps));
  for (std::size_t j = 0; j < full.size(); ++j) full[j] = decision[std::min(j, decision.size() - 1)];
}

double AmpcRti::evaluate(Worker& w, const model::FlowState& x0, const std::vector<model::TurbineCommands>& decision,
                         std::vector<Eigen::VectorXd>& solutions) const {
  expand(decision, w.full);
  try {
    const double j = w.predictor->simulate(x0, w.full, false, &w.guess, true, config_.reject_reversed_flow);
    if (config_.reject_reversed_flow && w.predictor->min_rotor_velocity() <= 0) {
      ++w.reversed_trials;
      return -std::numeric_limits<double>::infinity();
    }
    solutions = w.predictor->solutions();
    if (terminal_active_) {
      try {
        return j + w.terminal->evaluate(terminal_anchor_, w.full.back(), false).value;
      } catch (const NumericalError&) {
        ++w.terminal_failures;  // no steady state near this trial's last input: rejected
        return -std::numeric_limits<double>::infinity();
      }
    }
    return j;
  } catch (const NumericalError&) {
    // A trial step so large that the predicted flow breaks down is a rejected trial, not a
    // failure of the controller (STYLE §6): it can never be accepted.
    ++w.failed_trials;
    return -std::numeric_limits<double>::infinity();
  }
}

void AmpcRti::trial_guess(double lambda,
                          const std::vector<std::pair<double, const std::vector<Eigen::VectorXd>*>>& known,
                          std::vector<Eigen::VectorXd>& out) const {
  const auto& b = base_solutions_;
  const std::size_t n = b.size();
  out.resize(n);
  if (known.size() >= 2) {
    // Quadratic in λ through (0, B), (λ1, T1), (λ2, T2) (Lagrange form).
    const auto& [l1, t1] = known[known.size() - 2];
    const auto& [l2, t2] = known[known.size() - 1];
    const double c0 = (lambda - l1) * (lambda - l2) / (l1 * l2);
    const double c1 = lambda * (lambda - l2) / (l1 * (l1 - l2));
    const double c2 = lambda * (lambda - l1) / (l2 * (l2 - l1));
    for (std::size_t j = 0; j < n; ++j) out[j] = c0 * b[j] + c1 * (*t1)[j] + c2 * (*t2)[j];
  } else if (known.size() == 1) {
    const auto& [l1, t1] = known.front();
    const double c = lambda / l1;
    for (std::size_t j = 0; j < n; ++j) out[j] = b[j] + c * ((*t1)[j] - b[j]);
  } else if (prev_step_ > 0 && lambda <= 8 * prev_step_ && prev_base_solutions_.size() == n) {
    // This base is the previous call's accepted trial one step later, so B − (previous base,
    // shifted) is the previous accepted step's effect: a secant along λ.
    const double c = lambda / prev_step_;
    for (std::size_t j = 0; j < n; ++j) out[j] = b[j] + c * (b[j] - prev_base_solutions_[std::min(j + 1, n - 1)]);
  } else {
    out = b;
  }
}

void AmpcRti::trial_sequence(double alpha_ct, double alpha_yaw, std::vector<model::TurbineCommands>& out) const {
  out = seq_;
  const std::size_t nt = setup_.n_turbines;
  for (std::size_t j = 0; j < out.size(); ++j) {
    for (std::size_t t = 0; t < nt; ++t) {
      out[j].ct_prime[t] += alpha_ct * grad_[j][static_cast<Eigen::Index>(t)];
      out[j].yaw[t] += alpha_yaw * grad_[j][static_cast<Eigen::Index>(nt + t)] * kDeg;  // step in deg
    }
    if (config_.ct_rate_limit_per_step == 0) project_onto_bounds(out[j], setup_.bounds);
  }
  if (config_.ct_rate_limit_per_step > 0) {  // [AMPC-code] update_beta.m, then betalim.m
    limit_ct_rate(out);
    for (auto& q : out) project_onto_bounds(q, setup_.bounds);
    limit_ct_rate(out);
  }
}

void AmpcRti::limit_ct_rate(std::vector<model::TurbineCommands>& seq) const {
  const double r = config_.ct_rate_limit_per_step;
  for (std::size_t t = 0; t < setup_.n_turbines; ++t) {
    double prev = applied_.ct_prime[t];
    for (auto& q : seq) {
      q.ct_prime[t] = std::clamp(q.ct_prime[t], prev - r, prev + r);
      prev = q.ct_prime[t];
    }
  }
}

bool AmpcRti::base_reversed() const {
  return config_.reject_reversed_flow && workers_.front().predictor->min_rotor_velocity() <= 0;
}

double AmpcRti::fall_back(const model::FlowState& x0, const model::TurbineCommands& applied) {
  // The step sizes learnt on the dropped plan say nothing about the new one: start again from α_0.
  // Nor does the previous call's step about this base (no secant guess for the trials).
  alpha_ct_ = alpha_ct0_;
  alpha_yaw_ = alpha_yaw0_;
  prev_step_ = 0;
  for (int level = 1;; ++level) {
    model::TurbineCommands hold = level == 1 ? applied : setup_.initial_commands;
    project_onto_bounds(hold, setup_.bounds);
    for (auto& q : seq_) q = hold;
    Worker& w = workers_.front();
    expand(seq_, w.full);
    stats_.base_failures = level;
    try {
      const double j = w.predictor->simulate(x0, w.full, true, nullptr, false);
      if (!base_reversed() || level == 2) return j;  // with greedy reversing too there is nothing safer
    } catch (const NumericalError&) {
      if (level == 2) {
        // No plan survives the horizon, not even the baseline: apply the baseline without an
        // optimisation (a controller does not stop the farm); whether the flow really breaks
        // down is then the plant's to report.
        stats_.base_failures = 3;
        return 0.0;
      }
    }
  }
}

long AmpcRti::linear_solves() const {
  long s = 0;
  for (const auto& w : workers_) s += w.predictor->linear_solves();
  return s;
}

void AmpcRti::finish_stats(long solves0) {
  stats_.failed_trials = 0;
  stats_.reversed_trials = 0;
  for (auto& w : workers_) {
    stats_.failed_trials += std::exchange(w.failed_trials, 0);
    stats_.reversed_trials += std::exchange(w.reversed_trials, 0);
    stats_.terminal_failures += std::exchange(w.terminal_failures, 0);
  }
  stats_.linear_solves = linear_solves() - solves0;
}

double AmpcRti::predict_base(const model::FlowState& x0, const model::TurbineCommands& applied, bool shifted, long k0) {
  Worker& w = workers_.front();
  Stopwatch sw;
  expand(seq_, w.full);
  // Warm starts: the trajectory the applied input came from (the previous call's accepted
  // trial, or its base), one step later.
  const bool warm = warm_.size() + 1 == w.full.size();
  if (warm && shifted) {
    const std::size_t r = std::min<std::size_t>(static_cast<std::size_t>(config_.receding_steps), warm_.size());
    std::rotate(warm_.begin(), warm_.begin() + static_cast<std::ptrdiff_t>(r), warm_.end());
    for (std::size_t j = warm_.size() - r; j < warm_.size(); ++j) warm_[j] = warm_[warm_.size() - r - 1];
    w.predictor->shift_adjoint_warm_start(r);
  }
  double j0 = 0;
  for (auto& x : workers_) x.predictor->clear_terminal_reward();  // the base is 𝒥 alone (its terminal term is 0)
  try {
    j0 = w.predictor->simulate(x0, w.full, true, warm ? &warm_ : nullptr, true);
    if (base_reversed()) j0 = fall_back(x0, applied);
  } catch (const NumericalError&) {
    // The kept plan breaks the model down within the horizon (the WFSim scheme fails or the flow
    // diverges, e.g. a rotor's flow reverses and runs away): replace it by the plan that changes
    // nothing, holding the inputs applied last; if that breaks down too, by the greedy inputs
    // (setup.initial_commands, the baseline), applied without an optimisation if even that fails.
    j0 = fall_back(x0, applied);
  }
  stats_.krylov_forward += w.predictor->krylov_iterations() - k0;
  stats_.forward_s += sw.seconds();
  stats_.forward_simulations += 1;
  return j0;
}

double AmpcRti::adjoint_gradient() {
  Worker& w = workers_.front();
  const auto nt = static_cast<Eigen::Index>(setup_.n_turbines);
  const std::size_t nc = seq_.size();
  Stopwatch sw;
  const long k0 = w.predictor->krylov_iterations();
  if (steady_) {
    // Terminal reward: SFO's steady sensitivity at the base prediction's terminal state, with its
    // last input as the reference; the gradient and every trial then include it.
    const model::TurbineCommands& q_last = w.full.back();
    try {
      steady_->linearize(w.predictor->terminal_state(), q_last);
      const Eigen::VectorXd& slope = steady_->adjoint(Eigen::VectorXd::Ones(nt));
      for (auto& x : workers_) x.predictor->set_terminal_reward(config_.terminal_weight, slope, q_last);
    } catch (const solver::LinearSolverFailure&) {
      // K singular at this terminal state: no terminal reward this call.
    }
  }
  // The second worker, idle until the line search, assembles the adjoint's terms ahead of the sweep.
  w.predictor->gradient(w.full, adjoint_, grad_full_, workers_.size() > 1 ? workers_[1].predictor.get() : nullptr);
  stats_.krylov_adjoint += w.predictor->krylov_iterations() - k0;
  const double terminal = w.terminal ? steady_terminal_at_base() : 0.0;
  grad_.resize(nc);
  for (std::size_t j = 0; j < nc; ++j) grad_[j] = grad_full_[j];
  for (std::size_t j = nc; j < grad_full_.size(); ++j) grad_[nc - 1] += grad_full_[j];  // q_j = q_{Nc-1}
  for (auto& g : grad_) g.tail(nt) *= kDeg;  // yaw gradient per degree (controllers.md §0.2)
  stats_.adjoint_s += sw.seconds();
  return terminal;
}

double AmpcRti::steady_terminal_at_base() {
  Worker& w = workers_.front();
  terminal_active_ = false;
  // Newton from the previous base's steady state (a nearby input's), else from the predicted
  // terminal state; the second if the first fails.
  for (int attempt = have_anchor_ ? 0 : 1; attempt < 2; ++attempt) {
    try {
      SteadyTerminalCost::Value v =
          w.terminal->evaluate(attempt == 0 ? terminal_anchor_ : w.predictor->terminal_state(), w.full.back(), true);
      grad_full_.back() += v.gradient;  // ∂T/∂q_{Np−1} (yaw per radian, as grad_full_)
      terminal_anchor_ = std::move(v.steady);
      have_anchor_ = true;
      terminal_active_ = true;
      stats_.terminal_value = v.value;
      stats_.terminal_power = v.farm_power_w;
      return v.value;
    } catch (const NumericalError&) {
      ++stats_.terminal_failures;
    }
  }
  return 0.0;  // no steady state found near the base's last input: no terminal cost this call
}

void AmpcRti::optimise_initial_guess(const model::TurbineCommands& applied) {
  model::TurbineCommands q = applied;
  project_onto_bounds(q, setup_.bounds);
  try {
    constexpr double kDeg2PerRad2 = (180.0 / std::numbers::pi) * (180.0 / std::numbers::pi);
    const SteadyOptimumRequest request{config_.initial_guess_objective, config_.terminal_p_ref_w, config_.terminal_mu,
                                       config_.terminal_mu_yaw_per_deg2 * kDeg2PerRad2,
                                       config_.initial_guess_verify_steps};
    guess_ = steady_optimiser()(setup_.model_params, base().model().solver_options(), setup_.bounds, q, request);
    project_onto_bounds(guess_, setup_.bounds);
    have_guess_ = true;
    for (auto& s : seq_) s = guess_;
  } catch (const NumericalError&) {
    // No steady optimum from here: the plan starts from the held inputs, as without a guess.
  }
}

AmpcRti::Step AmpcRti::line_search(const model::FlowState& x0, double j0) {
  const auto nt = static_cast<Eigen::Index>(setup_.n_turbines);
  const std::size_t nc = seq_.size();
  Step step;
  step.power = j0;
  // Gradient projection for the normalisation: drop components pushing out of the box.
  std::vector<Eigen::VectorXd> gp = grad_;
  const auto& b = setup_.bounds;
  constexpr double eps = 1e-9;
  for (std::size_t j = 0; j < nc; ++j) {
    for (Eigen::Index t = 0; t < nt; ++t) {
      const double c = seq_[j].ct_prime[static_cast<std::size_t>(t)];
      if ((c >= b.ct_max - eps && gp[j][t] > 0) || (c <= b.ct_min + eps && gp[j][t] < 0)) gp[j][t] = 0;
      const double y = seq_[j].yaw[static_cast<std::size_t>(t)];
      if ((y >= b.yaw_max - eps && gp[j][nt + t] > 0) || (y <= b.yaw_min + eps && gp[j][nt + t] < 0)) gp[j][nt + t] = 0;
    }
  }
  const double gmax_ct = max_abs(gp, 0, nt);
  const double gmax_yaw = max_abs(gp, nt, nt);
  const bool shared = config_.step_normalisation == StepNormalisation::shared;
  // The step sizes α_ν, α_γ for first steps δ_ν, δ_γ (§2.3 step 1; shared: §2.3a item 1).
  const auto alphas = [&](double delta_ct, double delta_yaw_deg) {
    const double a_ct = gmax_ct > 0 ? delta_ct / gmax_ct : 0.0;
    if (shared) return std::pair{a_ct, a_ct * kSharedYawAlphaRatio};
    return std::pair{a_ct, gmax_yaw > 0 ? delta_yaw_deg / gmax_yaw : 0.0};
  };
  if (config_.step_rule == StepRule::fixed) {
    // No trial is simulated: the plan is applied as the step makes it, so there is no accepted
    // trial and no predicted power of it to report (NaN = not computed).
    const auto [a_ct, a_yaw] = alphas(config_.fixed_step_ct, config_.fixed_step_yaw_deg);
    trial_sequence(a_ct, a_yaw, step.plan);
    step.power = std::numeric_limits<double>::quiet_NaN();
    return step;
  }
  if (first_) {
    std::tie(alpha_ct0_, alpha_yaw0_) = alphas(config_.init_step_ct, config_.init_step_yaw_deg);
    alpha_ct_ = alpha_ct0_;
    alpha_yaw_ = alpha_yaw0_;
  }
  const double a_ct = 8.0 * alpha_ct_;
  const double a_yaw = 8.0 * alpha_yaw_;
  const long m_max = config_.max_trials;
  // Step length λ_t = 2^-t · (8 α) of trial t along the raw gradient, in C'_T's α (yaw's α keeps
  // a constant ratio to it), or in yaw's if C'_T is not updated.
  const double lambda0 = a_ct > 0 ? a_ct : a_yaw;
  const auto lambda_of = [&](long t) { return lambda0 * std::ldexp(1.0, static_cast<int>(-t)); };
  std::vector<std::vector<model::TurbineCommands>> q(static_cast<std::size_t>(m_max) + 1);
  std::vector<double> jm(static_cast<std::size_t>(m_max) + 1, 0.0);
  trial_solutions_.resize(static_cast<std::size_t>(m_max) + 1);
  std::vector<std::tuple<long, double, const std::vector<Eigen::VectorXd>*>> known;  // trials simulated so far
  jm[0] = j0;
  long stop = 0;        // m at which the rule stopped (0: ran out of trials)
  long evaluated = 0;   // trials simulated (speculative ones included)
  const std::size_t width = workers_.size();
  long krylov0 = 0;
  for (auto& w : workers_) krylov0 += w.predictor->krylov_iterations();
  const long trials_before = stats_.trials;  // of the earlier iterations of this update
  for (long m = 1; m <= m_max && stop == 0; m += static_cast<long>(width)) {
    // Trials m, m+1 (one per worker) concurrently; each is an independent prediction.
    const long last = std::min<long>(m + static_cast<long>(width) - 1, m_max);
    for (long t = m; t <= last; ++t) {
      const double f = std::ldexp(1.0, static_cast<int>(-t));
      trial_sequence(a_ct * f, a_yaw * f, q[static_cast<std::size_t>(t)]);
    }
    // A trial's guess uses only the trials of earlier pairs (1-2, 3-4, ...), whatever the number
    // of threads, so one and two threads compute the same numbers.
    std::vector<std::pair<double, const std::vector<Eigen::VectorXd>*>> before;
    for (const auto& [tk, lk, sk] : known)
      if (tk < 2 * ((m - 1) / 2) + 1) before.emplace_back(lk, sk);
    // Trial t on worker t − m: a thread writes only its worker, q's and jm's entry t and
    // trial_solutions_[t]; everything else it reads is not written until the threads are joined.
    const auto run = [&](long t) {
      Worker& w = workers_[static_cast<std::size_t>(t - m)];
      const auto ut = static_cast<std::size_t>(t);
      trial_guess(lambda_of(t), before, w.guess);
      jm[ut] = evaluate(w, x0, q[ut], trial_solutions_[ut]);
    };
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(width);
    for (long t = m + 1; t <= last; ++t)
      pool.emplace_back([&, t] {
        try {
          run(t);
        } catch (...) {
          errors[static_cast<std::size_t>(t - m)] = std::current_exception();
        }
      });
    try {
      run(m);
    } catch (...) {
      errors[0] = std::current_exception();
    }
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
    evaluated += last - m + 1;
    for (long t = m; t <= last; ++t)
      if (std::isfinite(jm[static_cast<std::size_t>(t)]) && lambda0 > 0)
        known.emplace_back(t, lambda_of(t), &trial_solutions_[static_cast<std::size_t>(t)]);
    for (long t = m; t <= last; ++t) {
      stats_.trials = trials_before + t;
      const auto ut = static_cast<std::size_t>(t);
      if (t >= 2 && jm[ut - 1] > j0 && jm[ut] < jm[ut - 1]) {
        stop = t;
        break;
      }
    }
  }
  for (auto& w : workers_) stats_.krylov_trials += w.predictor->krylov_iterations();
  stats_.krylov_trials -= krylov0;
  const long l = stats_.trials - trials_before;
  alpha_ct_ = a_ct * std::ldexp(1.0, static_cast<int>(-l));  // the last trial's α
  alpha_yaw_ = a_yaw * std::ldexp(1.0, static_cast<int>(-l));
  stats_.forward_simulations += evaluated;
  // The accepted trial: the last one before the power fell, or the smallest if every trial rose.
  long accept = 0;
  if (stop > 0)
    accept = stop - 1;
  else if (jm[static_cast<std::size_t>(m_max)] > j0)
    accept = m_max;
  if (accept > 0) {
    const auto ua = static_cast<std::size_t>(accept);
    step.lambda = lambda_of(accept);
    step.plan = std::move(q[ua]);
    warm_.swap(trial_solutions_[ua]);
    step.from_trial = true;
    step.power = jm[ua];
    stats_.accepted_trial = accept;
  }
  return step;
}

void AmpcRti::optimise(const model::FlowState& x0, const model::TurbineCommands& applied, bool shifted) {
  stats_ = {};
  applied_ = applied;
  hold_next_ = false;
  const long solves0 = linear_solves();
  const std::size_t nc = seq_.size();
  Step step;
  for (long it = 1; it <= config_.iterations_per_update; ++it) {
    // Base prediction of the shifted sequence (or of its fallback); from the second iteration on,
    // of the plan the last one accepted, from that trial's own trajectory (warm_: the Krylov
    // solves start at their solutions) and the adjoint of the last sweep (unshifted warm starts).
    const long k0 = base().krylov_iterations();
    const double j0 = predict_base(x0, applied, it == 1 && shifted, k0);
    stats_.iterations = it;
    if (stats_.base_failures == 3) {  // nothing to optimise: greedy is applied as it is
      warm_.clear();  // no trajectory to start the next prediction from
      base_solutions_.clear();
      prev_step_ = 0;
      finish_stats(solves0);
      return;
    }
    base_solutions_ = base().solutions();
    // The no-change shortcut depends on the base's power alone; when it fires nothing uses the
    // gradient (no line search, no step), so the adjoint is not computed then (issue 17: it was half
    // of a frozen update). Its warm starts stay those of the last adjoint computed.
    const bool shortcut =
        it == 1 && config_.dp_norm > 0 && !first_ && std::abs(j0 - prev_base_) <= config_.dp_norm * std::abs(prev_base_);
    if (it == 1) prev_base_ = j0;
    // Its adjoint gradient (and the base's steady terminal cost), unless the shortcut fires.
    const double j0_total = shortcut ? j0 : j0 + adjoint_gradient();
    if (it == 1) stats_.horizon_power = j0_total;
    // The line search (or the fixed step), unless the no-change shortcut fires.
    Stopwatch sw;
    step = Step{};
    step.power = j0_total;
    if (shortcut) {
      // [AMPC-code] AMPC.m: no line search, α back to α_0; the author's freeze also applies q_0 for
      // the N_r steps and does not shift before the next call.
      alpha_ct_ = alpha_ct0_;
      alpha_yaw_ = alpha_yaw0_;
      stats_.frozen = 1;
      if (config_.freeze_rule == FreezeRule::author) {
        hold_next_ = true;
        const std::size_t nr = std::min<std::size_t>(static_cast<std::size_t>(config_.receding_steps), nc);
        for (std::size_t j = 1; j < nr; ++j) seq_[j] = seq_[0];
      }
    } else {
      if (it > 1) prev_step_ = 0;  // this base is not the previous call's accepted trial shifted: no secant
      step = line_search(x0, j0_total);
      first_ = false;
    }
    if (!step.plan.empty()) seq_ = std::move(step.plan);
    if (!step.from_trial) warm_ = base_solutions_;
    stats_.line_search_s += sw.seconds();
    stats_.accepted_power = step.power;
    if (shortcut || !step.from_trial || stats_.base_failures != 0) break;  // nothing new to iterate from
  }
  // Secant for the next call's first trials: only when this call's base was the shifted plan's own
  // prediction (no fallback) and a line-search step was taken.
  prev_step_ = stats_.base_failures == 0 ? step.lambda : 0.0;
  prev_base_solutions_.swap(base_solutions_);
  finish_stats(solves0);
}

model::TurbineCommands AmpcRti::update(const Measurements& m) {
  if (since_optimise_ % config_.receding_steps == 0) {
    const bool shifted = since_optimise_ > 0 && !hold_next_;
    if (shifted) {
      shift(seq_, config_.receding_steps);
      if (config_.shift_fill == ShiftFill::initial_guess && have_guess_) {  // append the guess, not the last input
        const std::size_t r = std::min<std::size_t>(static_cast<std::size_t>(config_.receding_steps), seq_.size());
        for (std::size_t j = seq_.size() - r; j < seq_.size(); ++j) seq_[j] = guess_;
      }
    }
    double guess_s = 0;
    if (since_optimise_ == 0 && config_.initial_guess == InitialGuess::steady_optimum) {
      Stopwatch sw;
      optimise_initial_guess(m.applied ? *m.applied : seq_.front());
      guess_s = sw.seconds();
    }
    optimise(*m.flow_estimate, m.applied ? *m.applied : seq_.front(), shifted);
    stats_.initial_guess_s = guess_s;
    apply_index_ = 0;
  } else {
    ++apply_index_;
    stats_ = {};
  }
  ++since_optimise_;
  model::TurbineCommands q = seq_[apply_index_];
  project_onto_bounds(q, setup_.bounds);
  return q;
}

std::vector<std::string> AmpcRti::signal_names() const {
  return {"horizon_power_Wstep", "accepted_power_Wstep", "trials", "accepted_trial", "forward_simulations",
          "linear_solves", "forward_s", "adjoint_s", "line_search_s", "krylov_forward", "krylov_adjoint",
          "krylov_trials", "failed_trials", "reversed_trials", "base_failures", "frozen", "iterations",
          "terminal_Wstep", "terminal_power_W", "terminal_failures", "initial_guess_s"};
}

void AmpcRti::signals(std::span<double> out) const {
  const auto& s = stats_;
  const double v[] = {s.horizon_power, s.accepted_power, static_cast<double>(s.trials),
                      static_cast<double>(s.accepted_trial), static_cast<double>(s.forward_simulations),
                      static_cast<double>(s.linear_solves), s.forward_s, s.adjoint_s, s.line_search_s,
                      static_cast<double>(s.krylov_forward), static_cast<double>(s.krylov_adjoint),
                      static_cast<double>(s.krylov_trials), static_cast<double>(s.failed_trials), static_cast<double>(s.reversed_trials),
                      static_cast<double>(s.base_failures), static_cast<double>(s.frozen), static_cast<double>(s.iterations),
                      s.terminal_value, s.terminal_power, static_cast<double>(s.terminal_failures), s.initial_guess_s};
  std::copy(v, v + std::min<std::size_t>(out.size(), std::size(v)), out.begin());
}

nlohmann::json AmpcRti::stats() const {
  const auto& s = stats_;
  return {{"forward_simulations", s.forward_simulations}, {"trials", s.trials}, {"linear_solves", s.linear_solves},
          {"accepted_trial", s.accepted_trial}, {"failed_trials", s.failed_trials}, {"reversed_trials", s.reversed_trials}, {"base_failures", s.base_failures}, {"frozen", s.frozen}, {"horizon_power_Wstep", s.horizon_power},
          {"iterations", s.iterations}, {"terminal_Wstep", s.terminal_value}, {"terminal_power_W", s.terminal_power},
          {"terminal_failures", s.terminal_failures}, {"initial_guess_s", s.initial_guess_s},
          {"forward_s", s.forward_s}, {"adjoint_s", s.adjoint_s}, {"line_search_s", s.line_search_s}};
}

nlohmann::json AmpcRti::config_json() const {
  const auto& c = config_;
  return {{"horizon_steps", c.horizon_steps}, {"control_horizon_steps", c.control_horizon_steps},
          {"receding_steps", c.receding_steps}, {"step_rule", std::string(to_string(c.step_rule))}, {"init_step_ct", c.init_step_ct},
          {"init_step_yaw_deg", c.init_step_yaw_deg}, {"max_trials", c.max_trials}, {"dp_norm", c.dp_norm},
          {"adjoint_indexing", std::string(to_string(c.adjoint_indexing))},
          {"convective_jacobian_at", std::string(to_string(c.convective_jacobian_at))},
          {"fixed_step_ct", c.fixed_step_ct}, {"fixed_step_yaw_deg", c.fixed_step_yaw_deg}, {"threads", c.threads},
          {"reject_reversed_flow", c.reject_reversed_flow}, {"freeze_rule", std::string(to_string(c.freeze_rule))},
          {"step_normalisation", std::string(to_string(c.step_normalisation))}, {"ct_rate_limit_per_step", c.ct_rate_limit_per_step},
          {"prediction_first_step_relaxed", std::string(to_string(c.prediction_first_step_relaxed))},
          {"resolved_prediction_first_step_relaxed", workers_.empty() ? nlohmann::json() : nlohmann::json(relaxed_first_step_)}, {"terminal_weight", c.terminal_weight},
          {"terminal_cost", std::string(to_string(c.terminal_cost))}, {"terminal_p_ref_w", c.terminal_p_ref_w},
          {"terminal_mu", c.terminal_mu}, {"terminal_mu_yaw_per_deg2", c.terminal_mu_yaw_per_deg2},
          {"initial_guess", std::string(to_string(c.initial_guess))}, {"initial_guess_ct_prime", c.initial_guess_ct_prime},
          {"initial_guess_yaw_deg", c.initial_guess_yaw_deg}, {"shift_fill", std::string(to_string(c.shift_fill))},
          {"initial_guess_objective", std::string(to_string(c.initial_guess_objective))},
          {"initial_guess_verify_steps", c.initial_guess_verify_steps},
          {"iterations_per_update", c.iterations_per_update},
          {"resolved_initial_guess", have_guess_ ? nlohmann::json{{"ct_prime", guess_.ct_prime}, {"yaw_deg", yaw_deg(guess_)}}
                                                 : nlohmann::json()},
          {"krylov_rel_tol", c.krylov_rel_tol > 0 ? c.krylov_rel_tol : setup_.solver_options.krylov_rel_tol}};
}

}  // namespace wflab::control
