#include "wflab/control/sfo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::control {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

const std::vector<std::string>& solve_names() {
  static const std::vector<std::string> n = {"forward", "adjoint"};
  return n;
}
const std::vector<std::string>& sensitivity_names() {
  static const std::vector<std::string> n = {"exact", "wfsim_linear"};
  return n;
}
const std::vector<std::string>& output_names() {
  static const std::vector<std::string> n = {"exact", "simplified"};
  return n;
}

// The value as the user wrote it, or the default formatted.
template <class T>
std::string value_text(const Settings& s, const std::string& key, T v) {
  if (const auto it = s.values().find(key); it != s.values().end()) return it->second;
  std::ostringstream os;
  os << v;
  return os.str();
}

// Range checks of every field, recorded in `s` (which finish() then throws).
void check(const SfoConfig& c, Settings& s) {
  if (!(c.p_ref_w > 0)) s.add_issue("p_ref_w", value_text(s, "p_ref_w", c.p_ref_w), "a positive power [W]");
  if (!(c.mu >= 0)) s.add_issue("mu", value_text(s, "mu", c.mu), "a weight >= 0");
  if (!(c.mu_yaw_per_deg2 >= 0))
    s.add_issue("mu_yaw_per_deg2", value_text(s, "mu_yaw_per_deg2", c.mu_yaw_per_deg2), "a weight >= 0 [1/deg^2]");
  if (!(c.step_ct >= 0)) s.add_issue("step_ct", value_text(s, "step_ct", c.step_ct), "a step size >= 0");
  if (!(c.step_yaw_deg >= 0))
    s.add_issue("step_yaw_deg", value_text(s, "step_yaw_deg", c.step_yaw_deg), "a step size >= 0 [deg^2]");
  if (c.plant_steps_per_update < 1)
    s.add_issue("plant_steps_per_update", value_text(s, "plant_steps_per_update", c.plant_steps_per_update),
                "an integer >= 1");
  if (c.relinearize_every < 1)
    s.add_issue("relinearize_every", value_text(s, "relinearize_every", c.relinearize_every), "an integer >= 1");
  if (c.adjoint_refactor_every < 1 || c.adjoint_refactor_every > 1000000)
    s.add_issue("adjoint_refactor_every", value_text(s, "adjoint_refactor_every", c.adjoint_refactor_every),
                "an integer in [1, 1000000]");
  else if (c.adjoint_refactor_every > 1 && c.sensitivity_solve != SensitivitySolve::adjoint)
    s.add_issue("adjoint_refactor_every", value_text(s, "adjoint_refactor_every", c.adjoint_refactor_every),
                "1 unless sensitivity_solve = adjoint (the forward mode factorizes every K)");
  if (!(c.thrust_weight >= 0) || !std::isfinite(c.thrust_weight))
    s.add_issue("thrust_weight", value_text(s, "thrust_weight", c.thrust_weight), "a weight >= 0 (0 = no thrust penalty)");
  else if (c.thrust_weight > 0 && c.relinearize_every != 1)
    s.add_issue("thrust_weight", value_text(s, "thrust_weight", c.thrust_weight),
                "0 unless relinearize_every = 1 (the penalty's gradient is evaluated at every update)");
  if (!(c.thrust_ref_n > 0) || !std::isfinite(c.thrust_ref_n))
    s.add_issue("thrust_ref_n", value_text(s, "thrust_ref_n", c.thrust_ref_n), "a positive force [N]");
  check_yaw_actuator(c.yaw_actuator, s);
}

SfoConfig read(Settings& s) {
  SfoConfig c;
  c.p_ref_w = s.get_double("p_ref_w", c.p_ref_w);
  c.mu = s.get_double("mu", c.mu);
  c.mu_yaw_per_deg2 = s.get_double("mu_yaw_per_deg2", c.mu_yaw_per_deg2);
  c.step_ct = s.get_double("step_ct", c.step_ct);
  c.step_yaw_deg = s.get_double("step_yaw_deg", c.step_yaw_deg);
  c.plant_steps_per_update = s.get_int("plant_steps_per_update", c.plant_steps_per_update);
  c.relinearize_every = s.get_int("relinearize_every", c.relinearize_every);
  c.sensitivity_solve =
      s.get_choice("sensitivity_solve", std::string(to_string(c.sensitivity_solve)), solve_names()) == "adjoint"
          ? SensitivitySolve::adjoint
          : SensitivitySolve::forward;
  c.output_jacobian = s.get_choice("output_jacobian", "exact", output_names()) == "simplified"
                          ? model::OutputJacobian::simplified
                          : model::OutputJacobian::exact;
  c.sensitivity = s.get_choice("sensitivity", "exact", sensitivity_names()) == "wfsim_linear"
                      ? SensitivityModel::wfsim_linear
                      : SensitivityModel::exact;
  // The default R belongs to the adjoint mode; the forward mode factorizes every K.
  if (c.sensitivity_solve == SensitivitySolve::forward && !s.has("adjoint_refactor_every")) c.adjoint_refactor_every = 1;
  c.adjoint_refactor_every = s.get_int("adjoint_refactor_every", c.adjoint_refactor_every);
  c.thrust_weight = s.get_double("thrust_weight", c.thrust_weight);
  c.thrust_ref_n = s.get_double("thrust_ref_n", c.thrust_ref_n);
  c.yaw_actuator.rate_limit_deg_s = s.get_double("yaw_rate_limit_deg_s", c.yaw_actuator.rate_limit_deg_s);
  c.yaw_actuator.dead_band_deg = s.get_double("yaw_dead_band_deg", c.yaw_actuator.dead_band_deg);
  check(c, s);
  return c;
}

SfoConfig checked(const SfoConfig& c) {
  Settings s("sfo");
  check(c, s);
  s.finish();
  return c;
}
}  // namespace

std::string_view to_string(SensitivitySolve s) { return s == SensitivitySolve::adjoint ? "adjoint" : "forward"; }
std::string_view to_string(SensitivityModel s) {
  return s == SensitivityModel::wfsim_linear ? "wfsim_linear" : "exact";
}
std::string_view to_string(model::OutputJacobian o) {
  return o == model::OutputJacobian::simplified ? "simplified" : "exact";
}

SfoCoefficients SfoCoefficients::from_config(const SfoConfig& c) {
  SfoCoefficients k;
  k.p_ref_w = c.p_ref_w;
  k.mu = c.mu;
  k.mu_yaw = c.mu_yaw_per_deg2 * kDegPerRad * kDegPerRad;
  k.step_ct = c.step_ct;
  k.step_yaw = c.step_yaw_deg * kRadPerDeg * kRadPerDeg;
  k.plant_steps_per_update = c.plant_steps_per_update;
  k.relinearize_every = c.relinearize_every;
  k.sensitivity_solve = c.sensitivity_solve;
  k.output_jacobian = c.output_jacobian;
  k.sensitivity = c.sensitivity;
  k.adjoint_refactor_every = c.adjoint_refactor_every;
  k.thrust_weight = c.thrust_weight;
  k.thrust_ref_n = c.thrust_ref_n;
  k.yaw_actuator = c.yaw_actuator;
  return k;
}

SfoConfig SfoCoefficients::to_config() const {
  SfoConfig c;
  c.p_ref_w = p_ref_w;
  c.mu = mu;
  c.mu_yaw_per_deg2 = mu_yaw * kRadPerDeg * kRadPerDeg;
  c.step_ct = step_ct;
  c.step_yaw_deg = step_yaw * kDegPerRad * kDegPerRad;
  c.plant_steps_per_update = plant_steps_per_update;
  c.relinearize_every = relinearize_every;
  c.sensitivity_solve = sensitivity_solve;
  c.output_jacobian = output_jacobian;
  c.sensitivity = sensitivity;
  c.adjoint_refactor_every = adjoint_refactor_every;
  c.thrust_weight = thrust_weight;
  c.thrust_ref_n = thrust_ref_n;
  c.yaw_actuator = yaw_actuator;
  return c;
}

Sfo::Sfo(Settings& settings) : config_(read(settings)), coef_(SfoCoefficients::from_config(config_)) {}
Sfo::Sfo(const SfoConfig& config) : config_(checked(config)), coef_(SfoCoefficients::from_config(config_)) {}
Sfo::Sfo(const SfoCoefficients& coefficients) : config_(checked(coefficients.to_config())), coef_(coefficients) {}
Sfo::~Sfo() = default;

void Sfo::reset(const ControlSetup& setup) {
  const std::size_t n = setup.n_turbines;
  const std::size_t in_model = setup.model_params.turbines.size();
  const std::size_t n_ct = setup.initial_commands.ct_prime.size();
  const std::size_t n_yaw = setup.initial_commands.yaw.size();
  std::vector<ConfigIssue> issues;
  if (n == 0 || in_model != n || n_ct != n || n_yaw != n)
    issues.push_back({"sfo.n_turbines", std::to_string(n),
                      "at least one turbine, and the same number as the model (" + std::to_string(in_model) +
                          " turbines) and the initial commands (" + std::to_string(n_ct) + " C'_T, " +
                          std::to_string(n_yaw) + " yaw values)"});
  if (!issues.empty()) throw ConfigError(std::move(issues));

  setup_ = setup;
  model_ = std::make_unique<model::WindFarmModel>(setup.model_params, setup.solver_options);
  model::AdjointRefinement refinement;
  refinement.refactor_every = static_cast<int>(coef_.adjoint_refactor_every);
  sensitivity_ = std::make_unique<model::SteadySensitivity>(
      *model_, coef_.output_jacobian, refinement,
      coef_.sensitivity == SensitivityModel::wfsim_linear ? model::DerivativeTerms::wfsim_linear()
                                                          : model::DerivativeTerms::exact());
  commands_ = setup.initial_commands;
  project_onto_bounds(commands_, setup.bounds);
  // K's orderings and pivots from uniform flow, now: the first update then only refactors (on
  // the 10x10 farm the analysis is most of a second, which would count against the first update).
  try {
    sensitivity_->prepare(model_->initial_state(), commands_);
  } catch (const solver::LinearSolverFailure&) {
    // A singular K at uniform flow: the first update analyses its own K instead.
  }
  calls_ = 0;
  updates_ = 0;
  s_sum_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  thrust_grad_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  last_thrust_penalty_ = 0.0;
  yaw_drive_.reset(coef_.yaw_actuator, setup.dt_s, n);
  yaw_target_ = commands_.yaw;
  s_per_deg_.resize(0, 0);
  last_cost_ = 0.0;
  last_power_ = 0.0;
  last_updated_ = false;
  last_relinearized_ = false;
  last_factorized_ = false;
  last_solves_ = 0;
}

double Sfo::cost(const model::TurbineCommands& q, double p_total) const {
  const double e = (p_total - coef_.p_ref_w) / coef_.p_ref_w;
  double j = e * e;
  for (double c : q.ct_prime) j += coef_.mu * c * c;
  for (double g : q.yaw) j += coef_.mu_yaw * g * g;
  return j + last_thrust_penalty_;
}

model::TurbineCommands Sfo::update(const Measurements& m) {
  WFLAB_DEMAND(sensitivity_ != nullptr);
  WFLAB_DEMAND(m.flow_estimate != nullptr && m.applied != nullptr);
  const std::size_t n = setup_.n_turbines;
  WFLAB_DEMAND(m.power_w.size() == n && m.applied->ct_prime.size() == n && m.applied->yaw.size() == n);
  const model::TurbineCommands& applied = *m.applied;  // q_{k−1}
  last_power_ = m.total_power_w();                     // P_{k−1}
  const bool thrust_penalty = coef_.thrust_weight > 0.0;
  Eigen::VectorXd thrust_weights;  // ∂(w_F Σ (F/F_ref)²)/∂F = 2 w_F F / F_ref²
  if (thrust_penalty) {
    const auto f = model_->outputs(*m.flow_estimate, applied).thrust;
    thrust_weights.resize(static_cast<Eigen::Index>(n));
    last_thrust_penalty_ = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = f[i] / coef_.thrust_ref_n;
      last_thrust_penalty_ += coef_.thrust_weight * r * r;
      thrust_weights[static_cast<Eigen::Index>(i)] = 2.0 * coef_.thrust_weight * r / coef_.thrust_ref_n;
    }
  }
  last_cost_ = cost(applied, last_power_);
  last_relinearized_ = false;
  last_factorized_ = false;
  last_solves_ = 0;
  last_updated_ = calls_ % coef_.plant_steps_per_update == 0;
  ++calls_;
  if (!last_updated_) return commands_;

  if (updates_ % coef_.relinearize_every == 0) {
    try {
      sensitivity_->linearize(*m.flow_estimate, applied);
      if (coef_.sensitivity_solve == SensitivitySolve::forward) {
        const Eigen::MatrixXd& s = sensitivity_->forward();
        s_sum_ = s.colwise().sum().transpose();
        s_per_deg_ = s;
        s_per_deg_.rightCols(static_cast<Eigen::Index>(n)) *= kRadPerDeg;
      } else {
        s_sum_ = sensitivity_->adjoint(Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n)));
      }
      if (thrust_penalty) {  // relinearize_every = 1 (checked): the penalty's gradient of this update
        sensitivity_->linearize_thrust(*m.flow_estimate, applied);
        thrust_grad_ = coef_.sensitivity_solve == SensitivitySolve::forward
                           ? Eigen::VectorXd(sensitivity_->thrust_forward().transpose() * thrust_weights)
                           : sensitivity_->thrust_adjoint(thrust_weights);
      }
    } catch (const solver::LinearSolverFailure& e) {
      throw NumericalError(m.k + 1, m.t_s, "SFO sensitivity (KLU factorization of K = dF_ss/dX)", e.what());
    }
    last_relinearized_ = true;
    last_factorized_ = sensitivity_->factorized();
    last_solves_ = sensitivity_->linear_solves();
  }
  ++updates_;

  // Eq. (1.3): one projected gradient step from q_{k−1}, ∇_y J = c 1 with the measured power.
  const double c = 2.0 * (last_power_ - coef_.p_ref_w) / (coef_.p_ref_w * coef_.p_ref_w);
  const Bounds& b = setup_.bounds;
  const bool drive = coef_.yaw_actuator.active();
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const auto iy = static_cast<Eigen::Index>(n) + ii;
    const double nu = applied.ct_prime[i];
    const double gamma = drive ? yaw_target_[i] : applied.yaw[i];  // the step starts from γ̃ with a yaw drive
    double g_nu = 2.0 * coef_.mu * nu + c * s_sum_[ii];
    double g_gamma = 2.0 * coef_.mu_yaw * gamma + c * s_sum_[iy];
    if (thrust_penalty) g_nu += thrust_grad_[ii], g_gamma += thrust_grad_[iy];
    commands_.ct_prime[i] = std::clamp(nu - coef_.step_ct * g_nu, b.ct_min, b.ct_max);
    commands_.yaw[i] = std::clamp(gamma - coef_.step_yaw * g_gamma, b.yaw_min, b.yaw_max);
  }
  if (drive) {
    yaw_target_ = commands_.yaw;
    yaw_drive_.apply(yaw_target_, applied.yaw, commands_.yaw);
  }
  return commands_;
}

std::vector<std::string> Sfo::signal_names() const { return {"sfo_J", "sfo_P_measured_W", "sfo_max_abs_yaw_deg"}; }

void Sfo::signals(std::span<double> out) const {
  WFLAB_DEMAND(out.size() == 3);
  double max_yaw = 0.0;
  for (double g : commands_.yaw) max_yaw = std::max(max_yaw, std::abs(g));
  out[0] = last_cost_;
  out[1] = last_power_;
  out[2] = max_yaw * kDegPerRad;
}

nlohmann::json Sfo::stats() const {
  return {{"updated", last_updated_},
          {"relinearized", last_relinearized_},
          {"factorized", last_factorized_},
          {"linear_solves", last_solves_}};
}

nlohmann::json Sfo::config_json() const {
  return {{"p_ref_w", config_.p_ref_w},
          {"mu", config_.mu},
          {"mu_yaw_per_deg2", config_.mu_yaw_per_deg2},
          {"step_ct", config_.step_ct},
          {"step_yaw_deg", config_.step_yaw_deg},
          {"plant_steps_per_update", config_.plant_steps_per_update},
          {"relinearize_every", config_.relinearize_every},
          {"sensitivity_solve", std::string(to_string(config_.sensitivity_solve))},
          {"output_jacobian", std::string(to_string(config_.output_jacobian))},
          {"sensitivity", std::string(to_string(config_.sensitivity))},
          {"adjoint_refactor_every", config_.adjoint_refactor_every},
          {"thrust_weight", config_.thrust_weight},
          {"thrust_ref_n", config_.thrust_ref_n},
          {"yaw_rate_limit_deg_s", config_.yaw_actuator.rate_limit_deg_s},
          {"yaw_dead_band_deg", config_.yaw_actuator.dead_band_deg}};
}

}  // namespace wflab::control
