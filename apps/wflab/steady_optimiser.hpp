#pragma once
// Registers wflab's steady optimiser for ampc_rti's initial_guess steady_optimum (steady_optimiser.cpp).
namespace wflab::cli {
void register_steady_optimiser();
}  // namespace wflab::cli
