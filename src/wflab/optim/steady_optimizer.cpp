#include "wflab/optim/steady_optimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <thread>

#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/model/sensitivity.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::optim {

namespace {

// Bounds of variable i of q = (C'_T 1..N, yaw 1..N [rad]).
double lower(const control::Bounds& b, std::size_t i, std::size_t n) { return i < n ? b.ct_min : b.yaw_min; }
double upper(const control::Bounds& b, std::size_t i, std::size_t n) { return i < n ? b.ct_max : b.yaw_max; }

double& variable(model::TurbineCommands& q, std::size_t i, std::size_t n) {
  return i < n ? q.ct_prime[i] : q.yaw[i - n];
}
double variable(const model::TurbineCommands& q, std::size_t i, std::size_t n) {
  return i < n ? q.ct_prime[i] : q.yaw[i - n];
}

bool is_free(const std::vector<bool>& free, std::size_t i) { return free.empty() || free[i]; }

nlopt_algorithm nlopt_code(Algorithm a) {
  switch (a) {
    case Algorithm::slsqp: return NLOPT_LD_SLSQP;
    case Algorithm::mma: return NLOPT_LD_MMA;
    case Algorithm::lbfgs: break;
  }
  return NLOPT_LD_LBFGS;
}

// What NLopt's callback needs: the objective, the map between NLopt's scaled free variables
// z ∈ [0, 1] and q, and the record of the start.
struct StartRun {
  SteadyObjective* objective = nullptr;
  const OptimizerOptions* options = nullptr;
  std::vector<std::size_t> index;  // free variable k of z is variable index[k] of q
  model::TurbineCommands q;        // the fixed variables' values; the free ones are overwritten
  double f_scale = 1.0;            // NLopt sees f / f_scale
  StartResult* result = nullptr;
  std::exception_ptr error;
  double best_f = std::numeric_limits<double>::infinity();
  model::TurbineCommands best_q;
  std::vector<double> last_grad;  // NLopt's scaled gradient of the last good evaluation
  struct PathPoint {
    model::TurbineCommands q;
    double farm_power_w = 0.0;  // of the steady state the optimiser saw there
  };
  std::vector<PathPoint> improving;  // every evaluation that improved on the best, in order
  nlopt_opt opt = nullptr;

  void set_from(const double* z) {
    const std::size_t n = q.ct_prime.size();
    const control::Bounds& b = options->bounds;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::size_t i = index[k];
      const double lo = lower(b, i, n), hi = upper(b, i, n);
      variable(q, i, n) = std::clamp(lo + z[k] * (hi - lo), lo, hi);
    }
  }
};

double nlopt_callback(unsigned nz, const double* z, double* grad, void* data) {
  auto& run = *static_cast<StartRun*>(data);
  if (run.error) return HUGE_VAL;
  try {
    run.set_from(z);
    Evaluation e;
    const Stopwatch sw;
    try {
      e = run.objective->evaluate(run.q, grad != nullptr);
    } catch (const NumericalError& err) {
      run.result->failed_solve_seconds += sw.seconds();
      // No steady state reached for these inputs (the time stepping diverges, or Newton and the
      // pseudo-transient phase do not converge): an infeasible point, as a barrier. It is worse
      // than every point seen (the objective of zero power, or twice the best J), with the last
      // good gradient, so the line search steps back; the start goes on from its best point.
      ++run.result->evaluations;
      ++run.result->failed_evaluations;
      if (run.result->first_failure.empty()) run.result->first_failure = err.what();
      if (grad != nullptr)
        for (unsigned k = 0; k < nz; ++k) grad[k] = run.last_grad.empty() ? 0.0 : run.last_grad[k];
      return (run.best_f + std::abs(run.best_f)) / run.f_scale;
    }
    ++run.result->evaluations;
    run.result->solve_seconds.push_back(e.solve_seconds);
    run.result->gradient_seconds += e.gradient_seconds;
    if (e.objective < run.best_f) {
      run.best_f = e.objective;
      run.best_q = run.q;
      run.improving.push_back({run.q, e.farm_power_w});
    }
    if (grad != nullptr) {
      const std::size_t n = run.q.ct_prime.size();
      run.last_grad.resize(nz);
      for (unsigned k = 0; k < nz; ++k) {
        const std::size_t i = run.index[k];
        const double width = upper(run.options->bounds, i, n) - lower(run.options->bounds, i, n);
        grad[k] = e.gradient[static_cast<Eigen::Index>(i)] * width / run.f_scale;
        run.last_grad[k] = grad[k];
      }
    }
    return e.objective / run.f_scale;
  } catch (...) {
    run.error = std::current_exception();
    nlopt_force_stop(run.opt);
    return HUGE_VAL;
  }
}

std::string describe(const std::exception_ptr& p) {
  try {
    std::rethrow_exception(p);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

void project(model::TurbineCommands& q, const control::Bounds& b) {
  for (double& c : q.ct_prime) c = std::clamp(c, b.ct_min, b.ct_max);
  for (double& g : q.yaw) g = std::clamp(g, b.yaw_min, b.yaw_max);
}

}  // namespace

std::string_view to_string(Objective o) { return o == Objective::sfo_cost ? "sfo_cost" : "power"; }
std::string_view to_string(Algorithm a) {
  switch (a) {
    case Algorithm::slsqp: return "slsqp";
    case Algorithm::mma: return "mma";
    case Algorithm::lbfgs: break;
  }
  return "lbfgs";
}

SteadyObjective::SteadyObjective(const model::ModelParams& params, const solver::SolverOptions& options,
                                 Objective objective, const CostWeights& weights, const model::SteadyOptions& steady)
    : objective_(objective), weights_(weights), steady_options_(steady) {
  if (params.turbines.empty()) throw ConfigError("farm.turbines", "none", "at least one turbine to optimise");
  model_ = std::make_unique<model::WindFarmModel>(params, options);
  solver_ = std::make_unique<model::SteadySolver>(*model_);
  sensitivity_ = std::make_unique<model::SteadySensitivity>(*model_);
  warm_ = model_->initial_state();
}

SteadyObjective::~SteadyObjective() = default;

std::unique_ptr<SteadyObjective> SteadyObjective::clone() const {
  return std::make_unique<SteadyObjective>(model_->params(), model_->solver_options(), objective_, weights_,
                                           steady_options_);
}

void SteadyObjective::reset_warm_state() {
  warm_ = model_->initial_state();
  warm_is_steady_ = false;
}

std::size_t SteadyObjective::num_turbines() const noexcept { return model_->num_turbines(); }

Evaluation SteadyObjective::evaluate(const model::TurbineCommands& q, bool with_gradient) {
  Evaluation e;
  e.q = q;
  e.state = warm_;
  Stopwatch sw;
  if (!warm_is_steady_) {
    const int nuv = model_->grid().nu() + model_->grid().nv();
    for (long k = 0; k < kColdStartSteps; ++k) {
      const Eigen::VectorXd before = e.state.x.head(nuv);
      model_->step(e.state, q);
      if ((e.state.x.head(nuv) - before).cwiseAbs().maxCoeff() < kColdStartSettled) break;
    }
  }
  e.report = solver_->solve(*model_, e.state, q, steady_options_);
  e.solve_seconds = sw.seconds();
  if (!e.report.converged)
    throw NumericalError(e.state.step, e.state.time_s, "steady solve (Newton on F_ss)",
                         "not converged after " + std::to_string(e.report.time_steps) + " time steps and " +
                             std::to_string(e.report.newton_iterations) + " Newton iterations (relative residual " +
                             std::to_string(e.report.residual) + ")");
  warm_ = e.state;
  warm_is_steady_ = true;
  e.power_w = model_->outputs(e.state, q).power;
  e.farm_power_w = 0.0;
  for (double p : e.power_w) e.farm_power_w += p;
  const double err = (e.farm_power_w - weights_.p_ref_w) / weights_.p_ref_w;
  e.cost = err * err;
  for (double c : q.ct_prime) e.cost += weights_.mu * c * c;
  for (double g : q.yaw) e.cost += weights_.mu_yaw * g * g;
  e.objective = objective_ == Objective::power ? -e.farm_power_w : e.cost;
  if (!with_gradient) return e;

  sw.restart();
  const std::size_t n = q.ct_prime.size();
  try {
    sensitivity_->linearize(e.state, q);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n));
    const Eigen::VectorXd& dp = sensitivity_->adjoint(ones);  // ∇(1ᵀh), yaw per rad
    if (objective_ == Objective::power) {
      e.gradient = -dp;
    } else {
      const double c = 2.0 * (e.farm_power_w - weights_.p_ref_w) / (weights_.p_ref_w * weights_.p_ref_w);
      e.gradient = c * dp;
      for (std::size_t t = 0; t < n; ++t) {
        e.gradient[static_cast<Eigen::Index>(t)] += 2.0 * weights_.mu * q.ct_prime[t];
        e.gradient[static_cast<Eigen::Index>(n + t)] += 2.0 * weights_.mu_yaw * q.yaw[t];
      }
    }
  } catch (const solver::LinearSolverFailure& err_k) {
    throw NumericalError(e.state.step, e.state.time_s, "steady sensitivity (KLU factorization of K = dF_ss/dX)",
                         err_k.what());
  }
  e.gradient_seconds = sw.seconds();
  return e;
}

std::optional<SteadyObjective::TimeStepped> SteadyObjective::time_step(const model::FlowState& from,
                                                                       const model::TurbineCommands& q, long steps) {
  model::FlowState s = from;
  std::vector<double> p;
  p.reserve(static_cast<std::size_t>(steps));
  try {
    for (long k = 0; k < steps; ++k) p.push_back(model_->step(s, q).total_power());
  } catch (const NumericalError&) {
    return std::nullopt;
  }
  TimeStepped t;
  t.farm_power_w = model_->outputs(s, q).total_power();
  for (std::size_t k = p.size() > 100 ? p.size() - 100 : 0; k < p.size(); ++k)
    t.last_100_rel_change = std::max(t.last_100_rel_change, std::abs(p[k] - t.farm_power_w) / std::abs(t.farm_power_w));
  t.state = std::move(s);
  return t;
}

double kkt_residual(const model::TurbineCommands& q, const Eigen::VectorXd& gradient, const control::Bounds& b,
                    const std::vector<bool>& free) {
  const std::size_t n = q.ct_prime.size();
  double r = 0.0;
  for (std::size_t i = 0; i < 2 * n; ++i) {
    if (!is_free(free, i)) continue;
    const double lo = lower(b, i, n), hi = upper(b, i, n), width = hi - lo;
    const double x = variable(q, i, n);
    double g = gradient[static_cast<Eigen::Index>(i)];
    // Minimisation: at lo a descent direction into the box has g < 0; at hi, g > 0.
    if (x <= lo + 1e-9 * width) g = std::min(g, 0.0);
    if (x >= hi - 1e-9 * width) g = std::max(g, 0.0);
    r = std::max(r, std::abs(g) * width);
  }
  return r;
}

std::vector<Start> random_starts(std::size_t count, std::uint64_t seed, const control::Bounds& b,
                                 const model::TurbineCommands& fixed, const std::vector<bool>& free) {
  std::mt19937_64 rng(seed);
  const std::size_t n = fixed.ct_prime.size();
  std::vector<Start> out;
  for (std::size_t s = 0; s < count; ++s) {
    Start st{"random_" + std::to_string(s + 1), fixed};
    for (std::size_t i = 0; i < 2 * n; ++i) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1), 53 random bits
      if (is_free(free, i)) variable(st.q, i, n) = lower(b, i, n) + u * (upper(b, i, n) - lower(b, i, n));
    }
    out.push_back(std::move(st));
  }
  return out;
}

namespace {

// One start's result and the evaluations optimize() may report as the optimum: at the start's
// best point and at its reachable best (with their steady states).
struct StartOutcome {
  StartResult result;
  std::optional<Evaluation> at_best;
  std::optional<Evaluation> at_reachable_best;
};

// The reachability check of one point: time-stepping from `reference` with q held reaches the
// steady power `steady_power` (OptimizerOptions::verify_steps and verify_rel_tol).
bool reaches(SteadyObjective& objective, const model::FlowState& reference, const model::TurbineCommands& q,
             double steady_power, const OptimizerOptions& o, StartResult& r, std::string& note,
             std::optional<double>& stepped, std::optional<model::FlowState>& reached) {
  const Stopwatch sw;
  auto t = objective.time_step(reference, q, o.verify_steps);
  r.time_step_seconds += sw.seconds();
  ++r.reachability_checks;
  if (!t) {
    note = "the time stepping diverges";
    return false;
  }
  stepped = t->farm_power_w;
  const double diff = std::abs(t->farm_power_w - steady_power) / std::abs(steady_power);
  const bool settled = t->last_100_rel_change < 1e-6, same = diff < o.verify_rel_tol;
  if (!settled) note = "the time stepping has not settled";
  else if (!same) note = "the time stepping settles at another state";
  if (settled && same) reached = std::move(t->state);
  return settled && same;
}

// Everything of one start, on `objective` alone, from `reference`: the initial point, NLopt, the
// best point re-evaluated, its reachability check and, if it is not reachable, the bisection of
// its path. Depends on nothing but its arguments (no other start's warm state), so the starts
// can run on any threads in any order.
StartOutcome run_start(SteadyObjective& objective, const Start& s, const model::FlowState& reference,
                       const std::vector<std::size_t>& index, const OptimizerOptions& o) {
  const std::size_t n = objective.num_turbines();
  StartOutcome out;
  StartResult& r = out.result;
  r.name = s.name;
  r.initial = s.q;
  project(r.initial, o.bounds);
  const Stopwatch sw;
  objective.set_warm_state(reference);
  StartRun run;
  run.objective = &objective;
  run.options = &o;
  run.index = index;
  run.q = r.initial;
  run.result = &r;
  try {
    const Evaluation e0 = objective.evaluate(r.initial);
    ++r.evaluations;
    r.solve_seconds.push_back(e0.solve_seconds);
    r.gradient_seconds += e0.gradient_seconds;
    r.initial_objective = e0.objective;
    r.initial_farm_power_w = e0.farm_power_w;
    r.initial_cost = e0.cost;
    r.kkt_initial = kkt_residual(r.initial, e0.gradient, o.bounds, o.free);
    run.best_f = e0.objective;
    run.best_q = r.initial;
    run.f_scale = std::abs(e0.objective) > 0 ? std::abs(e0.objective) : 1.0;
  } catch (const std::exception& e) {
    r.ok = false;
    r.failure = std::string("at the start: ") + e.what();
    r.nlopt_status = "NOT_RUN";
    r.seconds = r.search_seconds = sw.seconds();
    return out;
  }

  std::vector<double> z(index.size());
  for (std::size_t k = 0; k < index.size(); ++k) {
    const std::size_t i = index[k];
    const double lo = lower(o.bounds, i, n), hi = upper(o.bounds, i, n);
    z[k] = (variable(r.initial, i, n) - lo) / (hi - lo);
  }
  run.opt = nlopt_create(nlopt_code(o.algorithm), static_cast<unsigned>(index.size()));
  nlopt_set_lower_bounds1(run.opt, 0.0);
  nlopt_set_upper_bounds1(run.opt, 1.0);
  nlopt_set_min_objective(run.opt, nlopt_callback, &run);
  nlopt_set_xtol_rel(run.opt, o.x_tol_rel);
  nlopt_set_ftol_rel(run.opt, o.f_tol_rel);
  nlopt_set_maxeval(run.opt, o.max_evaluations);
  double fmin = 0.0;
  const nlopt_result status = nlopt_optimize(run.opt, z.data(), &fmin);
  nlopt_destroy(run.opt);
  r.nlopt_status = nlopt_result_to_string(status);
  if (run.error) {
    r.ok = false;
    r.failure = describe(run.error);
  } else {
    r.ok = status > 0 || status == NLOPT_ROUNDOFF_LIMITED || status == NLOPT_MAXEVAL_REACHED;
    if (!r.ok) r.failure = std::string("NLopt: ") + r.nlopt_status;
  }
  // The best point seen (NLopt's returned x is the same unless it stopped on an error),
  // re-evaluated for its powers and KKT residual.
  r.best = run.best_q;
  std::vector<StartRun::PathPoint> path = std::move(run.improving);
  path.insert(path.begin(), {r.initial, r.initial_farm_power_w});
  try {
    Evaluation e = objective.evaluate(r.best);
    r.gradient_seconds += e.gradient_seconds;
    r.objective = e.objective;
    r.farm_power_w = e.farm_power_w;
    r.cost = e.cost;
    r.power_w = e.power_w;
    r.kkt = kkt_residual(r.best, e.gradient, o.bounds, o.free);
    r.gradient = e.gradient;
    out.at_best = std::move(e);
  } catch (const std::exception& e) {
    r.ok = false;
    r.failure = std::string("re-evaluating the best point: ") + e.what();
  }
  r.search_seconds = sw.seconds();
  if (!r.ok || o.verify_steps <= 0) {
    r.reachable = r.ok;
    r.seconds = sw.seconds();
    return out;
  }

  // Reachability: time-step from the reference steady state with the result held.
  const Stopwatch sw_reach;
  r.verified = true;
  std::optional<model::FlowState> reached;
  r.reachable = reaches(objective, reference, r.best, r.farm_power_w, o, r, r.verify_note, r.time_stepped_farm_power_w,
                        reached);
  if (!r.reachable) {
    // Bisection over the path for its last reachable point (reachability assumed to hold up to
    // some point of the path and fail after it). Each point is checked against the steady power
    // the optimiser saw there: no steady solve, and no risk of a Newton solve from elsewhere
    // landing on another steady state of the same inputs.
    std::ptrdiff_t lo = -1, hi = static_cast<std::ptrdiff_t>(path.size()) - 1;  // hi: unreachable (checked)
    std::optional<model::FlowState> reached_lo;
    while (hi - lo > 1) {
      const std::ptrdiff_t mid = (lo + hi) / 2;
      const StartRun::PathPoint& p = path[static_cast<std::size_t>(mid)];
      std::string note;
      std::optional<double> stepped;
      std::optional<model::FlowState> reached_mid;
      const bool ok_mid = reaches(objective, reference, p.q, p.farm_power_w, o, r, note, stepped, reached_mid);
      if (ok_mid) reached_lo = std::move(reached_mid);
      (ok_mid ? lo : hi) = mid;
    }
    if (lo >= 0) {
      // Re-evaluated from the state its time stepping reached, so that its steady state (the
      // field reported) is the reached one.
      try {
        objective.set_warm_state(*reached_lo);
        Evaluation e = objective.evaluate(path[static_cast<std::size_t>(lo)].q);
        r.gradient_seconds += e.gradient_seconds;
        r.has_reachable_best = true;
        r.reachable_best = e.q;
        r.reachable_objective = e.objective;
        r.reachable_farm_power_w = e.farm_power_w;
        r.reachable_cost = e.cost;
        r.reachable_kkt = kkt_residual(e.q, e.gradient, o.bounds, o.free);
        out.at_reachable_best = std::move(e);
      } catch (const NumericalError&) {
      }
    }
  }
  r.reachability_seconds = sw_reach.seconds();
  r.seconds = sw.seconds();
  return out;
}

}  // namespace

OptimumResult optimize(SteadyObjective& objective, const std::vector<Start>& starts, const OptimizerOptions& o,
                       const model::FlowState* reference_guess) {
  const std::size_t n = objective.num_turbines();
  if (starts.empty()) throw ConfigError("starts", "0", "at least one start");
  for (const Start& s : starts)
    if (s.q.ct_prime.size() != n || s.q.yaw.size() != n)
      throw ConfigError("start '" + s.name + "'", std::to_string(s.q.ct_prime.size()) + " C'_T, " +
                                                      std::to_string(s.q.yaw.size()) + " yaw values",
                        std::to_string(n) + " of each (one per turbine)");
  if (!o.free.empty() && o.free.size() != 2 * n)
    throw ConfigError("free", std::to_string(o.free.size()) + " entries", std::to_string(2 * n) + " (C'_T, then yaw)");
  if (o.threads < 1) throw ConfigError("threads", std::to_string(o.threads), "at least 1");
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < 2 * n; ++i)
    if (is_free(o.free, i)) index.push_back(i);
  if (index.empty()) throw ConfigError("free", "no variable", "at least one free variable");

  OptimumResult out;
  const Stopwatch total;
  // The reference steady state: of the first start whose initial point has one, cold-started
  // (time-stepped from uniform flow, then Newton). Every start begins from it and every
  // reachability check time-steps from it.
  std::optional<model::FlowState> reference;
  std::string first_failure;
  const std::unique_ptr<SteadyObjective> reference_objective = objective.clone();
  if (reference_guess) {
    model::TurbineCommands q = starts.front().q;
    project(q, o.bounds);
    reference_objective->set_warm_state(*reference_guess);
    try {
      reference = reference_objective->evaluate(q, false).state;
    } catch (const NumericalError&) {
      reference_objective->reset_warm_state();  // the cold start below, as without a guess
    }
  }
  for (const Start& s : starts) {
    if (reference) break;
    model::TurbineCommands q = s.q;
    project(q, o.bounds);
    try {
      reference = reference_objective->evaluate(q, false).state;
      break;
    } catch (const NumericalError& e) {
      if (first_failure.empty()) first_failure = e.what();
    }
  }
  if (!reference)
    throw NumericalError(0, 0.0, "steady optimisation", "no start succeeded (first: " + first_failure + ")");

  // The starts, handed out in order to the workers as they come free; each outcome goes to its
  // start's slot, so the order of the results is the order of the starts whatever the timing.
  // Each start gets a fresh objective (its own model, steady solver and sensitivity): the warm
  // state is not the only history they carry, the KLU pivots and the factorization the adjoint
  // is refined with are too, and a start must not see another's.
  const std::size_t workers = std::min(static_cast<std::size_t>(o.threads), starts.size());
  std::vector<StartOutcome> outcomes(starts.size());
  std::vector<std::exception_ptr> errors(starts.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < starts.size(); k = next++) {
      try {
        const std::unique_ptr<SteadyObjective> f = objective.clone();
        outcomes[k] = run_start(*f, starts[k], *reference, index, o);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  bool any = false;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const StartResult& r = outcomes[k].result;
    if (r.ok) {
      if (!any || r.objective < outcomes[out.best_start].result.objective) out.best_start = k;
      any = true;
      if (r.reachable || r.has_reachable_best) {
        const double v = r.reachable ? r.objective : r.reachable_objective;
        const auto& b = out.best_reachable_start;
        const StartResult* rb = b ? &outcomes[*b].result : nullptr;
        if (!rb || v < (rb->reachable ? rb->objective : rb->reachable_objective)) out.best_reachable_start = k;
      }
    }
  }
  if (!any) {
    const std::string why = outcomes.front().result.failure;
    throw NumericalError(0, 0.0, "steady optimisation", "no start succeeded (first: " + why + ")");
  }
  out.best_reachable = outcomes[out.best_start].result.reachable;
  if (out.best_reachable_start) {
    StartOutcome& b = outcomes[*out.best_reachable_start];
    out.best = std::move(b.result.reachable ? *b.at_best : *b.at_reachable_best);
  } else {
    out.best = std::move(*outcomes[out.best_start].at_best);
  }
  for (StartOutcome& s : outcomes) out.starts.push_back(std::move(s.result));
  out.seconds = total.seconds();
  return out;
}

}  // namespace wflab::optim
