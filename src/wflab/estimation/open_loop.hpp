#pragma once
/// @file `open_loop` (estimation.md §2): the controller's model stepped with the applied inputs
/// from its initial state and inflow, never corrected: the reference an estimator has to beat.
#include <memory>

#include "wflab/estimation/flow_estimator.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
}

namespace wflab::estimation {

class OpenLoop final : public FlowEstimator {
 public:
  /// @param params the controller's model (its inflow schedule, if any, is not used: the inflow
  ///   stays what the initial state holds).
  OpenLoop(const model::ModelParams& params, const solver::SolverOptions& options);
  ~OpenLoop() override;
  [[nodiscard]] std::string_view name() const override { return "open_loop"; }
  void start(const model::FlowState& initial) override;
  void assimilate(const model::TurbineCommands& q, const Observation& y) override;
  [[nodiscard]] const model::FlowState& estimate() const override { return state_; }
  [[nodiscard]] InflowEstimate inflow() const override { return inflow_of(state_); }
  [[nodiscard]] nlohmann::json config_json() const override { return nlohmann::json::object(); }

 private:
  std::unique_ptr<model::WindFarmModel> model_;
  model::FlowState state_;
};

}  // namespace wflab::estimation
