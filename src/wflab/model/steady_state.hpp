#pragma once
/// @file The steady state of the model for held inputs: the zero of
///
///     F_ss(X, q) = (E(X) − A) X − b(X, q)      (controllers.md eq. 0.2),
///
/// the state a run with the inputs held converges to (the time term cancels at a fixed point, so
/// it does not depend on the time step). Solved by Newton's method with the exact
/// K = ∂F_ss/∂X of model::Linearization, factorized with KLU; when Newton does not reduce the
/// residual (far from the fixed point, where the upwind switches and the mixing length make
/// F_ss only piecewise smooth) the solver advances the dynamic model some steps with the inputs
/// held (a pseudo-transient continuation) and tries Newton again from there. Each Newton step is
/// shortened (1, 1/2, 1/4, ...) until it reduces ‖F_ss‖.
#include <Eigen/Core>
#include <functional>
#include <memory>

#include "wflab/model/discretization.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::solver {
class KluSolver;
}

namespace wflab::model {

class WindFarmModel;

struct SteadyOptions {
  /// Converged when ‖F_ss‖₂ <= rel_tol · ‖b_scale‖₂ (b_scale = the right-hand side of the
  /// steady system, E(X)X's size), and the last Newton update moved no u, v unknown by more
  /// than step_tol [m/s].
  double rel_tol = 1e-12;
  double step_tol = 1e-9;
  int max_newton = 25;          ///< Newton iterations per attempt
  int max_backtracks = 6;       ///< step halvings per Newton iteration before the attempt stops
  long steps_between = 200;     ///< time steps of the dynamic model between Newton attempts
  long max_time_steps = 40000;  ///< give up after this many time steps in all
  /// If set, called after every Newton iteration and every time step (e.g. to check for Ctrl-C);
  /// whatever it throws propagates out of solve() and the state is the last iterate.
  std::function<void()> interrupt;
};

struct SteadyReport {
  bool converged = false;
  int newton_iterations = 0;  ///< in all attempts
  long time_steps = 0;        ///< dynamic steps taken between attempts
  double residual = 0.0;      ///< ‖F_ss‖₂ / ‖b_scale‖₂ at the returned state
  double last_step_ms = 0.0;  ///< max |ΔX| over u, v of the last Newton update [m/s]
};

/// F_ss and its Newton solve for one case (the grid, parameters and rotors of `model`).
/// Holds no flow state; not thread-safe.
class SteadySolver {
 public:
  explicit SteadySolver(const WindFarmModel& model);
  ~SteadySolver();
  SteadySolver(const SteadySolver&) = delete;
  SteadySolver& operator=(const SteadySolver&) = delete;

  /// F_ss(at.x, q). @pre `at` ghost-consistent with at.x (from step() or state_from_vector()).
  const Eigen::VectorXd& residual(const FlowState& at, const TurbineCommands& q);
  /// ‖F_ss‖₂ / ‖right-hand side‖₂ at (at, q).
  [[nodiscard]] double relative_residual(const FlowState& at, const TurbineCommands& q);

  /// Moves `state` to the steady state of `q` (see the file comment); `model` is stepped for the
  /// pseudo-transient phases. time_s and step of the result are those of `state` plus the time
  /// steps taken. On failure (not converged) `state` is the last iterate and report.converged
  /// is false. @throws NumericalError if a time step fails.
  SteadyReport solve(WindFarmModel& model, FlowState& state, const TurbineCommands& q,
                     const SteadyOptions& options = {});

 private:
  Grid grid_;
  Discretization disc_;
  Linearization lin_;
  std::unique_ptr<solver::KluSolver> klu_;
  bool analyzed_ = false;
  Eigen::VectorXd f_;
  Eigen::VectorXd dx_;
};

}  // namespace wflab::model
