#include "wflab/control/ampc_terminal.hpp"

#include "wflab/core/assert.hpp"
#include "wflab/optim/steady_optimizer.hpp"

namespace wflab::control {

SteadyTerminalCost::SteadyTerminalCost(const model::ModelParams& params, const solver::SolverOptions& options,
                                       TerminalCost kind, double weight_steps, double p_ref_w, double mu,
                                       double mu_yaw_rad2) {
  WFLAB_DEMAND(kind != TerminalCost::first_order);
  model::SteadyOptions steady;
  steady.max_time_steps = kMaxTimeSteps;
  const bool power = kind == TerminalCost::steady_power;
  objective_ = std::make_unique<optim::SteadyObjective>(params, options,
                                                        power ? optim::Objective::power : optim::Objective::sfo_cost,
                                                        optim::CostWeights{p_ref_w, mu, mu_yaw_rad2}, steady);
  model::SteadyOptions newton_only = steady;
  newton_only.max_time_steps = 0;
  trial_objective_ = std::make_unique<optim::SteadyObjective>(
      params, options, power ? optim::Objective::power : optim::Objective::sfo_cost,
      optim::CostWeights{p_ref_w, mu, mu_yaw_rad2}, newton_only);
  scale_ = power ? weight_steps : weight_steps * p_ref_w;
}

SteadyTerminalCost::~SteadyTerminalCost() = default;

SteadyTerminalCost::Value SteadyTerminalCost::evaluate(const model::FlowState& from, const model::TurbineCommands& q,
                                                       bool with_gradient) {
  optim::SteadyObjective& f = with_gradient ? *objective_ : *trial_objective_;
  f.set_warm_state(from);
  optim::Evaluation e = f.evaluate(q, with_gradient);
  Value v;
  v.value = -scale_ * e.objective;
  if (with_gradient) v.gradient = -scale_ * e.gradient;
  v.farm_power_w = e.farm_power_w;
  v.steady = std::move(e.state);
  v.newton_iterations = e.report.newton_iterations;
  v.time_steps = e.report.time_steps;
  return v;
}

}  // namespace wflab::control
