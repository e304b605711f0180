#include "wflab/estimation/open_loop.hpp"

#include "wflab/model/wind_farm_model.hpp"

namespace wflab::estimation {

InflowEstimate inflow_of(const model::FlowState& s) { return {s.u.front(), s.v.front()}; }

model::ModelParams without_schedule(model::ModelParams params) {
  params.inflow_schedule = {};
  return params;
}

OpenLoop::OpenLoop(const model::ModelParams& params, const solver::SolverOptions& options)
    : model_(std::make_unique<model::WindFarmModel>(without_schedule(params), options)) {}

OpenLoop::~OpenLoop() = default;

void OpenLoop::start(const model::FlowState& initial) { state_ = initial; }

void OpenLoop::assimilate(const model::TurbineCommands& q, const Observation& /*y: never used*/) {
  (void)model_->step(state_, q);
}

}  // namespace wflab::estimation
