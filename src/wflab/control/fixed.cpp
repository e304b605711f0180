#include "wflab/control/fixed.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace wflab::control {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string list_text(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(17);
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
  return os.str();
}
}  // namespace

Fixed::Fixed(Settings& s) {
  config_.ct = s.get_double_list("ct", config_.ct);
  config_.yaw_deg = s.get_double_list("yaw_deg", config_.yaw_deg);
}

Fixed::Fixed(InputSchedule schedule, std::string description)
    : inputs_(std::move(description)), schedule_(std::move(schedule)), given_schedule_(true) {}

void Fixed::reset(const ControlSetup& setup) {
  const std::size_t n = setup.n_turbines;
  if (given_schedule_) {
    for (const auto& c : schedule_.commands)
      if (c.ct_prime.size() != n || c.yaw.size() != n)
        throw ConfigError("inputs", inputs_, "one C'_T and one yaw per turbine (" + std::to_string(n) + ")");
    return;
  }
  std::vector<ConfigIssue> issues;
  const auto expand = [&](const std::vector<double>& v, const std::string& key) {
    if (v.size() != 1 && v.size() != n)
      issues.push_back({"fixed." + key, list_text(v), "one value, or one per turbine (" + std::to_string(n) + ")"});
    return v.size() == n ? v : std::vector<double>(n, v.empty() ? 0.0 : v.front());
  };
  const auto ct = expand(config_.ct, "ct");
  const auto yaw = expand(config_.yaw_deg, "yaw_deg");
  for (std::size_t t = 0; t < n && issues.empty(); ++t) {
    if (!(ct[t] >= 0.0 && ct[t] <= 10.0))
      issues.push_back({"fixed.ct", list_text(config_.ct), "C'_T in [0, 10] (turbine " + std::to_string(t + 1) + ")"});
    if (!(std::abs(yaw[t]) < 90.0))
      issues.push_back({"fixed.yaw_deg", list_text(config_.yaw_deg), "-90 < yaw < 90 (turbine " + std::to_string(t + 1) + ")"});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  model::TurbineCommands c;
  c.ct_prime = ct;
  for (double y : yaw) c.yaw.push_back(y * kDegToRad);
  schedule_ = {{-std::numeric_limits<double>::infinity()}, {std::move(c)}};
}

model::TurbineCommands Fixed::update(const Measurements& m) { return schedule_.at(m.t_s); }

nlohmann::json Fixed::config_json() const {
  nlohmann::json j = {{"ct", config_.ct}, {"yaw_deg", config_.yaw_deg}, {"inputs", inputs_}};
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
