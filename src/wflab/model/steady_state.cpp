#include "wflab/model/steady_state.hpp"

#include <cmath>

#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/klu_solver.hpp"

namespace wflab::model {

namespace {
solver::KluOptions steady_klu_options() {
  solver::KluOptions o;  // as for SFO's K (model/sensitivity.cpp): same matrix
  o.ordering = solver::KluOptions::Ordering::umfpack;
  o.scaling = solver::KluOptions::Scaling::none;
  return o;
}
}  // namespace

SteadySolver::SteadySolver(const WindFarmModel& model)
    : grid_(model.grid()),
      disc_(model.grid(), model.params(), model.rotors()),
      lin_(model),
      klu_(std::make_unique<solver::KluSolver>(steady_klu_options())) {}

SteadySolver::~SteadySolver() = default;

const Eigen::VectorXd& SteadySolver::residual(const FlowState& at, const TurbineCommands& q) {
  // With u_time = u the time term m X appears on both sides and cancels: E(X) X − (m X + b).
  disc_.assemble(at.u, at.v, at.u, at.v, true, q);
  f_ = disc_.matrix() * at.x;
  f_ -= disc_.rhs();
  return f_;
}

double SteadySolver::relative_residual(const FlowState& at, const TurbineCommands& q) {
  const double r = residual(at, q).norm();
  const double scale = disc_.rhs().norm();
  return scale > 0 ? r / scale : r;
}

SteadyReport SteadySolver::solve(WindFarmModel& model, FlowState& state, const TurbineCommands& q,
                                 const SteadyOptions& o) {
  SteadyReport rep;
  const int nuv = grid_.nu() + grid_.nv();
  while (true) {
    // One Newton attempt from the current state; keep the best iterate.
    FlowState it = state;
    double r = relative_residual(it, q);
    double step = INFINITY;
    for (int n = 0; n < o.max_newton; ++n) {
      if (r <= o.rel_tol && step <= o.step_tol) break;
      lin_.assemble_steady_jacobian(it, q);
      if (!analyzed_) {
        klu_->analyze(lin_.steady_jacobian(), {});
        analyzed_ = true;
      }
      try {
        klu_->factorize(lin_.steady_jacobian());
        dx_.resize(f_.size());
        klu_->solve(f_, dx_);
      } catch (const solver::LinearSolverFailure&) {
        break;  // singular K: continue in time
      }
      ++rep.newton_iterations;
      if (o.interrupt) o.interrupt();
      // Backtracking on the step length: the first of 1, 1/2, 1/4, ... that reduces ‖F_ss‖.
      bool accepted = false;
      double lambda = 1.0;
      for (int b = 0; b <= o.max_backtracks && !accepted; ++b, lambda *= 0.5) {
        const Eigen::VectorXd x_new = it.x - lambda * dx_;
        if (!x_new.allFinite()) continue;
        FlowState next = model.state_from_vector(x_new, it);
        const double r_new = relative_residual(next, q);
        if (!(r_new < r) && r_new > o.rel_tol) continue;
        step = lambda * dx_.head(nuv).cwiseAbs().maxCoeff();
        it = std::move(next);
        r = r_new;
        accepted = true;
      }
      if (!accepted) break;  // no decrease along the Newton direction: not in its basin yet
    }
    if (r <= o.rel_tol && step <= o.step_tol) {
      state = std::move(it);
      rep.converged = true;
      rep.residual = r;
      rep.last_step_ms = step;
      return rep;
    }
    if (rep.time_steps >= o.max_time_steps) {
      rep.residual = relative_residual(state, q);
      return rep;
    }
    for (long k = 0; k < o.steps_between; ++k) {
      model.step(state, q);
      if (o.interrupt) o.interrupt();
    }
    rep.time_steps += o.steps_between;
  }
}

}  // namespace wflab::model
