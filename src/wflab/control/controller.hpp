#pragma once
/// @file The controller interface (STYLE §1, §4; controllers.md §0.1).
///
/// A controller sees only Measurements: the turbine powers of the step just completed, the inputs
/// applied during it and, if it asks for one, a flow estimate from the harness's estimator. It
/// returns the commands for the next step. A model-based controller builds its own model from the
/// ModelParams in ControlSetup (equal to the plant's by default); it never touches the plant.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::control {

/// Box bounds on the inputs (the paper's: C'_T in [0.5, 2.5], yaw in [-30, 30] deg).
struct Bounds {
  double ct_min = 0.5;
  double ct_max = 2.5;
  double yaw_min = -30.0 * 3.14159265358979323846 / 180.0;  ///< [rad]
  double yaw_max = 30.0 * 3.14159265358979323846 / 180.0;   ///< [rad]
};

/// What a controller is told once, before the first update.
struct ControlSetup {
  std::size_t n_turbines = 0;
  Bounds bounds;
  double dt_s = 1.0;                         ///< control period = plant step [s]
  double start_time_s = 0.0;                 ///< time of the first call [s]
  model::TurbineCommands initial_commands;   ///< q_{-1}: the inputs applied before t = 0 (greedy)
  model::ModelParams model_params;           ///< for the controller's own model instance
  solver::SolverOptions solver_options;
};

/// What the harness gives the controller at call k (controllers.md §0.1).
struct Measurements {
  long k = 0;                                ///< call index, 0 at t = 0
  double t_s = 0.0;                          ///< time of the call [s]
  std::span<const double> power_w;           ///< P_{i,k-1}: powers of the step just completed [W]
  const model::TurbineCommands* applied = nullptr;    ///< q_{k-1}: inputs applied during it
  const model::FlowState* flow_estimate = nullptr;    ///< X̂_k if needs_flow_estimate(), else null
  [[nodiscard]] double total_power_w() const {
    double s = 0;
    for (double p : power_w) s += p;
    return s;
  }
};

/// How a controller's results are averaged for the metrics (controllers.md §5): the final power
/// is the mean over the last final_window_steps; settling uses a moving average of
/// settle_average_steps. Dithering controllers (ESC) need windows of a dither period.
struct MetricsHint {
  long final_window_steps = 100;
  long settle_average_steps = 1;
  std::vector<long> extra_final_windows;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The registry name ("greedy", "sfo", ...).
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// True if update() needs Measurements::flow_estimate.
  [[nodiscard]] virtual bool needs_flow_estimate() const { return false; }
  /// Prepares for a run. @throws ConfigError if the controller cannot serve this setup (e.g. a
  /// per-turbine parameter list of the wrong length).
  virtual void reset(const ControlSetup& setup) = 0;
  /// The commands q_k for the next step, inside setup.bounds.
  virtual model::TurbineCommands update(const Measurements& m) = 0;
  /// Names of the controller's own per-step signals (extra timeseries columns), fixed after reset().
  [[nodiscard]] virtual std::vector<std::string> signal_names() const { return {}; }
  /// Values of those signals after the last update(), one per name.
  virtual void signals(std::span<double> out) const { (void)out; }
  /// Counters of the last update() (linear solves, iterations, ...), for the timeseries/summary.
  [[nodiscard]] virtual nlohmann::json stats() const { return nlohmann::json::object(); }
  /// Averaging windows for this controller's metrics.
  [[nodiscard]] virtual MetricsHint metrics_hint() const { return {}; }
  /// Threads update() uses (reported with its timing).
  [[nodiscard]] virtual int threads() const { return 1; }
  /// The full resolved configuration (every field, defaults included, units in the names).
  [[nodiscard]] virtual nlohmann::json config_json() const = 0;
};

/// Clips every command onto the bounds (Euclidean projection onto the box).
void project_onto_bounds(model::TurbineCommands& q, const Bounds& b);

}  // namespace wflab::control
