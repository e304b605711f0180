#pragma once
/// @file The quasi-static optimum along a time-varying wind (issue 25 item 4): the steady optimum
/// of a steady objective (the farm power or SFO's cost J, optim::Objective) at waypoints of the
/// inflow, each warm-started from the previous one, and interpolated in time.
///
/// At waypoint t_w the inflow (u, v) = schedule(t_w) (model/inflow.hpp) is held: the case with
/// that constant inflow is a `wflab optimize` problem, solved by optim::optimize with its steady
/// model, objective and reachability check. The first waypoint runs from the given starts
/// (greedy by default, as `wflab optimize --starts 1`) with the cold reference steady state, so at
/// a constant wind every waypoint is `wflab optimize`'s optimum. Every later waypoint has one
/// start, the previous waypoint's optimum, and its reference steady state is Newton's from the
/// previous optimum's steady state with the new inflow in its inflow columns (the cold start if
/// that fails). If that start ends without a reachable point (the previous optimum of the power,
/// at the edge of the reachable steady states, can have no steady state at the next wind, or one
/// the time stepping does not reach), the waypoint is optimised again from the first waypoint's
/// starts, as the first one. A waypoint whose inflow equals the previous one's is the same problem and takes
/// its result (a local optimiser restarted at a non-stationary reachable point would creep on,
/// and the quasi-static optimum would change while the wind does not).
///
/// Between waypoints the inputs (C'_T and yaw) and the steady farm power are interpolated
/// linearly in time and held before the first and after the last waypoint. The steady power so
/// interpolated is a quasi-static reference: what the farm would give if the flow were at the
/// steady state of each moment's wind with the optimum's inputs. It is a bound, not a reachable
/// trajectory: the flow needs minutes to follow a change of wind or inputs, and the optimum
/// changes at once with the wind. (It is a local optimum of the model, so a controller can in
/// principle exceed it.)
#include <cstddef>
#include <string>
#include <vector>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/steady_state.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/optim/steady_optimizer.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::optim {

/// Where the waypoints lie and how each is optimised.
struct MovingOptimumOptions {
  double duration_s = 0.0;      ///< the scenario's length [s]: waypoints in [0, duration_s]
  double every_s = 60.0;        ///< waypoint spacing [s] (0, every_s, 2 every_s, ..., and duration_s)
  std::vector<double> times_s;  ///< if not empty: the waypoint times [s] instead (increasing, in [0, duration_s])
  /// The optimiser of every waypoint (its `threads` only for the first waypoint's starts; its
  /// `check_threads` for every waypoint, with speculate_bisection where the previous waypoint
  /// bisected its path: the results do not depend on either).
  OptimizerOptions optimizer;
  /// The first waypoint's starts; empty: greedy (C'_T 2, yaw 0), as `wflab optimize --starts 1`.
  std::vector<Start> first_starts;
};

/// The waypoint times of `o`. @throws ConfigError (naming every_s or times_s) if duration_s <= 0,
/// every_s <= 0 without times_s, or times_s not strictly increasing within [0, duration_s].
[[nodiscard]] std::vector<double> waypoint_times(const MovingOptimumOptions& o);

/// The optimum at one waypoint.
struct Waypoint {
  double t_s = 0.0;                ///< time since the start of the scenario [s]
  double u = 0.0, v = 0.0;         ///< the inflow held there [m/s]
  model::TurbineCommands q;        ///< the optimum's inputs (yaw in rad)
  double farm_power_w = 0.0;       ///< its steady farm power [W]
  std::vector<double> power_w;     ///< per turbine [W]
  double cost = 0.0;               ///< SFO's J of it (whatever the objective)
  double objective = 0.0;          ///< f of the objective in use
  double kkt = 0.0;                ///< optim::kkt_residual at it
  bool reachable = false;          ///< reached by the time stepping (OptimumResult::best_reachable_start)
  std::string kind;                ///< "local optimum", "last reachable point of the path", "unreachable steady state"
  std::string start;               ///< the start it came from ("greedy", "previous", ...)
  bool same_inflow_as_previous = false;  ///< the previous waypoint's result, taken over (file comment)
  bool warm_reference = false;     ///< its reference steady state came from the previous waypoint's
  /// Why the start from the previous optimum was given up for the first waypoint's starts ("" if
  /// it was not: file comment).
  std::string restart;
  int evaluations = 0;             ///< steady solves of its optimisation (0 if taken over)
  int failed_evaluations = 0;
  double seconds = 0.0;            ///< wall time of its optimisation
  /// Where `seconds` went, summed over its optimisations (the warm start and, if it was
  /// restarted, the first starts'): StartResult's search (NLopt and the evaluations), of it the
  /// evaluations without a steady state, and the reachability checks and bisection.
  double search_seconds = 0.0;
  double failed_solve_seconds = 0.0;
  double reachability_seconds = 0.0;
  int reachability_checks = 0;     ///< time-stepped checks (OptimizerOptions::verify_steps each)
  int checks_run = 0;              ///< with the checks run beside them for nothing (check_threads)
  long skipped_time_steps = 0;     ///< of the checks' steps: at a fixed point, not computed
};

/// The quasi-static optimum of one objective along the wind.
struct MovingOptimum {
  Objective objective = Objective::power;
  std::vector<Waypoint> waypoints;  ///< in time order
  double seconds = 0.0;             ///< wall time of all waypoints
  double cpu_seconds = 0.0;         ///< CPU time of the thread that computed them (all waypoints)

  /// The inputs at time t [s]: linear in time between waypoints, held outside. @pre waypoints not empty.
  [[nodiscard]] model::TurbineCommands commands_at(double t) const;
  /// The steady farm power at time t [W], interpolated the same way. @pre waypoints not empty.
  [[nodiscard]] double farm_power_at(double t) const;
};

/// The quasi-static optimum of `objective` along `params.inflow_schedule` (times from the start of
/// the scenario; empty: the constant u_inf, v_inf), with the steady model of `params` and
/// `solver` (file comment). Every waypoint builds its own SteadyObjective of the case with that
/// inflow held. @throws ConfigError as waypoint_times(), or from optimize() (a start of the wrong
/// size). @throws NumericalError if a waypoint has no steady state from any start (it names the
/// waypoint's time and inflow).
[[nodiscard]] MovingOptimum track_optimum(const model::ModelParams& params, const solver::SolverOptions& solver,
                                          Objective objective, const CostWeights& weights,
                                          const model::SteadyOptions& steady, const MovingOptimumOptions& options);

/// track_optimum() for several objectives, `threads` of them at once (each on its own thread;
/// the results do not depend on the thread count). Results in the order of `objectives`.
/// @throws whatever track_optimum() throws for the first objective that fails.
[[nodiscard]] std::vector<MovingOptimum> track_optima(const model::ModelParams& params,
                                                      const solver::SolverOptions& solver,
                                                      const std::vector<Objective>& objectives,
                                                      const CostWeights& weights, const model::SteadyOptions& steady,
                                                      const MovingOptimumOptions& options, int threads);

/// How a run follows a moving optimum, over its rows k = 0..K−1 (row k: the step that starts at
/// t_k = k·dt since the start of the scenario, its farm power from the flow at that time and the
/// inputs applied over it, as in timeseries.csv).
struct Tracking {
  double energy_wh = 0.0;          ///< Σ_k P_k dt of the run [Wh]
  double optimum_energy_wh = 0.0;  ///< Σ_k P*(t_k) dt [Wh]
  double energy_pct = 0.0;         ///< 100 (energy / optimum_energy − 1)
  std::vector<double> energy_pct_by_quarter;  ///< the same over the four quarters of the rows
  double power_rms_error_w = 0.0;  ///< sqrt(mean_k (P_k − P*(t_k))²) [W]
  double power_mean_error_w = 0.0; ///< mean_k (P_k − P*(t_k)) [W]
  double ct_rms_error = 0.0;       ///< sqrt(mean over k and turbines of (C'_T − C'_T*)²)
  double yaw_rms_error_deg = 0.0;  ///< the same for the yaw [deg]
  double yaw_max_error_deg = 0.0;  ///< max over k and turbines of |γ − γ*| [deg]
};

/// The tracking of `optimum` by a run: farm power p_w[k] [W], ct[k][i], yaw_deg[k][i] [deg].
/// @pre the rows have the optimum's number of turbines; dt > 0.
[[nodiscard]] Tracking tracking(const MovingOptimum& optimum, double dt, const std::vector<double>& p_w,
                                const std::vector<std::vector<double>>& ct,
                                const std::vector<std::vector<double>>& yaw_deg);

}  // namespace wflab::optim
