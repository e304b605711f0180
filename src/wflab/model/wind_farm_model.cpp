#include "wflab/model/wind_farm_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"

namespace wflab::model {

namespace {
// FlowState's members, for the check that copy_for_step() copies every one.
struct FlowStateMembers {
  int nx, ny;
  std::vector<double> u, v, p;
  Eigen::VectorXd x, x_prev, x_prev2;
  double time_s;
  long step;
};
static_assert(sizeof(FlowState) == sizeof(FlowStateMembers), "FlowState has a new member: copy it in copy_for_step()");

// to = from, but for x_prev and x_prev2, which the end of a step takes over from the old state:
// two vector copies fewer (2 x 26 kB on the paper grid, 3 % of a step at a steady state).
void copy_for_step(const FlowState& from, FlowState& to) {
  to.nx = from.nx;
  to.ny = from.ny;
  to.u = from.u;
  to.v = from.v;
  to.p = from.p;
  to.x = from.x;
  to.time_s = from.time_s;
  to.step = from.step;
}
}  // namespace

WindFarmModel::WindFarmModel(const ModelParams& params, const solver::SolverOptions& options)
    : params_(params),
      options_(options),
      grid_(params.length_x, params.length_y, params.nx, params.ny),
      rotors_(locate_rotors(grid_, params)),
      divergence_speed_(kDivergenceSpeedFactor *
                        std::max({std::hypot(params.u_inf, params.v_inf), params.inflow_schedule.max_speed(), 1.0})),
      disc_(grid_, params, rotors_),
      solver_(solver::make_linear_solver(options)),
      solution_(grid_.n()) {
  // Symbolic analysis once, with E of the uniform initial flow as the reference matrix (E does
  // not depend on the commands, which enter only the right-hand side).
  const FlowState s0 = initial_state();
  disc_.assemble(s0.u, s0.v, s0.u, s0.v, true,
                 TurbineCommands::uniform(rotors_.size(), 0.0, 0.0));
  solver_->analyze(disc_.matrix(), disc_.blocks());
}

WindFarmModel::~WindFarmModel() = default;

std::string_view WindFarmModel::solver_name() const { return solver_->name(); }
solver::SolveStats WindFarmModel::last_solve_stats() const { return solver_->last_stats(); }

std::pair<double, double> WindFarmModel::inflow_at(double t) const {
  return params_.inflow_schedule.empty() ? std::pair{params_.u_inf, params_.v_inf} : params_.inflow_schedule.at(t);
}

void WindFarmModel::set_inflow(FlowState& s, double u, double v) const {
  for (int j = 1; j <= grid_.ny(); ++j) {
    s.u[static_cast<std::size_t>(grid_.field(1, j))] = u;
    s.u[static_cast<std::size_t>(grid_.field(2, j))] = u;
    s.v[static_cast<std::size_t>(grid_.field(1, j))] = v;
  }
}

FlowState WindFarmModel::initial_state() const {
  FlowState s;
  s.nx = grid_.nx();
  s.ny = grid_.ny();
  const auto size = static_cast<std::size_t>(grid_.field_size());
  const auto [u0, v0] = inflow_at(0.0);
  s.u.assign(size, u0);
  s.v.assign(size, v0);
  s.p.assign(size, params_.p_init);
  s.x = gather(s);
  return s;
}

Eigen::VectorXd WindFarmModel::gather(const FlowState& s) const {
  Eigen::VectorXd x(grid_.n());
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  for (int i = 3; i <= nx - 1; ++i)
    for (int j = 2; j <= ny - 1; ++j) x[grid_.u_unknown(i, j)] = s.u[grid_.field(i, j)];
  for (int i = 2; i <= nx - 1; ++i)
    for (int j = 3; j <= ny - 1; ++j) x[grid_.v_unknown(i, j)] = s.v[grid_.field(i, j)];
  for (int i = 2; i <= nx - 1; ++i)
    for (int j = 2; j <= ny - 1; ++j)
      if (const int r = grid_.p_unknown(i, j); r >= 0) x[r] = s.p[grid_.field(i, j)];
  return x;
}

void WindFarmModel::scatter(const Eigen::VectorXd& x, FlowState& s) const {
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  for (int i = 3; i <= nx - 1; ++i)
    for (int j = 2; j <= ny - 1; ++j) s.u[grid_.field(i, j)] = x[grid_.u_unknown(i, j)];
  for (int i = 2; i <= nx - 1; ++i)
    for (int j = 3; j <= ny - 1; ++j) s.v[grid_.field(i, j)] = x[grid_.v_unknown(i, j)];
  // The correct scatter (WFSim misplaces the last column by one cell, spec §5.4).
  for (int i = 2; i <= nx - 1; ++i)
    for (int j = 2; j <= ny - 1; ++j)
      if (const int r = grid_.p_unknown(i, j); r >= 0) s.p[grid_.field(i, j)] = x[r];
}

void WindFarmModel::update_ghosts(FlowState& s) const {
  // Spec §5.4, in its order. The inflow columns (u at i = 1, 2; v at I = 1) keep their Dirichlet
  // values, so the zero-gradient copies skip them.
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  auto f = [&](int i, int j) { return static_cast<std::size_t>(grid_.field(i, j)); };
  for (int i = 3; i <= nx; ++i) s.u[f(i, 1)] = s.u[f(i, 2)];
  for (int i = 3; i <= nx; ++i) s.u[f(i, ny)] = s.u[f(i, ny - 1)];
  for (int j = 1; j <= ny; ++j) s.u[f(nx, j)] = s.u[f(nx - 1, j)];
  for (int i = 2; i <= nx; ++i) s.v[f(i, 2)] = s.v[f(i, 3)];
  for (int i = 2; i <= nx; ++i) s.v[f(i, 1)] = s.v[f(i, 2)];
  for (int i = 2; i <= nx; ++i) s.v[f(i, ny)] = s.v[f(i, ny - 1)];
  for (int j = 1; j <= ny; ++j) s.v[f(nx, j)] = s.v[f(nx - 1, j)];
  for (int i = 1; i <= nx; ++i) s.p[f(i, 2)] = s.p[f(i, 3)];
  for (int i = 1; i <= nx; ++i) s.p[f(i, ny - 1)] = s.p[f(i, ny - 2)];
  for (int j = 1; j <= ny; ++j) s.p[f(nx - 1, j)] = s.p[f(nx - 2, j)];
  for (int i = 1; i <= nx; ++i) s.p[f(i, 1)] = s.p[f(i, 2)];
  for (int i = 1; i <= nx; ++i) s.p[f(i, ny)] = s.p[f(i, ny - 1)];
  for (int j = 1; j <= ny; ++j) s.p[f(nx, j)] = s.p[f(nx - 1, j)];
}

void WindFarmModel::fields_from_solution(FlowState& s) const {
  scatter(s.x, s);
  update_ghosts(s);
}

FlowState WindFarmModel::state_from_vector(const Eigen::VectorXd& x) const {
  WFLAB_DEMAND(x.size() == grid_.n());
  FlowState s = initial_state();
  s.x = x;
  fields_from_solution(s);
  return s;
}

FlowState WindFarmModel::state_from_vector(const Eigen::VectorXd& x, const FlowState& like) const {
  WFLAB_DEMAND(x.size() == grid_.n() && like.u.size() == static_cast<std::size_t>(grid_.field_size()));
  FlowState s = initial_state();
  const int c = grid_.field(1, 1);
  set_inflow(s, like.u[static_cast<std::size_t>(c)], like.v[static_cast<std::size_t>(c)]);
  s.time_s = like.time_s;
  s.step = like.step;
  s.x = x;
  fields_from_solution(s);
  return s;
}

void WindFarmModel::solve_transposed(const FlowState& at, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
  if (zero_commands_.ct_prime.size() != rotors_.size())
    zero_commands_ = TurbineCommands::uniform(rotors_.size(), 0.0, 0.0);
  disc_.assemble(at.u, at.v, at.u, at.v, true, zero_commands_);
  try {
    solver_->factorize(disc_.matrix());
    solver_->solve_transposed(rhs, x);
  } catch (const solver::LinearSolverFailure& e) {
    throw NumericalError(at.step, at.time_s, "transposed linear solve (" + std::string(solver_->name()) + ")", e.what());
  }
  for (int r = 0; r < x.size(); ++r)
    if (!std::isfinite(x[r]))
      throw NumericalError(at.step, at.time_s, "transposed linear solve: " + unknown_name(r), "non-finite value");
}

TurbineOutputs WindFarmModel::outputs(const FlowState& state, const TurbineCommands& commands) const {
  TurbineOutputs out;
  out.power.resize(rotors_.size());
  out.rotor_u.resize(rotors_.size());
  out.thrust.resize(rotors_.size());
  out.tower_moment.resize(rotors_.size());
  for (std::size_t t = 0; t < rotors_.size(); ++t) {
    const auto e = evaluate_rotor(grid_, state.u, state.v, rotors_[t], commands.ct_prime[t],
                                  commands.yaw[t], disc_.actuator(t), {});
    out.power[t] = e.power;
    out.rotor_u[t] = e.rotor_u;
    out.thrust[t] = e.thrust;
    out.tower_moment[t] = e.thrust * params_.hub_height_of(t);
  }
  return out;
}

void WindFarmModel::check_system(long k, double t_next) const {
  // A vanishing or non-finite central coefficient means the scheme broke down (e.g. reversed
  // flow through a rotor): report where, before a solver reports a singular matrix.
  const auto& b = disc_.rhs();
  for (int r = 0; r < grid_.nu() + grid_.nv(); ++r) {
    const double d = disc_.central_coefficient(r);
    if (std::isfinite(d) && d > 0.0 && std::isfinite(b[r])) continue;
    std::ostringstream where;
    where << (r < grid_.nu() ? "u" : "v") << " momentum equation at " << unknown_name(r);
    std::ostringstream detail;
    detail << "central coefficient a_P = " << d << ", right-hand side " << b[r]
           << " (the upwind scheme needs a_P > 0; the flow has likely reversed or diverged)";
    throw NumericalError(k, t_next, where.str(), detail.str());
  }
}

std::string WindFarmModel::unknown_name(int r) const {
  std::ostringstream os;
  if (r < grid_.nu()) {
    os << "u[" << 3 + r / (grid_.ny() - 2) << "][" << 2 + r % (grid_.ny() - 2) << "]";
  } else if (r < grid_.nu() + grid_.nv()) {
    const int q = r - grid_.nu();
    os << "v[" << 2 + q / (grid_.ny() - 3) << "][" << 3 + q % (grid_.ny() - 3) << "]";
  } else {
    os << "p unknown " << r - grid_.nu() - grid_.nv();
  }
  return os.str();
}

void WindFarmModel::check_solution(const Eigen::VectorXd& x, const FlowState& state) const {
  for (int r = 0; r < x.size(); ++r) {
    if (std::isfinite(x[r])) continue;
    throw NumericalError(state.step + 1, state.time_s + params_.dt, "linear solve: " + unknown_name(r),
                         "non-finite value " + std::to_string(x[r]));
  }
  // Divergence: a velocity far above the inflow speed (the scheme runs away long before it
  // produces a NaN or a negative a_P, and the powers of such a flow are meaningless).
  const double limit = divergence_speed_;
  const int nvel = grid_.nu() + grid_.nv();
  for (int r = 0; r < nvel; ++r) {
    if (std::abs(x[r]) <= limit) continue;
    std::ostringstream os;
    os << "velocity " << x[r] << " m/s, beyond " << kDivergenceSpeedFactor << " x the inflow speed (" << limit
       << " m/s): the flow has diverged";
    throw NumericalError(state.step + 1, state.time_s + params_.dt, "linear solve: " + unknown_name(r), os.str());
  }
}

TurbineOutputs WindFarmModel::step(FlowState& state, const TurbineCommands& commands,
                                   const Eigen::VectorXd* initial_guess) {
  const std::size_t nt = rotors_.size();
  if (commands.ct_prime.size() != nt || commands.yaw.size() != nt) {
    throw ConfigError("commands", std::to_string(commands.ct_prime.size()) + " C'_T and " +
                                      std::to_string(commands.yaw.size()) + " yaw values",
                      "one C'_T and one yaw per turbine (" + std::to_string(nt) + ")");
  }
  const long k = state.step + 1;
  const double t_next = state.time_s + params_.dt;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!std::isfinite(commands.ct_prime[t]) || !std::isfinite(commands.yaw[t]))
      throw NumericalError(k, t_next, "commands of turbine " + std::to_string(t + 1),
                           "non-finite C'_T or yaw");
  }

  // Power of step k from the state at its start (spec §4.3).
  TurbineOutputs out = outputs(state, commands);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!std::isfinite(out.power[t]))
      throw NumericalError(k, t_next, "power of turbine " + std::to_string(t + 1),
                           "non-finite value " + std::to_string(out.power[t]));
  }

  const bool first = state.step == 0;
  const bool steady_first = first && !params_.start_uniform;
  const int max_it = first ? (params_.start_uniform ? options_.max_it : options_.max_it_steady)
                           : options_.max_it_dyn;
  // Work on a scratch copy (its buffers are reused from step to step), so a failed step leaves
  // `state` unchanged.
  FlowState& work = work_;
  copy_for_step(state, work);
  if (!params_.inflow_schedule.empty()) {  // the inflow at the start of the step (spec §10)
    const auto [ub, vb] = params_.inflow_schedule.at(state.time_s);
    set_inflow(work, ub, vb);
  }
  if (max_it > 1) {
    u_time_ = state.u;
    v_time_ = state.v;
  }
  // Initial guess of the first solve when none is given: the extrapolation in time from the last
  // solutions, quadratic 3 X_k − 3 X_{k−1} + X_{k−2} when the state knows both earlier ones,
  // linear 2 X_k − X_{k−1} when it knows one (issue 17: fewer Krylov iterations in a transient).
  // The quadratic one only where the solutions move smoothly, ‖Δ_k − Δ_{k−1}‖ <= ½ ‖Δ_k‖ with
  // Δ_k = X_k − X_{k−1}; else X_k (issue 28). Near a steady state the Δ are the solver's own
  // residual noise, uncorrelated from step to step (‖Δ_k − Δ_{k−1}‖ ≈ √2 ‖Δ_k‖), and the
  // extrapolation X_k + 2 Δ_k − Δ_{k−1} amplified that noise past the tolerance that X_k already
  // met: half the steady steps did one Krylov iteration (and built the preconditioner) for none.
  // X_k = X_{k−1} bit for bit (a step whose guess met the tolerance; from then on every step does)
  // gives X_k without the norms, as the test would unless X_{k−2} = X_k too (then the
  // extrapolation is X_k). The test is scale-free and uses only what the state holds, so a resumed
  // run is bit-identical to an uninterrupted one. The result is a converged solve either way.
  const Eigen::Index n = state.x.size();
  int known = first || initial_guess || state.x_prev.size() != n ? 0 : state.x_prev2.size() == n ? 2 : 1;
  if (known == 2) {
    const auto bytes = sizeof(double) * static_cast<std::size_t>(n);
    const bool stationary = std::memcmp(state.x.data(), state.x_prev.data(), bytes) == 0;
    if (stationary || !((state.x - 2.0 * state.x_prev + state.x_prev2).squaredNorm() <=
                        0.25 * (state.x - state.x_prev).squaredNorm()))
      known = 0;
  }
  const std::vector<double>& ut = max_it > 1 ? u_time_ : state.u;
  const std::vector<double>& vt = max_it > 1 ? v_time_ : state.v;

  double eps = INFINITY;
  double eps_prev = INFINITY;
  int it = 0;
  do {
    ++it;
    disc_.assemble(work.u, work.v, ut, vt, !steady_first, commands);
    check_system(k, t_next);
    try {
      solver_->factorize(disc_.matrix());
      if (it == 1 && initial_guess)  // for iterative backends
        solution_ = *initial_guess;
      else if (it == 1 && known == 2)
        solution_ = 3.0 * (work.x - state.x_prev) + state.x_prev2;
      else if (it == 1 && known == 1)
        solution_ = 2.0 * work.x - state.x_prev;
      else
        solution_ = work.x;
      solver_->solve(disc_.rhs(), solution_);
    } catch (const solver::LinearSolverFailure& e) {
      throw NumericalError(k, t_next, "linear solve (" + std::string(solver_->name()) + ")", e.what());
    }
    check_solution(solution_, state);
    // First-step relaxation alpha = 1 - 0.9^it (spec §5.2 item 5); alpha = 1 afterwards.
    const double alpha = first ? 1.0 - std::pow(0.9, it) : 1.0;
    if (max_it > 1) {  // convergence measure of spec §5.2, on the relaxed update
      const int nu = grid_.nu();
      const int nv = grid_.nv();
      const double du = alpha * (solution_.head(nu) - work.x.head(nu)).norm();
      const double dv = alpha * (solution_.segment(nu, nv) - work.x.segment(nu, nv)).norm();
      eps_prev = eps;
      eps = std::sqrt(dv + du) / ((grid_.ny() - 2) * (grid_.nx() - 2)) / 2.0;
    }
    if (alpha == 1.0)
      work.x.swap(solution_);
    else
      work.x = (1.0 - alpha) * work.x + alpha * solution_;
    fields_from_solution(work);
  } while (it < max_it && eps > options_.conv_eps && eps < eps_prev);

  work.time_s = t_next;
  work.step = k;
  // The new state's earlier solutions are the old state's x_prev and x; `state` becomes the
  // scratch copy below, so its buffers are taken over (swapped), not copied.
  work.x_prev2.swap(state.x_prev);
  work.x_prev.swap(state.x);
  std::swap(state, work);
  return out;
}

}  // namespace wflab::model
