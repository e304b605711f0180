#include "wflab/estimation/enkf.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <numbers>
#include <thread>

#include <Eigen/Cholesky>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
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

// Rows of the analysis's row-wise passes per task: a fixed partition, whatever the threads, so
// every entry is computed by the same operations in the same order.
constexpr Eigen::Index kRowChunk = 512;
}  // namespace

/// The filter's threads, started once (not per step): run(count, fn) calls fn(task, worker) for
/// every task in [0, count), each task claimed by whichever thread is free, and returns when all
/// are done. The caller's thread takes tasks too and waits only for tasks a worker has claimed,
/// never for a worker to wake up (on a loaded machine a wake-up can take a time slice): a worker
/// that wakes after the last task was claimed finds nothing to do. A task's result must not
/// depend on the worker that runs it (each worker has its own model instance, whose step depends
/// only on its inputs); fn must not throw.
class Enkf::Workers {
 public:
  explicit Workers(std::size_t threads) {
    for (std::size_t t = 1; t < threads; ++t) threads_.emplace_back([this, t] { loop(t); });
  }
  ~Workers() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& fn) {
    if (threads_.empty() || count <= 1) {
      for (std::size_t i = 0; i < count; ++i) fn(i, 0);
      return;
    }
    Job job{&fn, count, 0};
    {
      const std::lock_guard lock(mutex_);
      job.generation = ++generation_ & 0xffffffffU;  // the ticket's high half
      job_ = job;
      done_ = 0;
      ticket_.store(job.generation << 32);  // (generation, next task)
    }
    wake_.notify_all();
    std::size_t mine = 0;
    for (std::size_t i; claim(job, i);) fn(i, 0), ++mine;
    std::unique_lock lock(mutex_);
    done_ += mine;
    finished_.wait(lock, [&] { return done_ == count; });
  }

 private:
  struct Job {
    const std::function<void(std::size_t, std::size_t)>* fn;
    std::size_t count;
    std::uint64_t generation;
  };
  // The next task of `job`, if any is left and job is still the current one.
  bool claim(const Job& job, std::size_t& task) {
    std::uint64_t t = ticket_.load();
    for (;;) {
      if ((t >> 32) != job.generation || (t & 0xffffffffU) >= job.count) return false;
      if (ticket_.compare_exchange_weak(t, t + 1)) {
        task = static_cast<std::size_t>(t & 0xffffffffU);
        return true;
      }
    }
  }
  void loop(std::size_t worker) {
    std::uint64_t seen = 0;
    for (;;) {
      Job job{};
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        job = job_;
      }
      // A task claimed here belongs to a run() that is still waiting for it, so job.fn is alive.
      std::size_t mine = 0;
      for (std::size_t i; claim(job, i);) (*job.fn)(i, worker), ++mine;
      if (mine == 0) continue;
      const std::lock_guard lock(mutex_);
      done_ += mine;
      if (done_ == job.count) finished_.notify_one();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  Job job_{};                             // the current run (under mutex_)
  std::size_t done_ = 0;                  // its tasks finished (under mutex_)
  std::uint64_t generation_ = 0;          // runs started (under mutex_); job_.generation its low 32 bits
  std::atomic<std::uint64_t> ticket_{0};  // (generation << 32) | the next task to claim
  bool stop_ = false;
};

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
  workers_ = std::make_unique<Workers>(models_.size());
  iterations_.assign(static_cast<std::size_t>(settings_.members), 0);
  const Eigen::Index N = settings_.members;
  used_.reserve(static_cast<std::size_t>(m));
  predicted_.resize(m, N);
  gain_.resize(nvel + extra, m);
  innovation_w_.resize(m, N);
  xbar_.resize(nvel + extra);
  inflate_m1_.resize(nvel + extra);
  scratch_.assign(models_.size(), Eigen::VectorXd(nvel));
  sensor_scratch_.assign(models_.size(), Eigen::VectorXd(m));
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

template <class Body>
void Enkf::for_each_member(Body&& body) {
  const std::size_t N = members_.size();
  std::vector<std::exception_ptr> errors(N);
  workers_->run(N, [&](std::size_t j, std::size_t t) {
    try {
      body(j, *models_[t], scratch_[t]);
    } catch (...) {
      errors[j] = std::current_exception();
    }
  });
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

bool Enkf::prepare_analysis(const model::TurbineCommands& q, const Observation& y) {
  WFLAB_DEMAND(y.value.size() == static_cast<Eigen::Index>(sensors_.size()) && y.present.size() == sensors_.size());
  used_.clear();
  for (std::size_t s = 0; s < sensors_.size(); ++s)
    if (y.present[s]) used_.push_back(static_cast<Eigen::Index>(s));
  if (used_.empty()) return false;
  const Eigen::Index N = settings_.members, m = static_cast<Eigen::Index>(used_.size());
  const Eigen::Index nvel = nu_ + nv_, extra = settings_.estimate_inflow ? 2 : 0;
  const auto sensor = [&](Eigen::Index r) -> const Sensor& { return sensors_[static_cast<std::size_t>(used_[static_cast<std::size_t>(r)])]; };

  // Each member's predicted measurements Ŷ_j = h(X_j^f, q), on the threads.
  auto Yf = predicted_.topRows(m);
  workers_->run(static_cast<std::size_t>(N), [&](std::size_t j, std::size_t t) {
    Eigen::VectorXd& all = sensor_scratch_[t];
    predict(sensors_, *models_[t], members_[j], q, all);
    for (Eigen::Index r = 0; r < m; ++r) Yf(r, static_cast<Eigen::Index>(j)) = all[used_[static_cast<std::size_t>(r)]];
  });

  // The measurement space (m x N, small): B = Ŷ − ȳ, S = ρ_yy ∘ C_yy + R, W = S⁻¹ D with the
  // innovations D_j = y + ε_j − Ŷ_j of the perturbed observations.
  const double scale = 1.0 / static_cast<double>(N - 1);
  const Eigen::VectorXd ybar = Yf.rowwise().mean();
  const Eigen::MatrixXd B = Yf.colwise() - ybar;
  Eigen::MatrixXd S = scale * (B * B.transpose());
  const bool localise = settings_.localization_m > 0.0;
  double rho_yy_mean = 0.0;
  for (Eigen::Index r = 0; r < m; ++r)
    for (Eigen::Index r2 = 0; r2 < m; ++r2) {
      const double rho = rho_yy_full_(used_[static_cast<std::size_t>(r)], used_[static_cast<std::size_t>(r2)]);
      rho_yy_mean += rho;
      if (localise) S(r, r2) *= rho;
    }
  rho_yy_mean /= static_cast<double>(m * m);
  auto& W = innovation_w_;
  for (Eigen::Index r = 0; r < m; ++r) {
    const Sensor& sen = sensor(r);
    S(r, r) += sen.sigma * sen.sigma;
    const double yr = y.value[used_[static_cast<std::size_t>(r)]];
    for (Eigen::Index j = 0; j < N; ++j) {
      NormalStream eps(settings_.seed ^ name_key(sen.name), static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(cycle_),
                       Purpose::observation);
      W(r, j) = yr + sen.sigma * eps.next() - Yf(r, j);
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> factor(S);
  const Eigen::MatrixXd D = W.topRows(m);
  W.topRows(m) = factor.solve(D);

  // The state space, row by row (rows chunked, each chunk on one thread; no n x N copy of the
  // ensemble): x̄, C_xy = A Bᵀ/(N−1) with A = [x_j − x̄], the inflation factor f of each row,
  // G = ρ_xy ∘ (f ∘ C_xy) (the anomalies are inflated by f before the analysis, estimation.md).
  //
  // WFObs_o_enkf.m: the forecast's anomalies are inflated by sqrt(r_infl) (a covariance inflation
  // by r) before the analysis, the predicted outputs are not: C_xy grows by sqrt(r), C_yy stays.
  // With localisation, each unknown's factor is 1 + (sqrt(r) - 1) max_s ρ(unknown, sensor): the
  // spread is inflated where the analysis can take it back, not where no sensor reaches (there
  // WFObs's uniform factor made the spread grow as sqrt(r)^k until a member diverged, measured:
  // docs/estimation.md). Without localisation it is WFObs's uniform sqrt(r).
  const double g = settings_.inflation != 1.0 ? std::sqrt(settings_.inflation) - 1.0 : 0.0;
  const double inv_n = 1.0 / static_cast<double>(N);
  const Eigen::Index chunks = (nvel + kRowChunk - 1) / kRowChunk;
  workers_->run(static_cast<std::size_t>(chunks), [&](std::size_t c, std::size_t t) {
    const Eigen::Index r0 = static_cast<Eigen::Index>(c) * kRowChunk, len = std::min(kRowChunk, nvel - r0);
    auto xbar = xbar_.segment(r0, len);
    xbar = members_.front().x.segment(r0, len);
    for (std::size_t j = 1; j < members_.size(); ++j) xbar += members_[j].x.segment(r0, len);
    xbar *= inv_n;
    auto G = gain_.block(r0, 0, len, m);
    G.setZero();
    auto a = scratch_[t].head(len);
    for (Eigen::Index j = 0; j < N; ++j) {
      a = members_[static_cast<std::size_t>(j)].x.segment(r0, len) - xbar;
      for (Eigen::Index s = 0; s < m; ++s) G.col(s) += a * B(s, j);
    }
    auto fm1 = inflate_m1_.segment(r0, len);
    for (Eigen::Index i = 0; i < len; ++i) {
      double rho_max = 0.0;
      for (Eigen::Index s = 0; s < m; ++s) {
        const double rho = localise ? rho_xy_full_(r0 + i, used_[static_cast<std::size_t>(s)]) : 1.0;
        rho_max = std::max(rho_max, rho);
        G(i, s) *= rho;
      }
      fm1[i] = localise ? g * rho_max : g;
      const double f = 1.0 + fm1[i];
      for (Eigen::Index s = 0; s < m; ++s) G(i, s) *= f * scale;
    }
  });
  if (extra) {
    // The inflow is seen by every sensor. Where ρ_yy decorrelates the sensors (turbines 5 D apart
    // are beyond 2c), each sensor's regression on the inflow would be added m times over.
    // WFObs_o_enkf_localization.m weights a site-wide parameter's row by 1/m ("normalized to
    // reduce sensitivity"); wflab weights it by the mean of ρ_yy, which is that 1/m when ρ_yy is
    // the identity and 1 when it is all ones (a length beyond the domain: no localisation).
    const double rho = localise ? rho_yy_mean : 1.0;
    for (int k = 0; k < 2; ++k) {
      const std::vector<double>& v = k == 0 ? speed_ : direction_;
      double mean = 0.0;
      for (double x : v) mean += x;
      mean *= inv_n;
      xbar_[nvel + k] = mean;
      inflate_m1_[nvel + k] = g;
      for (Eigen::Index s = 0; s < m; ++s) {
        double c = 0.0;
        for (Eigen::Index j = 0; j < N; ++j) c += (v[static_cast<std::size_t>(j)] - mean) * B(s, j);
        gain_(nvel + k, s) = rho * (1.0 + g) * scale * c;
      }
    }
  }
  return true;
}

void Enkf::apply_analysis(model::WindFarmModel& model, std::size_t j, Eigen::VectorXd& delta) {
  // X_j^a = x̄ + f ∘ (X_j^f − x̄) + G W_j, as an increment of the member's own x.
  const Eigen::Index nvel = nu_ + nv_, m = static_cast<Eigen::Index>(used_.size());
  const auto jj = static_cast<Eigen::Index>(j);
  auto& mem = members_[j];
  delta = inflate_m1_.head(nvel).cwiseProduct(mem.x.head(nvel) - xbar_.head(nvel));
  for (Eigen::Index s = 0; s < m; ++s) delta += gain_.col(s).head(nvel) * innovation_w_(s, jj);
  add_to_velocities(model, mem, delta);
  if (settings_.estimate_inflow) {
    const auto& p = model.params();
    const double case_speed = std::max({std::hypot(p.u_inf, p.v_inf), 1.0});
    double ds = inflate_m1_[nvel] * (speed_[j] - xbar_[nvel]);
    double dd = inflate_m1_[nvel + 1] * (direction_[j] - xbar_[nvel + 1]);
    for (Eigen::Index s = 0; s < m; ++s) {
      ds += gain_(nvel, s) * innovation_w_(s, jj);
      dd += gain_(nvel + 1, s) * innovation_w_(s, jj);
    }
    speed_[j] = std::clamp(speed_[j] + ds, 0.1 * case_speed, 2.0 * case_speed);
    direction_[j] = std::clamp(direction_[j] + dd, -kMaxDirectionRad, kMaxDirectionRad);
  }
}

void Enkf::analyse(const model::TurbineCommands& q, const Observation& y) {
  if (!prepare_analysis(q, y)) return;
  for_each_member([&](std::size_t j, model::WindFarmModel& model, Eigen::VectorXd& delta) { apply_analysis(model, j, delta); });
}

void Enkf::forecast_member(model::WindFarmModel& model, std::size_t j, const model::TurbineCommands& q,
                           Eigen::VectorXd& delta) {
  auto& mem = members_[j];
  model.set_inflow(mem, speed_[j] * std::cos(direction_[j]), speed_[j] * std::sin(direction_[j]));
  (void)model.step(mem, q);
  iterations_[j] = model.last_solve_stats().iterations;
  const double su = std::sqrt(settings_.process_noise_u), sv = std::sqrt(settings_.process_noise_v);
  if (su > 0.0 || sv > 0.0) {
    NormalStream w(settings_.seed, j, static_cast<std::uint64_t>(cycle_), Purpose::process_noise);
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

void Enkf::assimilate(const model::TurbineCommands& q, const Observation& y) {
  // The analysis of each member and its forecast in one pass over the members (one hand-out of
  // the threads a step for both).
  const bool analysed = prepare_analysis(q, y);
  for_each_member([&](std::size_t j, model::WindFarmModel& model, Eigen::VectorXd& delta) {
    if (analysed) apply_analysis(model, j, delta);
    forecast_member(model, j, q, delta);
  });
  ++cycle_;
  update_mean();
}

void Enkf::update_mean() {
  // Entry by entry the same sums as a loop over the members (front + ... then × 1/N), in
  // chunks of entries on the threads.
  const double w = 1.0 / static_cast<double>(members_.size());
  const auto& front = members_.front();
  bool prev = true, prev2 = true;
  for (const auto& mem : members_) {
    prev = prev && mem.x_prev.size() == mem.x.size();
    prev2 = prev2 && mem.x_prev2.size() == mem.x.size();
  }
  mean_.nx = front.nx;
  mean_.ny = front.ny;
  mean_.time_s = front.time_s;
  mean_.step = front.step;
  mean_.u.resize(front.u.size());
  mean_.v.resize(front.v.size());
  mean_.p.resize(front.p.size());
  mean_.x.resize(front.x.size());
  mean_.x_prev.resize(prev ? front.x.size() : 0);
  mean_.x_prev2.resize(prev2 ? front.x.size() : 0);
  struct Part {
    double* out;
    std::size_t offset;  // of the member's array: &(member.*)[0] + offset
    std::size_t field;   // 0..5: u, v, p, x, x_prev, x_prev2
    std::size_t len;
  };
  std::vector<Part> parts;
  const auto add_parts = [&](double* out, std::size_t size, std::size_t field) {
    for (std::size_t o = 0; o < size; o += static_cast<std::size_t>(kRowChunk))
      parts.push_back({out + o, o, field, std::min(static_cast<std::size_t>(kRowChunk), size - o)});
  };
  add_parts(mean_.u.data(), mean_.u.size(), 0);
  add_parts(mean_.v.data(), mean_.v.size(), 1);
  add_parts(mean_.p.data(), mean_.p.size(), 2);
  add_parts(mean_.x.data(), static_cast<std::size_t>(mean_.x.size()), 3);
  add_parts(mean_.x_prev.data(), static_cast<std::size_t>(mean_.x_prev.size()), 4);
  add_parts(mean_.x_prev2.data(), static_cast<std::size_t>(mean_.x_prev2.size()), 5);
  const auto data = [](const model::FlowState& s, std::size_t field) -> const double* {
    switch (field) {
      case 0: return s.u.data();
      case 1: return s.v.data();
      case 2: return s.p.data();
      case 3: return s.x.data();
      case 4: return s.x_prev.data();
      default: return s.x_prev2.data();
    }
  };
  workers_->run(parts.size(), [&](std::size_t k, std::size_t) {
    const Part& pt = parts[k];
    Eigen::Map<Eigen::VectorXd> out(pt.out, static_cast<Eigen::Index>(pt.len));
    out = Eigen::Map<const Eigen::VectorXd>(data(members_.front(), pt.field) + pt.offset, static_cast<Eigen::Index>(pt.len));
    for (std::size_t j = 1; j < members_.size(); ++j)
      out += Eigen::Map<const Eigen::VectorXd>(data(members_[j], pt.field) + pt.offset, static_cast<Eigen::Index>(pt.len));
    out *= w;
  });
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
