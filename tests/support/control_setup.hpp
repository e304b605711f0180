#pragma once
/// Test support: the ControlSetup of a case with greedy initial commands (C'_T = 2, yaw = 0),
/// default solver options and bounds.
#include "wflab/control/controller.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::test_support {

inline control::ControlSetup greedy_setup_for(const model::ModelParams& p) {
  control::ControlSetup s;
  s.n_turbines = p.turbines.size();
  s.initial_commands = model::TurbineCommands::uniform(s.n_turbines, 2.0, 0.0);
  s.model_params = p;
  return s;
}

}  // namespace wflab::test_support
