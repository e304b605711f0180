#pragma once
/// @file The WFSim flow model: advances any compatible FlowState by one time step (STYLE §3).
#include <memory>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/model/discretization.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::model {

/// Grid, rotor cells, fixed sparsity pattern, symbolic factorization and scratch of one case.
/// Holds no flow state: step() advances the FlowState it is given, so a controller can step
/// copies of a state with its own model instance.
class WindFarmModel {
 public:
  /// A solution with a velocity beyond this multiple of the inflow speed (at least 1 m/s) is a
  /// divergence (NumericalError): wakes only slow the flow, and the speed-ups beside them are tens
  /// of percent, so no developed flow of this model comes near it.
  static constexpr double kDivergenceSpeedFactor = 3.0;

  /// @pre params validated by io/config (rotors inside the equations, grid >= 6 x 6).
  WindFarmModel(const ModelParams& params, const solver::SolverOptions& options);
  ~WindFarmModel();
  WindFarmModel(const WindFarmModel&) = delete;
  WindFarmModel& operator=(const WindFarmModel&) = delete;

  [[nodiscard]] const ModelParams& params() const noexcept { return params_; }
  [[nodiscard]] const solver::SolverOptions& solver_options() const noexcept { return options_; }
  [[nodiscard]] const Grid& grid() const noexcept { return grid_; }
  [[nodiscard]] const std::vector<RotorCells>& rotors() const noexcept { return rotors_; }
  [[nodiscard]] std::size_t num_turbines() const noexcept { return rotors_.size(); }
  [[nodiscard]] const Discretization& discretization() const noexcept { return disc_; }
  [[nodiscard]] std::string_view solver_name() const;
  [[nodiscard]] solver::SolveStats last_solve_stats() const;

  /// The inflow (u, v) [m/s] that a step starting at time t uses: the schedule's value at t
  /// (spec §10), or the case's constant inflow.
  [[nodiscard]] std::pair<double, double> inflow_at(double t) const;

  /// Uniform initial fields u = u_inf, v = v_inf, p = p_init, t = 0 (spec §5.1); with an inflow
  /// schedule, its value at t = 0 (spec §10).
  [[nodiscard]] FlowState initial_state() const;

  /// Turbine power and rotor velocity from the fields of `state` with `commands` (spec §4.3).
  [[nodiscard]] TurbineOutputs outputs(const FlowState& state, const TurbineCommands& commands) const;

  /// One time step k -> k+1 (spec §5.2): returns the powers of step k (from the state at its
  /// start), then solves, relaxes (first step only), updates the ghosts; state.time_s += h.
  /// @throws ConfigError if commands do not have one entry per turbine.
  /// @throws NumericalError (step, time, where) on a non-finite input/output or a failed solve;
  /// state is then left unchanged.
  /// @param initial_guess if given, the iterative backend starts from it (a prediction
  /// warm-started from a nearby trajectory); otherwise, not on the first step, from
  /// 3 (state.x − state.x_prev) + state.x_prev2 when the state knows both earlier solutions and
  /// they move smoothly (‖Δ_k − Δ_{k−1}‖ <= ½ ‖Δ_k‖, Δ_k = state.x − state.x_prev), from
  /// 2 state.x − state.x_prev when it knows one, else from state.x. Direct backends ignore it.
  /// Afterwards state.x_prev is the x the step started from, state.x_prev2 its x_prev.
  TurbineOutputs step(FlowState& state, const TurbineCommands& commands,
                      const Eigen::VectorXd* initial_guess = nullptr);

  /// Solves E(at)ᵀ x = rhs with this model's linear solver (adjoints, controllers.md §2.2); x is
  /// the initial guess on entry (used by the iterative backend). E depends only on the fields.
  /// @throws NumericalError if the solve fails.
  void solve_transposed(const FlowState& at, const Eigen::VectorXd& rhs, Eigen::VectorXd& x);

  /// Gathers the unknowns from field arrays into X ordering (p from the p field, which the ghost
  /// update has partly overwritten: this is not the solution vector, see FlowState::x).
  [[nodiscard]] Eigen::VectorXd gather(const FlowState& state) const;

  /// The state whose solution vector is x (spec §1.3 ordering): x scattered into the
  /// uniform-inflow fields of initial_state(), then the ghost update of spec §5.4 — exactly what
  /// step() does with the solution of a solve — and FlowState::x = x. So residuals and Jacobians
  /// can be evaluated as functions of X (controllers.md §0.3). time_s and step are those of the
  /// initial state (0); set step > 0 before stepping it unless the first-step relaxation of
  /// spec §5.2 is wanted.
  /// @pre x.size() == grid().n().
  [[nodiscard]] FlowState state_from_vector(const Eigen::VectorXd& x) const;
  /// The same with the inflow columns (u[1][·], u[2][·], v[1][·]) and time of `like`, for a state
  /// under a time-varying inflow.
  [[nodiscard]] FlowState state_from_vector(const Eigen::VectorXd& x, const FlowState& like) const;

  /// Sets the inflow columns of `s` to (u, v) (spec §10 items 1–2): without a schedule a step
  /// keeps them, so they are the inflow of a state (an estimator's members carry their own).
  void set_inflow(FlowState& s, double u, double v) const;
  /// Fields from state.x: scatter, then ghost update (the inflow entries are left as they are);
  /// after a change of x from outside a solve (an estimator's analysis).
  void fields_from_solution(FlowState& state) const;

 private:
  void scatter(const Eigen::VectorXd& x, FlowState& state) const;
  void update_ghosts(FlowState& state) const;
  void check_system(long k, double t_next) const;
  void check_solution(const Eigen::VectorXd& x, const FlowState& state) const;
  [[nodiscard]] std::string unknown_name(int r) const;

  ModelParams params_;
  solver::SolverOptions options_;
  Grid grid_;
  std::vector<RotorCells> rotors_;
  double divergence_speed_;  // kDivergenceSpeedFactor x the largest inflow speed (at least 1 m/s)
  Discretization disc_;
  std::unique_ptr<solver::LinearSolver> solver_;
  Eigen::VectorXd solution_;      // scratch: X* of the current solve
  FlowState work_;                // scratch: the state being advanced
  std::vector<double> u_time_;    // scratch: u^k for Picard iterations > 1
  std::vector<double> v_time_;
  TurbineCommands zero_commands_;  // E does not depend on the commands
};

}  // namespace wflab::model
