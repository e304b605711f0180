#pragma once
// Registers wflab's steady optimiser for ampc_rti's initial_guess steady_optimum (steady_optimiser.cpp).
#include "wflab/control/ampc_rti.hpp"

namespace wflab::cli {
/// The steady optimum of the controller's model from `start` (control::SteadyOptimiser): one start of
/// optim::optimize with the request's objective; with verify_steps > 0 the best reachable point of its
/// path. @throws NumericalError if no steady state is found, or none of the path is reachable.
model::TurbineCommands steady_optimum_for_guess(const model::ModelParams& params, const solver::SolverOptions& options,
                                                const control::Bounds& bounds, const model::TurbineCommands& start,
                                                const control::SteadyOptimumRequest& request);
void register_steady_optimiser();
}  // namespace wflab::cli
