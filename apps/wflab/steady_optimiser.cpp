// The steady optimiser of ampc_rti's initial_guess steady_optimum (control/ampc_rti.hpp
// SteadyOptimiser): optim::optimize with one start, the model's farm power, no reachability check.
// Registered by main(); optim/ sits above control/ in the layering, so the controller cannot call it.
#include "steady_optimiser.hpp"

#include "wflab/control/ampc_rti.hpp"
#include "wflab/optim/steady_optimizer.hpp"

namespace wflab::cli {

void register_steady_optimiser() {
  control::set_steady_optimiser([](const model::ModelParams& params, const solver::SolverOptions& options,
                                   const control::Bounds& bounds, const model::TurbineCommands& start) {
    optim::SteadyObjective objective(params, options, optim::Objective::power);
    optim::OptimizerOptions o;
    o.bounds = bounds;
    o.verify_steps = 0;  // a local optimum of the model; the closed loop shows whether it is reached
    o.threads = 1;
    return optim::optimize(objective, {optim::Start{"applied", start}}, o).best.q;
  });
}

}  // namespace wflab::cli
