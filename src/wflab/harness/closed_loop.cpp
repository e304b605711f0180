#include "wflab/harness/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/faults.hpp"

namespace wflab::harness {

std::vector<std::string> extra_columns(const control::Controller& controller) {
  std::vector<std::string> cols{"inflow_u_ms", "inflow_v_ms", "update_s"};
  for (auto& s : controller.signal_names()) cols.push_back(s);
  return cols;
}

std::vector<std::string> extra_columns(const control::Controller& controller, std::size_t n_turbines,
                                       const Perturbations& perturb) {
  auto cols = extra_columns(controller);
  if (perturb.rate_limited()) {
    for (std::size_t t = 1; t <= n_turbines; ++t) cols.push_back("ct_req_" + std::to_string(t));
    for (std::size_t t = 1; t <= n_turbines; ++t) cols.push_back("yaw_req_" + std::to_string(t) + "_deg");
  }
  if (perturb.noisy()) cols.push_back("P_measured_total_W");
  if (perturb.has_faults()) cols.push_back("faults_active");
  return cols;
}

std::vector<std::string> extra_columns(const control::Controller& controller, std::size_t n_turbines,
                                       const Perturbations& perturb, const Estimator& estimator) {
  auto cols = extra_columns(controller, n_turbines, perturb);
  for (auto& c : estimator.columns()) cols.push_back(std::move(c));
  return cols;
}

namespace {
// Moves each applied command at most the rate limit away from the previous applied one.
void limit_rates(model::TurbineCommands& q, const model::TurbineCommands& prev, const Perturbations& p, double dt) {
  const double dyaw = p.yaw_rate_deg_s * std::numbers::pi / 180.0 * dt;
  for (std::size_t t = 0; t < q.ct_prime.size(); ++t) {
    if (p.ct_rate_per_step > 0)
      q.ct_prime[t] = std::clamp(q.ct_prime[t], prev.ct_prime[t] - p.ct_rate_per_step, prev.ct_prime[t] + p.ct_rate_per_step);
    if (p.yaw_rate_deg_s > 0) q.yaw[t] = std::clamp(q.yaw[t], prev.yaw[t] - dyaw, prev.yaw[t] + dyaw);
  }
}

// Clips q onto the bounds; counts the entries that were outside and records the ones on a bound.
void enforce_bounds(model::TurbineCommands& q, const control::Bounds& b, ClosedLoopRecord& rec) {
  for (std::size_t t = 0; t < q.ct_prime.size(); ++t) {
    double& c = q.ct_prime[t];
    if (c < b.ct_min || c > b.ct_max) ++rec.violations_ct;
    c = std::clamp(c, b.ct_min, b.ct_max);
    if (c == b.ct_min || c == b.ct_max) ++rec.at_bound_ct[t];
    double& y = q.yaw[t];
    if (y < b.yaw_min || y > b.yaw_max) ++rec.violations_yaw;
    y = std::clamp(y, b.yaw_min, b.yaw_max);
    if (y == b.yaw_min || y == b.yaw_max) ++rec.at_bound_yaw[t];
  }
}
}  // namespace

ClosedLoopRecord run_closed_loop(model::WindFarmModel& plant, model::FlowState& state,
                                 control::Controller& controller, Estimator& estimator,
                                 const control::ControlSetup& setup, long steps,
                                 io::TimeseriesRecorder& recorder, const ProgressCallback& progress,
                                 const StepObserver& observer, const Perturbations& perturb) {
  const std::size_t n = plant.num_turbines();
  ClosedLoopRecord rec;
  rec.at_bound_ct.assign(n, 0);
  rec.at_bound_yaw.assign(n, 0);
  for (auto* v : {&rec.t_s, &rec.p_total_w, &rec.update_s, &rec.plant_step_s}) v->reserve(static_cast<std::size_t>(steps));
  const auto names = extra_columns(controller, n, perturb, estimator);
  std::vector<double> extra(names.size(), 0.0);
  const std::size_t n_est = estimator.columns().size();
  if (estimator.active())
    for (auto* v : {&rec.estimator_s, &rec.est_rmse_u_ms, &rec.est_rmse_v_ms}) v->reserve(static_cast<std::size_t>(steps));
  const std::size_t n_signals = extra_columns(controller).size() - 3;
  std::mt19937_64 noise_rng(perturb.noise_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> measured(n, 0.0);
  // What the controller will be told of `out`: drawn once per step, right after it.
  const auto measure = [&](const model::TurbineOutputs& o) {
    for (std::size_t t = 0; t < n; ++t) measured[t] = o.power[t] * (1.0 + perturb.power_noise_rel_sigma * normal(noise_rng));
  };

  model::TurbineCommands prev = setup.initial_commands;
  model::TurbineOutputs out = plant.outputs(state, prev);  // P_{-1}
  if (perturb.noisy()) measure(out);
  FaultInjector faults(perturb.faults, state.time_s, plant.params().dt, n);
  std::vector<double> told;  // with faults: the powers the controller is told
  const auto tell = [&] { faults.filter_powers(perturb.noisy() ? std::span<const double>(measured) : std::span<const double>(out.power), told); };
  if (!faults.empty()) tell();  // P_{-1}: no fault is active before the run
  const bool wants_estimate = controller.needs_flow_estimate();
  // The estimator's warm-up: a model-based controller is first called at step warmup_steps; until
  // then the run's initial inputs are held (a trip still overrides them below).
  const long warmup_steps =
      wants_estimate && estimator.active()
          ? static_cast<long>(std::ceil(estimator.settings().warmup_s / plant.params().dt - 1e-9))
          : 0;
  for (long k = 0; k < steps; ++k) {
    control::Measurements m;
    m.k = k;
    m.t_s = state.time_s;
    m.power_w = !faults.empty()   ? std::span<const double>(told)
                : perturb.noisy() ? std::span<const double>(measured)
                                  : std::span<const double>(out.power);
    m.applied = &prev;
    const bool held = k < warmup_steps;
    m.flow_estimate = wants_estimate && !held ? &estimator.estimate(state) : nullptr;

    const Stopwatch sw;
    model::TurbineCommands q;
    try {
      q = held ? setup.initial_commands : controller.update(m);
    } catch (const NumericalError& e) {  // inside the controller's own model: say so, at plant time
      std::ostringstream where;
      where << "controller " << controller.name() << " (its own prediction, at predicted step " << e.step()
            << ", t = " << e.time_s() << " s: " << e.where() << ")";
      throw NumericalError(state.step + 1, state.time_s + plant.params().dt, where.str(), e.detail());
    }
    const double update_s = held ? 0.0 : sw.seconds();  // no controller ran while held

    if (q.ct_prime.size() != n || q.yaw.size() != n) {
      throw ConfigError("controller " + std::string(controller.name()), std::to_string(q.ct_prime.size()) + " commands",
                        "one C'_T and one yaw per turbine (" + std::to_string(n) + ")");
    }
    for (std::size_t t = 0; t < n; ++t) {
      if (!std::isfinite(q.ct_prime[t]) || !std::isfinite(q.yaw[t]))
        throw NumericalError(state.step + 1, state.time_s + plant.params().dt,
                             "controller " + std::string(controller.name()) + ", turbine " + std::to_string(t + 1),
                             "non-finite command");
    }
    enforce_bounds(q, setup.bounds, rec);
    model::TurbineCommands requested;
    if (perturb.rate_limited()) {
      requested = q;
      limit_rates(q, prev, perturb, plant.params().dt);
    }
    if (!faults.empty()) {
      faults.begin_step(state.time_s);
      faults.apply_trips(q);
    }
    for (double y : q.yaw) rec.max_abs_yaw_rad = std::max(rec.max_abs_yaw_rad, std::abs(y));  // applied

    const auto [inflow_u, inflow_v] = plant.inflow_at(state.time_s);  // what step k uses (spec §10)
    if (estimator.active()) estimator.measure(plant, state, q, faults);  // y_k: the flow at the step's start, q_k applied
    const Stopwatch ps;
    out = plant.step(state, q);
    if (perturb.noisy()) measure(out);
    if (!faults.empty()) tell();
    rec.plant_step_s.push_back(ps.seconds());
    const double estimator_s = estimator.active() ? estimator.assimilate(q) : 0.0;  // afterwards X̂_{k+1}
    rec.t_s.push_back(state.time_s);
    rec.p_total_w.push_back(out.total_power());
    rec.update_s.push_back(update_s);
    extra[0] = inflow_u;
    extra[1] = inflow_v;
    extra[2] = update_s;
    controller.signals(std::span<double>(extra).subspan(3, n_signals));
    std::size_t c = 3 + n_signals;
    if (perturb.rate_limited()) {
      for (std::size_t t = 0; t < n; ++t) extra[c++] = requested.ct_prime[t];
      for (std::size_t t = 0; t < n; ++t) extra[c++] = requested.yaw[t] * 180.0 / std::numbers::pi;
    }
    if (perturb.noisy()) {
      double s = 0;
      for (double p : measured) s += p;
      extra[c++] = s;
    }
    if (!faults.empty()) extra[c++] = faults.active_count();
    if (estimator.active()) {
      estimator.record(state, q, estimator_s, std::span<double>(extra).subspan(c, n_est));
      const auto& e = estimator.last_recorded();
      rec.estimator_s.push_back(estimator_s);
      rec.est_rmse_u_ms.push_back(e.rmse_u_ms);
      rec.est_rmse_v_ms.push_back(e.rmse_v_ms);
      rec.est_inflow_u_ms = e.inflow_u_ms;
      rec.est_inflow_v_ms = e.inflow_v_ms;
    }
    recorder.record(state.time_s, out, q, extra);
    if (observer) observer(k + 1, state, q);
    prev = std::move(q);
    if (progress) progress(k + 1, steps, out);
  }
  rec.last = out;
  rec.last_commands = prev;
  if (!faults.empty()) rec.faults = faults.describe();
  return rec;
}

}  // namespace wflab::harness
