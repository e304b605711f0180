#include "wflab/harness/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/estimation/enkf.hpp"
#include "wflab/estimation/open_loop.hpp"
#include "wflab/estimation/random.hpp"
#include "wflab/io/estimator_config.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::harness {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

estimation::EstimatorSettings named(const std::string& name) {
  estimation::EstimatorSettings s;
  s.name = name;
  return s;
}

void check_name(const std::string& name) {
  const auto& n = estimation::estimator_names();
  if (std::find(n.begin(), n.end(), name) == n.end()) {
    const std::string hint = did_you_mean(name, n);
    throw ConfigError("estimator", name, "one of " + join_names(n) + (hint.empty() ? "" : "; " + hint));
  }
}

// Bilinear interpolation of a plant field (nx_p x ny_p, 1-based (i, J) -> (i-1) ny + J-1) at the
// fractional 0-based indices (a, b).
double bilinear(const std::vector<double>& f, int nx, int ny, double a, double b) {
  const int i0 = std::clamp(static_cast<int>(a), 0, nx - 2), j0 = std::clamp(static_cast<int>(b), 0, ny - 2);
  const double s = a - i0, t = b - j0;
  auto at = [&](int i, int j) { return f[static_cast<std::size_t>(i * ny + j)]; };
  return (1 - s) * (1 - t) * at(i0, j0) + s * (1 - t) * at(i0 + 1, j0) + (1 - s) * t * at(i0, j0 + 1) + s * t * at(i0 + 1, j0 + 1);
}
}  // namespace

std::vector<std::string> Estimator::names() { return estimation::estimator_names(); }

Estimator::Estimator(const std::string& name) : Estimator(named(name)) {}

Estimator::Estimator(estimation::EstimatorSettings settings) : settings_(std::move(settings)) { check_name(settings_.name); }

Estimator::~Estimator() = default;
Estimator::Estimator(Estimator&&) noexcept = default;
Estimator& Estimator::operator=(Estimator&&) noexcept = default;

void Estimator::resample_to(const model::ModelParams& plant, const model::ModelParams& controller,
                            const solver::SolverOptions& options) {
  plant_nx_ = plant.nx;
  plant_ny_ = plant.ny;
  target_ = std::make_unique<model::WindFarmModel>(estimation::without_schedule(controller), options);
  estimate_ = target_->initial_state();
  plant_on_grid_ = estimate_;
}

void Estimator::interpolate(const model::FlowState& plant_state, model::FlowState& out) const {
  const int nx = out.nx, ny = out.ny;
  // Primary coordinates X_i = (i-1) Lx/(Nx-1) on both grids: the plant's 0-based fractional index
  // of the controller's X_i is (i-1)(Nx_p-1)/(Nx-1).
  const double sx = static_cast<double>(plant_nx_ - 1) / (nx - 1), sy = static_cast<double>(plant_ny_ - 1) / (ny - 1);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const auto k = static_cast<std::size_t>(i * ny + j);
      const double a = i * sx, b = j * sy;
      out.u[k] = bilinear(plant_state.u, plant_nx_, plant_ny_, a, b);
      out.v[k] = bilinear(plant_state.v, plant_nx_, plant_ny_, a, b);
      out.p[k] = bilinear(plant_state.p, plant_nx_, plant_ny_, a, b);
    }
  out.time_s = plant_state.time_s;
  out.step = plant_state.step;
  out.x = target_->gather(out);
}

const model::Grid& Estimator::grid() const {
  WFLAB_DEMAND(target_ != nullptr);
  return target_->grid();
}

const model::FlowState& Estimator::estimate(const model::FlowState& plant_state) {
  if (impl_) return impl_->estimate();
  if (!resamples()) {
    estimate_ = plant_state;  // reuses the buffers: no allocation after the first call
    return estimate_;
  }
  interpolate(plant_state, estimate_);
  return estimate_;
}

void Estimator::prepare(const model::WindFarmModel& plant, const model::FlowState& plant_start,
                        const model::ModelParams& controller, const solver::SolverOptions& options,
                        const std::optional<model::FlowState>& initial) {
  if (settings_.name == "perfect") return;
  if (auto issues = io::check_estimator_settings(settings_, plant.params()); !issues.empty())
    throw ConfigError(std::move(issues));
  if (!target_) target_ = std::make_unique<model::WindFarmModel>(estimation::without_schedule(controller), options);
  plant_sensors_ = estimation::make_sensors(settings_.measurements, plant);

  // The initial estimate (estimation.md §4), at the plant's time and step count.
  const auto [pu, pv] = plant.inflow_at(plant_start.time_s);
  const double speed = settings_.initial_inflow_u_ms.value_or(std::hypot(pu, pv));
  const double dir = settings_.initial_inflow_direction_deg ? *settings_.initial_inflow_direction_deg * kDegToRad
                                                            : std::atan2(pv, pu);
  const bool inflow_given = settings_.initial_inflow_u_ms || settings_.initial_inflow_direction_deg;
  model::FlowState x0;
  switch (settings_.initial_state) {
    case estimation::InitialEstimate::uniform: {
      x0 = target_->initial_state();
      std::fill(x0.u.begin(), x0.u.end(), speed * std::cos(dir));
      std::fill(x0.v.begin(), x0.v.end(), speed * std::sin(dir));
      x0.x = target_->gather(x0);
      break;
    }
    case estimation::InitialEstimate::plant:
      if (resamples()) {
        x0 = target_->initial_state();
        interpolate(plant_start, x0);
      } else {
        x0 = plant_start;
      }
      break;
    case estimation::InitialEstimate::checkpoint:
      WFLAB_DEMAND(initial.has_value());
      x0 = *initial;
      break;
  }
  if (settings_.initial_state != estimation::InitialEstimate::uniform && inflow_given)
    target_->set_inflow(x0, speed * std::cos(dir), speed * std::sin(dir));
  x0.time_s = plant_start.time_s;
  x0.step = plant_start.step;

  if (settings_.name == "open_loop") {
    impl_ = std::make_unique<estimation::OpenLoop>(controller, options);
  } else {
    impl_ = std::make_unique<estimation::Enkf>(controller, options, settings_.enkf,
                                               estimation::make_sensors(settings_.measurements, *target_));
  }
  impl_->start(x0);
  const auto m = static_cast<Eigen::Index>(plant_sensors_.size());
  y_.value = Eigen::VectorXd::Zero(m);
  y_.present.assign(plant_sensors_.size(), 0);
  truth_ = Eigen::VectorXd::Zero(m);
  n_columns_ = columns().size();
}

void Estimator::measure(const model::WindFarmModel& plant, const model::FlowState& state, const model::TurbineCommands& q,
                        FaultInjector& faults) {
  WFLAB_DEMAND(active());
  estimation::predict(plant_sensors_, plant, state, q, truth_);
  for (std::size_t r = 0; r < plant_sensors_.size(); ++r) {
    const auto& s = plant_sensors_[r];
    const auto e = static_cast<Eigen::Index>(r);
    y_.present[r] = state.step % s.every_steps == 0;
    estimation::NormalStream noise(settings_.measurements.seed, r, static_cast<std::uint64_t>(state.step),
                                   estimation::Purpose::measurement);
    y_.value[e] = truth_[e] + s.sigma * noise.next();
  }
  if (!faults.empty()) faults.filter(plant_sensors_, y_);
  ++measured_steps_;
}

double Estimator::assimilate(const model::TurbineCommands& q) {
  WFLAB_DEMAND(active());
  const Stopwatch sw;
  impl_->assimilate(q, y_);
  return sw.seconds();
}

std::vector<std::string> Estimator::columns() const {
  if (!active()) return {};
  std::vector<std::string> c;
  for (const auto& s : plant_sensors_) c.push_back("meas_" + s.name + "_" + s.unit);
  for (const auto& s : plant_sensors_)
    if (s.kind == estimation::SensorKind::probe_u || s.kind == estimation::SensorKind::probe_v) c.push_back(s.name + "_" + s.unit);
  c.push_back("est_rmse_u_ms");
  c.push_back("est_rmse_v_ms");
  c.push_back("est_spread_u_ms");
  for (std::size_t t = 1; t <= target_->num_turbines(); ++t) c.push_back("est_U_" + std::to_string(t) + "_ms");
  c.push_back("est_inflow_u_ms");
  c.push_back("est_inflow_v_ms");
  c.push_back("estimator_s");
  return c;
}

void Estimator::record(const model::FlowState& plant_after, const model::TurbineCommands& q, double estimator_s,
                       std::span<double> out) {
  WFLAB_DEMAND(active() && out.size() == n_columns_);
  std::size_t c = 0;
  for (std::size_t r = 0; r < plant_sensors_.size(); ++r)
    out[c++] = y_.present[r] ? y_.value[static_cast<Eigen::Index>(r)] : NAN;
  for (std::size_t r = 0; r < plant_sensors_.size(); ++r)
    if (plant_sensors_[r].kind == estimation::SensorKind::probe_u || plant_sensors_[r].kind == estimation::SensorKind::probe_v)
      out[c++] = truth_[static_cast<Eigen::Index>(r)];
  const model::FlowState& est = impl_->estimate();
  const model::FlowState* truth = &plant_after;
  if (resamples()) {
    interpolate(plant_after, plant_on_grid_);
    truth = &plant_on_grid_;
  }
  // RMSE over the velocity unknowns of the controller's grid (the domain's inner cells).
  const auto& g = target_->grid();
  double su = 0, sv = 0;
  for (int i = 3; i <= g.nx() - 1; ++i)
    for (int j = 2; j <= g.ny() - 1; ++j) {
      const auto f = static_cast<std::size_t>(g.field(i, j));
      su += (est.u[f] - truth->u[f]) * (est.u[f] - truth->u[f]);
    }
  for (int i = 2; i <= g.nx() - 1; ++i)
    for (int j = 3; j <= g.ny() - 1; ++j) {
      const auto f = static_cast<std::size_t>(g.field(i, j));
      sv += (est.v[f] - truth->v[f]) * (est.v[f] - truth->v[f]);
    }
  recorded_.rmse_u_ms = out[c++] = std::sqrt(su / g.nu());
  recorded_.rmse_v_ms = out[c++] = std::sqrt(sv / g.nv());
  // The ensemble's spread over the same u unknowns: the RMS of the members' standard deviation
  // (sample variance, N - 1), what the filter believes its error to be; 0 for a single estimate.
  double spread = 0;
  if (const auto* members = impl_->ensemble(); members != nullptr && members->size() > 1) {
    const double n_members = static_cast<double>(members->size());
    for (int i = 3; i <= g.nx() - 1; ++i)
      for (int j = 2; j <= g.ny() - 1; ++j) {
        const auto f = static_cast<std::size_t>(g.field(i, j));
        double mean = 0, sq = 0;
        for (const auto& m : *members) mean += m.u[f];
        mean /= n_members;
        for (const auto& m : *members) sq += (m.u[f] - mean) * (m.u[f] - mean);
        spread += sq / (n_members - 1.0);
      }
    spread = std::sqrt(spread / g.nu());
  }
  out[c++] = spread;
  const auto o = target_->outputs(est, q);
  for (double u : o.rotor_u) out[c++] = u;
  const auto in = impl_->inflow();
  recorded_.inflow_u_ms = out[c++] = in.u_ms;
  recorded_.inflow_v_ms = out[c++] = in.v_ms;
  out[c++] = estimator_s;
}

nlohmann::json Estimator::describe() const {
  nlohmann::json settings = impl_ ? impl_->config_json() : nlohmann::json::object();
  const char* init[] = {"uniform", "plant", "checkpoint"};
  settings["initial_state"] = settings_.initial_state == estimation::InitialEstimate::checkpoint
                                  ? settings_.initial_checkpoint
                                  : init[static_cast<int>(settings_.initial_state)];
  settings["initial_inflow_u_ms"] = settings_.initial_inflow_u_ms ? nlohmann::json(*settings_.initial_inflow_u_ms) : nlohmann::json();
  settings["initial_inflow_direction_deg"] =
      settings_.initial_inflow_direction_deg ? nlohmann::json(*settings_.initial_inflow_direction_deg) : nlohmann::json();
  settings["measurement_seed"] = settings_.measurements.seed;
  settings["warmup_s"] = settings_.warmup_s;
  nlohmann::json sensors = nlohmann::json::array();
  for (const auto& s : plant_sensors_)
    sensors.push_back({{"name", s.name}, {"sigma", s.sigma}, {"unit", s.unit}, {"every_steps", s.every_steps},
                       {"x_m", s.x_m}, {"y_m", s.y_m}});
  return {{"settings", settings}, {"sensors", sensors}};
}

}  // namespace wflab::harness
