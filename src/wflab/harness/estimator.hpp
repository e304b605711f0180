#pragma once
/// @file Which flow estimator a run uses, and what the harness records of it (STYLE §1, §12b).
/// `perfect` hands the controller a copy of the plant state, as in the paper. `open_loop` and
/// `enkf` (estimation/) run on the controller's model: the harness measures the plant every step
/// (the configured sensors, with seeded noise), hands the estimator the applied inputs and the
/// measurements, and gives the controller the estimate. The name is written into every result.
#include <memory>
#include <span>
#include <string>
#include <optional>
#include <vector>

#include "wflab/estimation/flow_estimator.hpp"
#include "wflab/estimation/settings.hpp"
#include "wflab/harness/faults.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
class Grid;
}

namespace wflab::harness {

class Estimator {
 public:
  /// @throws ConfigError for an unknown estimator name (lists the known ones).
  explicit Estimator(const std::string& name);
  /// @throws ConfigError for an unknown estimator name.
  explicit Estimator(estimation::EstimatorSettings settings);
  [[nodiscard]] const std::string& name() const noexcept { return settings_.name; }
  [[nodiscard]] const estimation::EstimatorSettings& settings() const noexcept { return settings_; }
  ~Estimator();
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;

  /// Model mismatch in grid resolution: hand the controller the plant's state on its own grid
  /// (`controller` has other nx, ny over the same lengths). Each field value f[i][J] of the
  /// estimate is the bilinear interpolation of the plant's field at the primary coordinates
  /// (X_i, Y_J) of the controller's grid (the placement the spec uses for turbines, §1.2), and
  /// X̂ gathers the interpolated fields (WindFarmModel::gather). With another estimator, the
  /// same interpolation gives the plant's fields on the controller's grid for the RMSE.
  /// @pre the plant's and the controller's lengths are equal (checked by harness::run_case).
  void resample_to(const model::ModelParams& plant, const model::ModelParams& controller,
                   const solver::SolverOptions& options);
  /// True after resample_to().
  [[nodiscard]] bool resamples() const noexcept { return plant_nx_ != 0; }

  /// Prepares a run of an estimator other than `perfect` (a no-op for `perfect`): the plant's
  /// sensors, the estimator on the controller's model and its initial estimate (settings'
  /// initial_state; `initial` is that state when it is a checkpoint, already loaded by the caller).
  /// @param plant_start the plant's state at the start (for initial_state: plant, the default
  ///   inflow and the step count). @throws ConfigError if a probe is outside the domain.
  void prepare(const model::WindFarmModel& plant, const model::FlowState& plant_start,
               const model::ModelParams& controller, const solver::SolverOptions& options,
               const std::optional<model::FlowState>& initial = std::nullopt);
  /// True for every estimator but `perfect`.
  [[nodiscard]] bool active() const noexcept { return static_cast<bool>(impl_); }
  /// The grid of the estimate (the controller's). @pre active() or resamples().
  [[nodiscard]] const model::Grid& grid() const;

  /// The estimate X̂_k given the plant state X_k (`perfect`: a copy or its interpolation; the
  /// others ignore the plant and return their own estimate).
  const model::FlowState& estimate(const model::FlowState& plant_state);

  /// Measures the plant at the start of step k with q_k applied (y_k: the sensors' values plus
  /// noise, absent where a sample period skips them), then the active faults' drop-outs and
  /// stuck sensors (FaultInjector::filter). @pre active().
  void measure(const model::WindFarmModel& plant, const model::FlowState& state, const model::TurbineCommands& q,
               FaultInjector& faults);
  /// Gives the estimator y_k and q_k (afterwards its estimate is of X_{k+1}); returns its wall
  /// time [s]. @pre active(). @throws NumericalError from a member's step.
  double assimilate(const model::TurbineCommands& q);

  /// The timeseries columns an active estimator adds (issue 23 item 4): each sensor's measured
  /// value (meas_<sensor>_<unit>; a probe's true value too), est_rmse_u_ms, est_rmse_v_ms,
  /// est_U_<i>_ms, est_inflow_u_ms, est_inflow_v_ms, estimator_s. None for `perfect`.
  [[nodiscard]] std::vector<std::string> columns() const;
  /// Their values after assimilate() of step k, against the plant's state X_{k+1}: one per column.
  void record(const model::FlowState& plant_after, const model::TurbineCommands& q, double estimator_s,
              std::span<double> out);
  /// What the last record() found, for the run's summary.
  struct Recorded {
    double rmse_u_ms = 0, rmse_v_ms = 0;      ///< RMSE of û, v̂ against the plant [m/s]
    double inflow_u_ms = 0, inflow_v_ms = 0;  ///< the estimated inflow
  };
  [[nodiscard]] const Recorded& last_recorded() const noexcept { return recorded_; }

  /// {"settings": the resolved settings, "sensors": [{name, sigma, every_steps}]} (for the summary).
  [[nodiscard]] nlohmann::json describe() const;

  [[nodiscard]] static std::vector<std::string> names();

 private:
  /// The plant's fields interpolated onto the controller's grid, into `out` (x gathered).
  void interpolate(const model::FlowState& plant_state, model::FlowState& out) const;

  estimation::EstimatorSettings settings_;
  model::FlowState estimate_;
  model::FlowState plant_on_grid_;  ///< scratch: the plant's state on the controller's grid
  int plant_nx_ = 0, plant_ny_ = 0;
  std::unique_ptr<model::WindFarmModel> target_;  ///< the controller's grid
  std::unique_ptr<estimation::FlowEstimator> impl_;
  std::vector<estimation::Sensor> plant_sensors_;
  estimation::Observation y_;
  Eigen::VectorXd truth_;  ///< the sensors' noise-free values of the last measure()
  long measured_steps_ = 0;
  std::size_t n_columns_ = 0;  ///< columns().size(), fixed by prepare()
  Recorded recorded_;
};

}  // namespace wflab::harness
