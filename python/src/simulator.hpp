#pragma once
// The state the Python Simulator holds: a case, its plant model and one flow state.
#include <memory>

#include "wflab/io/case_config.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::py {

struct Simulator {
  explicit Simulator(const io::CaseConfig& c)
      : config(c), model(std::make_unique<model::WindFarmModel>(c.model, c.solver)), state(model->initial_state()) {
    commands = model::TurbineCommands::uniform(model->num_turbines(), 2.0, 0.0);
  }
  io::CaseConfig config;
  std::unique_ptr<model::WindFarmModel> model;
  model::FlowState state;
  model::TurbineCommands commands;  ///< the inputs of the last step (greedy before the first)
};

}  // namespace wflab::py
