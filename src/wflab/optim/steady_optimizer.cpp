#include "wflab/optim/steady_optimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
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
  std::function<void(const PathPoint&)> on_improving;  // told of each (PathChecks' prober)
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
      if (run.on_improving) run.on_improving(run.improving.back());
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
  p.reserve(static_cast<std::size_t>(std::max(steps, 0L)));
  TimeStepped t;
  // A held inflow: a step depends on the state (fields, x, x_prev, x_prev2) and q only. A step
  // from x = x_prev (bit for bit) starts its solve from x and ignores x_prev2; if it returns x
  // again, the next step gets the same input and returns the same: the time stepping is at a
  // fixed point and every later step gives this state and this power (time and step count aside).
  const bool held = model_->params().inflow_schedule.empty();
  const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
  };
  try {
    for (long k = 0; k < steps; ++k) {
      const bool from_rest = held && s.step > 0 && same(s.x, s.x_prev);
      p.push_back(model_->step(s, q).total_power());
      if (from_rest && same(s.x, s.x_prev)) {
        t.skipped_steps = steps - 1 - k;
        for (long j = k + 1; j < steps; ++j) {  // what the steps left would do to the state
          p.push_back(p.back());
          s.time_s = s.time_s + model_->params().dt;
          ++s.step;
        }
        break;
      }
    }
  } catch (const NumericalError&) {
    return std::nullopt;
  }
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
// steady power `steady_power` (OptimizerOptions::verify_steps and verify_rel_tol). Its outcome
// depends on nothing but its arguments (the time stepping of a held case is a function of the
// state and q), so checks can run on any objective of the case, on any thread.
struct Check {
  bool reachable = false;
  std::string note;
  std::optional<double> stepped;
  std::optional<model::FlowState> reached;
  double seconds = 0.0;
  long skipped_steps = 0;
};

Check reaches(SteadyObjective& objective, const model::FlowState& reference, const model::TurbineCommands& q,
              double steady_power, const OptimizerOptions& o) {
  const Stopwatch sw;
  Check c;
  auto t = objective.time_step(reference, q, o.verify_steps);
  c.seconds = sw.seconds();
  if (!t) {
    c.note = "the time stepping diverges";
    return c;
  }
  c.stepped = t->farm_power_w;
  c.skipped_steps = t->skipped_steps;
  const double diff = std::abs(t->farm_power_w - steady_power) / std::abs(steady_power);
  const bool settled = t->last_100_rel_change < 1e-6, same = diff < o.verify_rel_tol;
  if (!settled) c.note = "the time stepping has not settled";
  else if (!same) c.note = "the time stepping settles at another state";
  c.reachable = settled && same;
  if (c.reachable) c.reached = std::move(t->state);
  return c;
}

// The checks of one start's end point and the bisection of its path, run by up to
// OptimizerOptions::check_threads at once. The sequence of checks whose outcome is used is the
// sequential one (the end point, then the midpoints of the bisection); with more threads, the
// checks the next step may need are run beside it (the first midpoint beside the end point, the
// midpoint of the upper half beside each midpoint) and their outcome is used only if the
// sequential bisection asks for that point. So the result does not depend on the thread count.
class PathChecks {
 public:
  PathChecks(SteadyObjective& objective, const model::FlowState& reference, const OptimizerOptions& o,
             StartResult& r)
      : reference_(reference), o_(o), r_(r) {
    objectives_.push_back(&objective);
  }

  struct Point {
    std::ptrdiff_t key;  // a path index, or -2 for the end point
    const model::TurbineCommands* q;
    double power;
  };

  // The checks of `points` not yet run, at once (one thread each, up to check_threads).
  void run(const std::vector<Point>& points) {
    std::vector<Point> todo;
    for (const Point& p : points)
      if (!done_.count(p.key)) todo.push_back(p);
    const std::size_t width = std::min(todo.size(), static_cast<std::size_t>(std::max(o_.check_threads, 1)));
    for (std::size_t k = 0; k < todo.size(); k += width) {
      const std::size_t m = std::min(width, todo.size() - k);
      while (objectives_.size() < m) {
        owned_.push_back(objectives_.front()->clone());
        objectives_.push_back(owned_.back().get());
      }
      std::vector<Check> out(m);
      std::vector<std::exception_ptr> errors(m);
      const auto one = [&](std::size_t j) {
        try {
          out[j] = reaches(*objectives_[j], reference_, *todo[k + j].q, todo[k + j].power, o_);
        } catch (...) {
          errors[j] = std::current_exception();
        }
      };
      std::vector<std::thread> threads;
      for (std::size_t j = 1; j < m; ++j) threads.emplace_back(one, j);
      one(0);
      for (std::thread& t : threads) t.join();
      for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
      for (std::size_t j = 0; j < m; ++j) {
        r_.time_step_seconds += out[j].seconds;
        r_.skipped_time_steps += out[j].skipped_steps;
        ++r_.checks_run;
        done_.emplace(todo[k + j].key, std::move(out[j]));
      }
    }
  }

  // Outcomes of checks run elsewhere (PathProber), keyed by path index.
  void take(std::map<std::ptrdiff_t, Check> done) {
    for (auto& [key, c] : done) {
      r_.time_step_seconds += c.seconds;
      r_.skipped_time_steps += c.skipped_steps;
      ++r_.checks_run;
      done_.emplace(key, std::move(c));
    }
  }

  [[nodiscard]] const Check* known(std::ptrdiff_t key) const {
    const auto it = done_.find(key);
    return it == done_.end() ? nullptr : &it->second;
  }

  // The outcome of a point's check (run() first), counted as one of the start's checks.
  Check& use(std::ptrdiff_t key) {
    ++r_.reachability_checks;
    return done_.at(key);
  }

 private:
  const model::FlowState& reference_;
  const OptimizerOptions& o_;
  StartResult& r_;
  std::vector<SteadyObjective*> objectives_;
  std::vector<std::unique_ptr<SteadyObjective>> owned_;
  std::map<std::ptrdiff_t, Check> done_;
};

// While NLopt searches, one thread checks the points of the path the bisection would check if
// the search ended now (its end point unreachable), on its own objective: the checks of a path
// index do not change as the path grows, so each outcome is kept for the bisection after the
// search, which uses those it asks for (PathChecks::take()). Where the end points are reachable
// (no bisection) these checks are wasted, so it runs only with speculate_bisection.
class PathProber {
 public:
  PathProber(const SteadyObjective& objective, const model::FlowState& reference, const OptimizerOptions& o,
             const model::TurbineCommands& initial, double initial_power)
      : objective_(objective.clone()), reference_(reference), o_(o) {
    points_.push_back({initial, initial_power});
    thread_ = std::thread([this] { loop(); });
  }
  ~PathProber() { halt(); }
  PathProber(const PathProber&) = delete;
  PathProber& operator=(const PathProber&) = delete;

  void add(const StartRun::PathPoint& p) {
    {
      const std::lock_guard<std::mutex> g(lock_);
      points_.push_back(p);
    }
    wake_.notify_one();
  }
  // Ends the thread after its current check; the outcomes by path index (rethrows a check's error).
  std::map<std::ptrdiff_t, Check> stop() {
    halt();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return std::move(done_);
  }

 private:
  // The next check of the bisection of the current path (hi = its last point, taken as
  // unreachable; lo = −1), going by the outcomes known; −1 if it needs none.
  std::ptrdiff_t next() const {
    std::ptrdiff_t lo = -1, hi = static_cast<std::ptrdiff_t>(points_.size()) - 1;
    while (hi - lo > 1) {
      const std::ptrdiff_t mid = (lo + hi) / 2;
      const auto it = done_.find(mid);
      if (it == done_.end()) return mid;
      (it->second.reachable ? lo : hi) = mid;
    }
    return -1;
  }
  void halt() {
    {
      const std::lock_guard<std::mutex> g(lock_);
      stop_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  void loop() {
    std::unique_lock<std::mutex> g(lock_);
    for (;;) {
      std::ptrdiff_t k = -1;
      wake_.wait(g, [&] { return stop_ || (k = next()) >= 0; });
      if (stop_) return;
      const StartRun::PathPoint p = points_[static_cast<std::size_t>(k)];
      g.unlock();
      Check c;
      try {
        c = reaches(*objective_, reference_, p.q, p.farm_power_w, o_);
      } catch (...) {
        g.lock();
        error_ = std::current_exception();
        return;
      }
      g.lock();
      done_.emplace(k, std::move(c));
    }
  }

  std::unique_ptr<SteadyObjective> objective_;
  const model::FlowState& reference_;
  const OptimizerOptions& o_;
  std::mutex lock_;
  std::condition_variable wake_;
  std::vector<StartRun::PathPoint> points_;  // the path so far (index 0: the initial point)
  std::map<std::ptrdiff_t, Check> done_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;
};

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
  std::unique_ptr<PathProber> prober;  // checks of the path while NLopt searches (PathProber)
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
    if (o.verify_steps > 0 && o.check_threads > 1 && o.speculate_bisection) {
      prober = std::make_unique<PathProber>(objective, reference, o, r.initial, r.initial_farm_power_w);
      run.on_improving = [&prober](const StartRun::PathPoint& p) { prober->add(p); };
    }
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
  PathChecks checks(objective, reference, o, r);
  if (prober) checks.take(prober->stop());
  constexpr std::ptrdiff_t kEnd = -2;
  // Bisection over the path for its last reachable point (reachability assumed to hold up to
  // some point of the path and fail after it): lo reachable (or -1), hi unreachable (checked).
  // Each point is checked against the steady power the optimiser saw there: no steady solve, and
  // no risk of a Newton solve from elsewhere landing on another steady state of the same inputs.
  std::ptrdiff_t lo = -1, hi = static_cast<std::ptrdiff_t>(path.size()) - 1;
  const auto point = [&](std::ptrdiff_t i) {
    const StartRun::PathPoint& p = path[static_cast<std::size_t>(i)];
    return PathChecks::Point{i, &p.q, p.farm_power_w};
  };
  // The first point the bisection from (a, b) checks that has no outcome yet, going by the known
  // ones and taking `assumed` as reachable: the check to run beside the one needed now; -1 if none.
  const auto ahead = [&](std::ptrdiff_t a, std::ptrdiff_t b, std::ptrdiff_t assumed) -> std::ptrdiff_t {
    while (b - a > 1) {
      const std::ptrdiff_t mid = (a + b) / 2;
      const Check* c = mid == assumed ? nullptr : checks.known(mid);
      if (mid != assumed && !c) return mid;
      (mid == assumed || c->reachable ? a : b) = mid;
    }
    return -1;
  };
  {
    std::vector<PathChecks::Point> first{{kEnd, &r.best, r.farm_power_w}};
    if (o.check_threads > 1 && o.speculate_bisection) {
      const std::ptrdiff_t k = ahead(lo, hi, kEnd);
      if (k >= 0) first.push_back(point(k));
    }
    checks.run(first);
  }
  {
    const Check& end = checks.use(kEnd);
    r.reachable = end.reachable;
    r.verify_note = end.note;
    r.time_stepped_farm_power_w = end.stepped;
  }
  if (!r.reachable) {
    std::optional<model::FlowState> reached_lo;
    while (hi - lo > 1) {
      const std::ptrdiff_t mid = (lo + hi) / 2;
      if (!checks.known(mid)) {
        std::vector<PathChecks::Point> next{point(mid)};
        const std::ptrdiff_t k = o.check_threads > 1 ? ahead(lo, hi, mid) : -1;  // next if mid is reachable
        if (k >= 0) next.push_back(point(k));
        checks.run(next);
      }
      Check& c = checks.use(mid);
      if (c.reachable) reached_lo = std::move(c.reached);
      (c.reachable ? lo : hi) = mid;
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
  if (o.check_threads < 1) throw ConfigError("check_threads", std::to_string(o.check_threads), "at least 1");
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
