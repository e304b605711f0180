#pragma once
/// Test support: the minimal closed loop of controllers.md §0.1 with the perfect estimator,
/// for controller tests (the project's harness in src/wflab/harness is the real runner).
///
/// Call k: the controller gets Measurements{P_{k−1}, X̂_k = X_k, q_{k−1}}, returns q_k, which is
/// projected onto the bounds; the plant steps (X_k, q_k) → X_{k+1} and reports P_k.
#include <functional>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::test_support {

struct LoopStep {
  long k = 0;
  const model::TurbineCommands* commands = nullptr;  ///< q_k
  double total_power_w = 0.0;                        ///< P_k (the step with q_k)
};

/// Runs `steps` calls from `state` (advanced in place). `power` holds P_{−1} on entry and the
/// last step's powers on exit; `applied` holds q_{−1} on entry and the last command on exit.
inline void run_closed_loop(model::WindFarmModel& plant, model::FlowState& state, control::Controller& controller,
                            const control::ControlSetup& setup, std::vector<double>& power,
                            model::TurbineCommands& applied, long steps,
                            const std::function<void(const LoopStep&)>& on_step = {}) {
  for (long k = 0; k < steps; ++k) {
    control::Measurements m;
    m.k = k;
    m.t_s = setup.start_time_s + static_cast<double>(k) * setup.dt_s;
    m.power_w = power;
    m.applied = &applied;
    m.flow_estimate = controller.needs_flow_estimate() ? &state : nullptr;
    model::TurbineCommands q = controller.update(m);
    control::project_onto_bounds(q, setup.bounds);
    const model::TurbineOutputs out = plant.step(state, q);
    power = out.power;
    applied = std::move(q);
    if (on_step) on_step({k, &applied, out.total_power()});
  }
}

}  // namespace wflab::test_support
