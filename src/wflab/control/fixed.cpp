#include "wflab/control/fixed.hpp"

#include <cmath>
#include <numbers>

namespace wflab::control {

Fixed::Fixed(Settings& s) {
  // The lists are checked in reset(), when the number of turbines is known.
  config_.ct = s.get_string("ct", config_.ct);
  config_.yaw_deg = s.get_string("yaw_deg", config_.yaw_deg);
  config_.inputs = s.get_string("inputs", config_.inputs);
  if (!config_.inputs.empty() && (s.has("ct") || s.has("yaw_deg")))
    s.add_issue("inputs", config_.inputs, "either inputs (a schedule) or constant ct/yaw_deg, not both");
}

Fixed::Fixed(io::InputSchedule schedule, std::string description)
    : schedule_(std::move(schedule)), given_schedule_(true) {
  config_.inputs = std::move(description);
}

void Fixed::reset(const ControlSetup& setup) {
  if (given_schedule_) {
    for (const auto& c : schedule_.commands)
      if (c.ct_prime.size() != setup.n_turbines || c.yaw.size() != setup.n_turbines)
        throw ConfigError("inputs", config_.inputs, "one C'_T and one yaw per turbine (" + std::to_string(setup.n_turbines) + ")");
    return;
  }
  schedule_ = config_.inputs.empty()
                  ? io::constant_inputs(config_.ct, config_.yaw_deg, setup.n_turbines)
                  : io::read_input_schedule(config_.inputs, setup.n_turbines, setup.start_time_s);
}

model::TurbineCommands Fixed::update(const Measurements& m) { return schedule_.at(m.t_s); }

nlohmann::json Fixed::config_json() const {
  nlohmann::json j = {{"ct", config_.ct}, {"yaw_deg", config_.yaw_deg}, {"inputs", config_.inputs}};
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t r = 0; r < schedule_.times_s.size(); ++r) {
    nlohmann::json yaw = nlohmann::json::array();
    for (double y : schedule_.commands[r].yaw) yaw.push_back(y * 180.0 / std::numbers::pi);
    rows.push_back({{"t_s", std::isfinite(schedule_.times_s[r]) ? nlohmann::json(schedule_.times_s[r]) : nlohmann::json("-inf")},
                    {"ct_prime", schedule_.commands[r].ct_prime},
                    {"yaw_deg", yaw}});
  }
  j["resolved_rows"] = rows;
  return j;
}

}  // namespace wflab::control
