#include "wflab/control/greedy.hpp"

namespace wflab::control {

Greedy::Greedy(Settings& s) {
  config_.ct_prime = s.get_double("ct_prime", config_.ct_prime);
  if (!(config_.ct_prime > 0)) s.add_issue("ct_prime", std::to_string(config_.ct_prime), "a positive C'_T");
}

void Greedy::reset(const ControlSetup& setup) {
  commands_ = model::TurbineCommands::uniform(setup.n_turbines, config_.ct_prime, 0.0);
  project_onto_bounds(commands_, setup.bounds);
}

model::TurbineCommands Greedy::update(const Measurements& /*m*/) { return commands_; }

nlohmann::json Greedy::config_json() const { return {{"ct_prime", config_.ct_prime}}; }

}  // namespace wflab::control
