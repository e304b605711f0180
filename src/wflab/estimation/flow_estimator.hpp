#pragma once
/// @file The flow estimators of the harness (STYLE §12b, estimation.md §2–§3): each owns model
/// instances of the controller's parameters, is told the applied inputs and the measurements of
/// every step, and keeps an estimate of the flow (and of the inflow) on the controller's grid.
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>
#include <vector>

#include "wflab/estimation/sensors.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::estimation {

/// The inflow (u, v) an estimate holds [m/s]: the values of its inflow columns.
struct InflowEstimate {
  double u_ms = 0.0;
  double v_ms = 0.0;
};

class FlowEstimator {
 public:
  virtual ~FlowEstimator() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Starts from `initial` (a state of the controller's grid whose inflow columns hold the
  /// initial inflow, and whose step count is the plant's, so no first-step relaxation is done).
  virtual void start(const model::FlowState& initial) = 0;
  /// Step k: y_k was measured with q_k applied (on the flow X_k at the step's start, as the
  /// plant's powers of step k); afterwards estimate() is of X_{k+1}.
  /// @throws NumericalError if a member's step fails (its index in `where`).
  virtual void assimilate(const model::TurbineCommands& q, const Observation& y) = 0;
  /// X̂ of the controller's grid: its fields, x (and the earlier solutions when known), and its
  /// inflow columns at inflow().
  [[nodiscard]] virtual const model::FlowState& estimate() const = 0;
  [[nodiscard]] virtual InflowEstimate inflow() const = 0;
  /// The members of an ensemble estimator (for its spread); nullptr for a single estimate.
  [[nodiscard]] virtual const std::vector<model::FlowState>* ensemble() const { return nullptr; }
  /// Every setting, resolved (for the summary).
  [[nodiscard]] virtual nlohmann::json config_json() const = 0;
};

/// (u, v) of the inflow columns of `s` (u[1][1], v[1][1]: set together by the model).
[[nodiscard]] InflowEstimate inflow_of(const model::FlowState& s);

/// The controller's parameters as an estimator's models use them: no inflow schedule, so a
/// step keeps the inflow its state carries (each member's own, or the initial estimate's).
[[nodiscard]] model::ModelParams without_schedule(model::ModelParams params);

}  // namespace wflab::estimation
