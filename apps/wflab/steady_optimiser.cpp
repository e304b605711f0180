// The steady optimiser of ampc_rti's initial_guess steady_optimum (control/ampc_rti.hpp
// SteadyOptimiser): optim::optimize with one start, the model's farm power or SFO's cost J, with
// or without the reachability check (SteadyOptimumRequest::verify_steps).
// Registered by main(); optim/ sits above control/ in the layering, so the controller cannot call it.
#include "steady_optimiser.hpp"

#include "wflab/control/ampc_rti.hpp"
#include "wflab/core/error.hpp"
#include "wflab/optim/steady_optimizer.hpp"

namespace wflab::cli {

model::TurbineCommands steady_optimum_for_guess(const model::ModelParams& params, const solver::SolverOptions& options,
                                                const control::Bounds& bounds, const model::TurbineCommands& start,
                                                const control::SteadyOptimumRequest& request) {
  const bool j = request.objective == control::GuessObjective::sfo_cost;
  optim::SteadyObjective objective(params, options, j ? optim::Objective::sfo_cost : optim::Objective::power,
                                   optim::CostWeights{request.p_ref_w, request.mu, request.mu_yaw_per_rad2});
  optim::OptimizerOptions o;
  o.bounds = bounds;
  // 0: a local optimum of the model, reachable or not (the closed loop shows whether it is reached);
  // > 0: checked by time stepping from the steady state of `start`, bisected back along the path if not.
  o.verify_steps = request.verify_steps;
  o.threads = 1;
  const optim::OptimumResult r = optim::optimize(objective, {optim::Start{"applied", start}}, o);
  if (request.verify_steps > 0 && !r.best_reachable_start)
    throw NumericalError(0, 0.0, "ampc_rti initial_guess steady_optimum",
                         "no point of the steady optimiser's path is reachable in " +
                             std::to_string(request.verify_steps) + " time steps");
  return r.best.q;  // the best reachable point when checked (OptimumResult::best)
}

void register_steady_optimiser() { control::set_steady_optimiser(steady_optimum_for_guess); }

}  // namespace wflab::cli
