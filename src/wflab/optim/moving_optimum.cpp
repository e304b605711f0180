#include "wflab/optim/moving_optimum.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <numbers>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::optim {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string text(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The segment of `times` that t falls in and the weight of its right end: (r, w) with
// t = (1 − w) times[r − 1] + w times[r]; (0, 0) before the first, (last, 0) after the last.
std::pair<std::size_t, double> segment(const std::vector<Waypoint>& w, double t) {
  if (t <= w.front().t_s) return {0, 0.0};
  if (t >= w.back().t_s) return {w.size() - 1, 0.0};
  std::size_t r = 1;
  while (w[r].t_s <= t) ++r;  // w[r − 1].t_s <= t < w[r].t_s
  return {r, (t - w[r - 1].t_s) / (w[r].t_s - w[r - 1].t_s)};
}

double lerp(double a, double b, double w) { return w == 0.0 ? a : a + w * (b - a); }

// CPU time of the calling thread [s] (POSIX CLOCK_THREAD_CPUTIME_ID; 0 if unavailable).
double thread_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string_view kind_of(const OptimumResult& r) {
  if (!r.best_reachable_start) return "unreachable steady state";
  return r.starts[*r.best_reachable_start].reachable ? "local optimum" : "last reachable point of the path";
}

}  // namespace

std::vector<double> waypoint_times(const MovingOptimumOptions& o) {
  if (!(o.duration_s > 0.0) || !std::isfinite(o.duration_s))
    throw ConfigError("duration_s", text(o.duration_s), "a scenario length > 0 s");
  if (!o.times_s.empty()) {
    std::vector<ConfigIssue> issues;
    for (std::size_t k = 0; k < o.times_s.size(); ++k) {
      const double t = o.times_s[k];
      const std::string key = "times_s[" + std::to_string(k) + "]";
      if (!std::isfinite(t) || t < 0.0 || t > o.duration_s)
        issues.push_back({key, text(t), "a time in [0, " + text(o.duration_s) + "] s (the scenario)"});
      else if (k > 0 && !(t > o.times_s[k - 1]))
        issues.push_back({key, text(t), "strictly increasing times (after " + text(o.times_s[k - 1]) + " s)"});
    }
    if (!issues.empty()) throw ConfigError(issues);
    return o.times_s;
  }
  if (!(o.every_s > 0.0) || !std::isfinite(o.every_s))
    throw ConfigError("every_s", text(o.every_s), "a waypoint spacing > 0 s");
  std::vector<double> t;
  for (long k = 0;; ++k) {
    const double tk = static_cast<double>(k) * o.every_s;
    if (tk >= o.duration_s * (1.0 - 1e-12)) break;
    t.push_back(tk);
  }
  t.push_back(o.duration_s);
  return t;
}

model::TurbineCommands MovingOptimum::commands_at(double t) const {
  const auto [r, w] = segment(waypoints, t);
  model::TurbineCommands q = waypoints[r].q;
  if (w == 0.0) return q;
  const model::TurbineCommands& a = waypoints[r - 1].q;
  for (std::size_t i = 0; i < q.ct_prime.size(); ++i) {
    q.ct_prime[i] = lerp(a.ct_prime[i], q.ct_prime[i], w);
    q.yaw[i] = lerp(a.yaw[i], q.yaw[i], w);
  }
  return q;
}

double MovingOptimum::farm_power_at(double t) const {
  const auto [r, w] = segment(waypoints, t);
  return w == 0.0 ? waypoints[r].farm_power_w : lerp(waypoints[r - 1].farm_power_w, waypoints[r].farm_power_w, w);
}

MovingOptimum track_optimum(const model::ModelParams& params, const solver::SolverOptions& solver, Objective objective,
                            const CostWeights& weights, const model::SteadyOptions& steady,
                            const MovingOptimumOptions& options) {
  const std::vector<double> times = waypoint_times(options);
  const Stopwatch total;
  const double cpu0 = thread_cpu_seconds();
  MovingOptimum out;
  out.objective = objective;
  const std::size_t n = params.turbines.size();
  std::vector<Start> first = options.first_starts;
  if (first.empty()) first.push_back({"greedy", model::TurbineCommands::uniform(n, 2.0, 0.0)});
  OptimizerOptions later = options.optimizer;
  later.threads = 1;  // one start
  model::FlowState previous_state;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Stopwatch sw;
    Waypoint w;
    w.t_s = times[k];
    std::tie(w.u, w.v) = params.inflow_schedule.empty() ? std::pair{params.u_inf, params.v_inf}
                                                         : params.inflow_schedule.at(times[k]);
    if (k > 0 && w.u == out.waypoints.back().u && w.v == out.waypoints.back().v) {
      Waypoint same = out.waypoints.back();
      same.t_s = w.t_s;
      same.same_inflow_as_previous = true;
      same.evaluations = same.failed_evaluations = 0;
      same.seconds = sw.seconds();
      out.waypoints.push_back(std::move(same));
      continue;
    }
    // The case with this waypoint's inflow held: `wflab optimize`'s problem.
    model::ModelParams held = params;
    held.inflow_schedule = {};
    held.u_inf = w.u;
    held.v_inf = w.v;
    SteadyObjective f(held, solver, objective, weights, steady);
    // From the previous optimum and its steady state; if that gives no reachable point (the
    // previous optimum, at the edge of the reachable steady states, has no steady state at this
    // wind, or one the time stepping does not reach), from the first waypoint's starts as the
    // first waypoint (cold reference).
    std::optional<OptimumResult> r;
    std::string warm_failure;
    const auto account = [&w](const OptimumResult& res) {
      for (const StartResult& s : res.starts) {
        w.search_seconds += s.search_seconds;
        w.failed_solve_seconds += s.failed_solve_seconds;
        w.reachability_seconds += s.reachability_seconds;
        w.reachability_checks += s.reachability_checks;
        w.checks_run += s.checks_run;
        w.skipped_time_steps += s.skipped_time_steps;
      }
    };
    if (k > 0) {
      model::FlowState guess = previous_state;
      f.model().set_inflow(guess, w.u, w.v);
      try {
        // The previous waypoint ended on the bisection of its path: this one likely does too.
        later.speculate_bisection = options.optimizer.check_threads > 1 && out.waypoints.back().reachability_checks > 1;
        r = optimize(f, {{"previous", out.waypoints.back().q}}, later, &guess);
        account(*r);
        if (options.optimizer.verify_steps > 0 && !r->best_reachable_start) {
          warm_failure = "no reachable point from the previous optimum";
          r.reset();
        }
      } catch (const NumericalError& e) {
        warm_failure = e.what();
      }
      w.warm_reference = r.has_value();
      w.restart = warm_failure;
    }
    if (!r) {
      try {
        r = optimize(f, first, options.optimizer);
        account(*r);
      } catch (const NumericalError& e) {
        throw NumericalError(e.step(), e.time_s(),
                             "quasi-static optimum at t = " + text(w.t_s) + " s (inflow u = " + text(w.u) +
                                 " m/s, v = " + text(w.v) + " m/s)",
                             (warm_failure.empty() ? "" : "from the previous optimum: " + warm_failure + "; from the first starts: ") +
                                 e.what());
      }
    }
    w.q = r->best.q;
    w.farm_power_w = r->best.farm_power_w;
    w.power_w = r->best.power_w;
    w.cost = r->best.cost;
    w.objective = r->best.objective;
    w.kkt = kkt_residual(r->best.q, r->best.gradient, options.optimizer.bounds, options.optimizer.free);
    w.reachable = r->best_reachable_start.has_value();
    w.kind = kind_of(*r);
    w.start = r->starts[r->best_reachable_start.value_or(r->best_start)].name;
    for (const StartResult& s : r->starts) {
      w.evaluations += s.evaluations;
      w.failed_evaluations += s.failed_evaluations;
    }
    previous_state = std::move(r->best.state);
    w.seconds = sw.seconds();
    out.waypoints.push_back(std::move(w));
  }
  out.seconds = total.seconds();
  out.cpu_seconds = thread_cpu_seconds() - cpu0;
  return out;
}

std::vector<MovingOptimum> track_optima(const model::ModelParams& params, const solver::SolverOptions& solver,
                                        const std::vector<Objective>& objectives, const CostWeights& weights,
                                        const model::SteadyOptions& steady, const MovingOptimumOptions& options,
                                        int threads) {
  if (threads < 1) throw ConfigError("threads", std::to_string(threads), "at least 1");
  std::vector<MovingOptimum> out(objectives.size());
  std::vector<std::exception_ptr> errors(objectives.size());
  std::size_t next = 0;
  std::mutex lock;
  const auto work = [&] {
    for (;;) {
      std::size_t k = 0;
      {
        const std::lock_guard<std::mutex> g(lock);
        if (next >= objectives.size()) return;
        k = next++;
      }
      try {
        out[k] = track_optimum(params, solver, objectives[k], weights, steady, options);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t workers = std::min(static_cast<std::size_t>(threads), objectives.size());
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

Tracking tracking(const MovingOptimum& optimum, double dt, const std::vector<double>& p_w,
                  const std::vector<std::vector<double>>& ct, const std::vector<std::vector<double>>& yaw_deg) {
  Tracking t;
  const std::size_t rows = p_w.size();
  if (rows == 0) return t;
  std::vector<double> p_opt(rows);
  double se_p = 0.0, e_p = 0.0, se_ct = 0.0, se_yaw = 0.0;
  std::size_t entries = 0;
  for (std::size_t k = 0; k < rows; ++k) {
    const double tk = static_cast<double>(k) * dt;
    p_opt[k] = optimum.farm_power_at(tk);
    const model::TurbineCommands q = optimum.commands_at(tk);
    const double d = p_w[k] - p_opt[k];
    se_p += d * d;
    e_p += d;
    for (std::size_t i = 0; i < q.ct_prime.size(); ++i) {
      const double dc = ct[k][i] - q.ct_prime[i];
      const double dy = yaw_deg[k][i] - q.yaw[i] * kRadToDeg;
      se_ct += dc * dc;
      se_yaw += dy * dy;
      t.yaw_max_error_deg = std::max(t.yaw_max_error_deg, std::abs(dy));
      ++entries;
    }
  }
  const auto sum = [](const std::vector<double>& v, std::size_t a, std::size_t b) {
    double s = 0.0;
    for (std::size_t k = a; k < b; ++k) s += v[k];
    return s;
  };
  const double to_wh = dt / 3600.0;
  t.energy_wh = sum(p_w, 0, rows) * to_wh;
  t.optimum_energy_wh = sum(p_opt, 0, rows) * to_wh;
  t.energy_pct = 100.0 * (t.energy_wh / t.optimum_energy_wh - 1.0);
  for (std::size_t q = 0; q < 4; ++q) {
    const std::size_t a = rows * q / 4, b = rows * (q + 1) / 4;
    t.energy_pct_by_quarter.push_back(b > a ? 100.0 * (sum(p_w, a, b) / sum(p_opt, a, b) - 1.0) : 0.0);
  }
  const auto nr = static_cast<double>(rows);
  t.power_rms_error_w = std::sqrt(se_p / nr);
  t.power_mean_error_w = e_p / nr;
  if (entries > 0) {
    t.ct_rms_error = std::sqrt(se_ct / static_cast<double>(entries));
    t.yaw_rms_error_deg = std::sqrt(se_yaw / static_cast<double>(entries));
  }
  return t;
}

}  // namespace wflab::optim
