#include "wflab/estimation/enkf.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <thread>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/estimation/analysis.hpp"
#include "wflab/estimation/localization.hpp"
#include "wflab/estimation/random.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::estimation {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxDirectionRad = 30.0 * kDegToRad;  // WFSim's open lateral edges: small directions only

// FNV-1a of a sensor's name: its observation perturbations are keyed by what it is, not by its
// place in the list, so a filter without some sensor draws the same numbers for the others.
std::uint64_t name_key(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

solver::SolverOptions member_options(solver::SolverOptions o, double tol) {
  o.krylov_rel_tol = tol;
  return o;
}
}  // namespace

Enkf::Enkf(const model::ModelParams& params, const solver::SolverOptions& options, const EnkfSettings& settings,
           std::vector<Sensor> sensors)
    : settings_(settings), sensors_(std::move(sensors)) {
  WFLAB_DEMAND(settings_.members >= 2 && settings_.threads >= 1);
  const auto mp = without_schedule(params);  // each member carries its own inflow
  const auto mo = member_options(options, settings_.member_krylov_rel_tol);
  const int threads = std::min(settings_.threads, settings_.members);
  for (int t = 0; t < threads; ++t) models_.push_back(std::make_unique<model::WindFarmModel>(mp, mo));
  const auto& g = models_.front()->grid();
  nu_ = g.nu();
  nv_ = g.nv();
  const int nvel = nu_ + nv_;
  const Eigen::Index m = static_cast<Eigen::Index>(sensors_.size());
  const Eigen::Index extra = settings_.estimate_inflow ? 2 : 0;
  Eigen::VectorXd px, py;
  velocity_unknown_positions(*models_.front(), px, py);
  rho_xy_full_ = Eigen::MatrixXd::Ones(nvel + extra, m);  // the inflow rows are not localised
  rho_yy_full_ = Eigen::MatrixXd::Ones(m, m);
  for (Eigen::Index s = 0; s < m; ++s) {
    const auto& a = sensors_[static_cast<std::size_t>(s)];
    for (int r = 0; r < nvel; ++r)
      rho_xy_full_(r, s) = gaspari_cohn(std::hypot(px[r] - a.x_m, py[r] - a.y_m), settings_.localization_m);
    for (Eigen::Index s2 = 0; s2 < m; ++s2) {
      const auto& b = sensors_[static_cast<std::size_t>(s2)];
      rho_yy_full_(s, s2) = gaspari_cohn(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), settings_.localization_m);
    }
  }
}

Enkf::~Enkf() = default;

void Enkf::add_to_velocities(model::WindFarmModel& model, model::FlowState& s, const Eigen::VectorXd& delta) const {
  const Eigen::Index nvel = nu_ + nv_;
  s.x.head(nvel) += delta;
  // The earlier solutions move with it: the next step's extrapolated guess is then the
  // extrapolation of the unperturbed trajectory plus the same change.
  if (s.x_prev.size() == s.x.size()) s.x_prev.head(nvel) += delta;
  if (s.x_prev2.size() == s.x.size()) s.x_prev2.head(nvel) += delta;
  model.fields_from_solution(s);
}

void Enkf::start(const model::FlowState& initial) {
  const std::size_t N = static_cast<std::size_t>(settings_.members);
  members_.assign(N, initial);
  const InflowEstimate in = inflow_of(initial);
  const double u0 = std::hypot(in.u_ms, in.v_ms), phi0 = std::atan2(in.v_ms, in.u_ms);
  speed_.assign(N, u0);
  direction_.assign(N, phi0);
  const double su = std::sqrt(settings_.initial_variance_u), sv = std::sqrt(settings_.initial_variance_v);
  Eigen::VectorXd delta(nu_ + nv_);
  for (std::size_t j = 0; j < N; ++j) {
    // WFObs_o_enkf.m: one offset per member for all u (and one for all v) unknowns.
    NormalStream init(settings_.seed, j, 0, Purpose::initial_state);
    double a = su * init.next(), b = sv * init.next();
    if (settings_.estimate_inflow) {
      // The member's inflow moves its whole field with it, as WFObs_s_freestream.m shifts the
      // solution by a change of u_Inf: flow and inflow anomalies are then consistent from the
      // start, so the powers correlate with the inflow through the model, not by chance.
      NormalStream th(settings_.seed, j, 0, Purpose::initial_inflow);
      const double ds = settings_.initial_inflow_sigma_ms * th.next();
      const double dphi = settings_.initial_inflow_sigma_deg * kDegToRad * th.next();
      speed_[j] = u0 + ds;
      direction_[j] = phi0 + dphi;
      a += (u0 + ds) * std::cos(phi0 + dphi) - u0 * std::cos(phi0);
      b += (u0 + ds) * std::sin(phi0 + dphi) - u0 * std::sin(phi0);
    }
    delta.head(nu_).setConstant(a);
    delta.tail(nv_).setConstant(b);
    if (a != 0.0 || b != 0.0) add_to_velocities(*models_.front(), members_[j], delta);
  }
  cycle_ = 0;
  update_mean();
}

void Enkf::analyse(const model::TurbineCommands& q, const Observation& y) {
  WFLAB_DEMAND(y.value.size() == static_cast<Eigen::Index>(sensors_.size()) && y.present.size() == sensors_.size());
  std::vector<Eigen::Index> used;
  for (std::size_t s = 0; s < sensors_.size(); ++s)
    if (y.present[s]) used.push_back(static_cast<Eigen::Index>(s));
  if (used.empty()) return;
  const Eigen::Index N = settings_.members, m = static_cast<Eigen::Index>(used.size());
  const Eigen::Index nvel = nu_ + nv_, extra = settings_.estimate_inflow ? 2 : 0;
  Eigen::MatrixXd Yf(m, N), X(nvel + extra, N), E(m, N);
  Eigen::VectorXd all(static_cast<Eigen::Index>(sensors_.size()));
  for (Eigen::Index j = 0; j < N; ++j) {
    const auto& mem = members_[static_cast<std::size_t>(j)];
    predict(sensors_, *models_.front(), mem, q, all);
    for (Eigen::Index r = 0; r < m; ++r) Yf(r, j) = all[used[static_cast<std::size_t>(r)]];
    X.col(j).head(nvel) = mem.x.head(nvel);
    if (extra) X(nvel, j) = speed_[static_cast<std::size_t>(j)], X(nvel + 1, j) = direction_[static_cast<std::size_t>(j)];
  }
  Eigen::VectorXd yv(m), sigma(m);
  Eigen::MatrixXd rxy(nvel + extra, m), ryy(m, m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const Eigen::Index s = used[static_cast<std::size_t>(r)];
    const Sensor& sen = sensors_[static_cast<std::size_t>(s)];
    yv[r] = y.value[s];
    sigma[r] = sen.sigma;
    for (Eigen::Index j = 0; j < N; ++j) {
      NormalStream eps(settings_.seed ^ name_key(sen.name), static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(cycle_),
                       Purpose::observation);
      E(r, j) = sen.sigma * eps.next();
    }
    rxy.col(r) = rho_xy_full_.col(s);
    for (Eigen::Index r2 = 0; r2 < m; ++r2) ryy(r, r2) = rho_yy_full_(s, used[static_cast<std::size_t>(r2)]);
  }
  const bool localise = settings_.localization_m > 0.0;
  // The inflow is seen by every sensor. Where ρ_yy decorrelates the sensors (turbines 5 D apart
  // are beyond 2c), each sensor's regression on the inflow would be added m times over.
  // WFObs_o_enkf_localization.m weights a site-wide parameter's row by 1/m ("normalized to reduce
  // sensitivity"); wflab weights it by the mean of ρ_yy, which is that 1/m when ρ_yy is the
  // identity and 1 when it is all ones (a length beyond the domain: no localisation).
  if (localise && extra) rxy.bottomRows(extra).setConstant(ryy.mean());
  // WFObs_o_enkf.m: the forecast's anomalies are inflated by sqrt(r_infl) (a covariance inflation
  // by r) before the analysis, the predicted outputs are not: C_xy grows by sqrt(r), C_yy stays.
  // With localisation, each unknown's factor is 1 + (sqrt(r) - 1) max_s ρ(unknown, sensor): the
  // spread is inflated where the analysis can take it back, not where no sensor reaches (there
  // WFObs's uniform factor made the spread grow as sqrt(r)^k until a member diverged, measured:
  // docs/estimation.md). Without localisation it is WFObs's uniform sqrt(r).
  if (settings_.inflation != 1.0) {
    const double g = std::sqrt(settings_.inflation) - 1.0;
    Eigen::VectorXd f = Eigen::VectorXd::Constant(X.rows(), 1.0 + g);
    if (localise) f.head(nvel) = (rxy.topRows(nvel).rowwise().maxCoeff().array() * g + 1.0).matrix();
    inflate_rows(X, f);
  }
  enkf_analysis(X, Yf, yv, sigma, E, localise ? &rxy : nullptr, localise ? &ryy : nullptr);
  Eigen::VectorXd delta(nvel);
  const auto& p = models_.front()->params();
  const double case_speed = std::max({std::hypot(p.u_inf, p.v_inf), 1.0});
  for (Eigen::Index j = 0; j < N; ++j) {
    auto& mem = members_[static_cast<std::size_t>(j)];
    delta = X.col(j).head(nvel) - mem.x.head(nvel);
    add_to_velocities(*models_.front(), mem, delta);
    if (extra) {
      speed_[static_cast<std::size_t>(j)] = std::clamp(X(nvel, j), 0.1 * case_speed, 2.0 * case_speed);
      direction_[static_cast<std::size_t>(j)] = std::clamp(X(nvel + 1, j), -kMaxDirectionRad, kMaxDirectionRad);
    }
  }
}

void Enkf::forecast_member(model::WindFarmModel& model, std::size_t j, const model::TurbineCommands& q) {
  auto& mem = members_[j];
  model.set_inflow(mem, speed_[j] * std::cos(direction_[j]), speed_[j] * std::sin(direction_[j]));
  (void)model.step(mem, q);
  const double su = std::sqrt(settings_.process_noise_u), sv = std::sqrt(settings_.process_noise_v);
  if (su > 0.0 || sv > 0.0) {
    NormalStream w(settings_.seed, j, static_cast<std::uint64_t>(cycle_), Purpose::process_noise);
    Eigen::VectorXd delta(nu_ + nv_);
    for (int r = 0; r < nu_; ++r) delta[r] = su * w.next();
    for (int r = 0; r < nv_; ++r) delta[nu_ + r] = sv * w.next();
    add_to_velocities(model, mem, delta);
  }
  if (settings_.estimate_inflow) {
    NormalStream walk(settings_.seed, j, static_cast<std::uint64_t>(cycle_), Purpose::inflow_walk);
    speed_[j] += settings_.inflow_walk_ms * walk.next();
    direction_[j] = std::clamp(direction_[j] + settings_.inflow_walk_deg * kDegToRad * walk.next(), -kMaxDirectionRad,
                               kMaxDirectionRad);
  }
}

void Enkf::forecast(const model::TurbineCommands& q) {
  const std::size_t N = members_.size(), T = models_.size();
  std::vector<std::exception_ptr> errors(N);
  auto work = [&](std::size_t t) {
    for (std::size_t j = t; j < N; j += T) {
      try {
        forecast_member(*models_[t], j, q);
      } catch (...) {
        errors[j] = std::current_exception();
      }
    }
  };
  if (T == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < T; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  for (std::size_t j = 0; j < N; ++j) {
    if (!errors[j]) continue;
    try {
      std::rethrow_exception(errors[j]);
    } catch (const NumericalError& e) {  // the first member that failed, whatever the threads
      throw NumericalError(e.step(), e.time_s(), "estimator enkf, member " + std::to_string(j + 1) + ": " + e.where(),
                           e.detail());
    }
  }
}

void Enkf::assimilate(const model::TurbineCommands& q, const Observation& y) {
  analyse(q, y);
  forecast(q);
  ++cycle_;
  update_mean();
}

void Enkf::update_mean() {
  const double w = 1.0 / static_cast<double>(members_.size());
  mean_ = members_.front();
  const auto average = [&](auto field) {
    auto& out = mean_.*field;
    for (std::size_t j = 1; j < members_.size(); ++j) out += members_[j].*field;
    out *= w;
  };
  for (auto f : {&model::FlowState::u, &model::FlowState::v, &model::FlowState::p}) {
    auto& out = mean_.*f;
    for (std::size_t j = 1; j < members_.size(); ++j) {
      const auto& in = members_[j].*f;
      for (std::size_t c = 0; c < out.size(); ++c) out[c] += in[c];
    }
    for (double& c : out) c *= w;
  }
  average(&model::FlowState::x);
  bool prev = true, prev2 = true;
  for (const auto& mem : members_) {
    prev = prev && mem.x_prev.size() == mem.x.size();
    prev2 = prev2 && mem.x_prev2.size() == mem.x.size();
  }
  if (prev) average(&model::FlowState::x_prev); else mean_.x_prev.resize(0);
  if (prev2) average(&model::FlowState::x_prev2); else mean_.x_prev2.resize(0);
  const InflowEstimate in = inflow();
  models_.front()->set_inflow(mean_, in.u_ms, in.v_ms);
}

InflowEstimate Enkf::inflow() const {
  double s = 0, d = 0;
  for (std::size_t j = 0; j < speed_.size(); ++j) s += speed_[j], d += direction_[j];
  s /= static_cast<double>(speed_.size());
  d /= static_cast<double>(speed_.size());
  return {s * std::cos(d), s * std::sin(d)};
}

nlohmann::json Enkf::config_json() const {
  const auto& s = settings_;
  return {{"members", s.members},
          {"inflation", s.inflation},
          {"localization_m", s.localization_m},
          {"process_noise_u", s.process_noise_u},
          {"process_noise_v", s.process_noise_v},
          {"initial_variance_u", s.initial_variance_u},
          {"initial_variance_v", s.initial_variance_v},
          {"estimate_inflow", s.estimate_inflow},
          {"initial_inflow_sigma_ms", s.initial_inflow_sigma_ms},
          {"initial_inflow_sigma_deg", s.initial_inflow_sigma_deg},
          {"inflow_walk_ms", s.inflow_walk_ms},
          {"inflow_walk_deg", s.inflow_walk_deg},
          {"member_krylov_rel_tol", s.member_krylov_rel_tol},
          {"threads", s.threads},
          {"seed", s.seed}};
}

}  // namespace wflab::estimation
