#include "wflab/control/yaw_actuator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "wflab/control/settings.hpp"
#include "wflab/core/assert.hpp"

namespace wflab::control {

namespace {
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
}

YawActuatorConfig read_yaw_actuator(Settings& s) {
  YawActuatorConfig c;
  c.rate_limit_deg_s = s.get_double("yaw_rate_limit_deg_s", c.rate_limit_deg_s);
  c.dead_band_deg = s.get_double("yaw_dead_band_deg", c.dead_band_deg);
  check_yaw_actuator(c, s);
  return c;
}

void check_yaw_actuator(const YawActuatorConfig& c, Settings& s) {
  const auto text = [&](const char* key, double v) {
    if (s.has(key)) return s.values().at(key);
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!(c.rate_limit_deg_s >= 0.0) || !std::isfinite(c.rate_limit_deg_s))
    s.add_issue("yaw_rate_limit_deg_s", text("yaw_rate_limit_deg_s", c.rate_limit_deg_s),
                "a yaw rate >= 0 [deg/s] (0 = no limit)");
  if (!(c.dead_band_deg >= 0.0) || !std::isfinite(c.dead_band_deg))
    s.add_issue("yaw_dead_band_deg", text("yaw_dead_band_deg", c.dead_band_deg), "an angle >= 0 [deg] (0 = no dead band)");
}

void YawActuator::reset(const YawActuatorConfig& config, double dt_s, std::size_t n_turbines) {
  WFLAB_DEMAND(config.rate_limit_deg_s >= 0.0 && config.dead_band_deg >= 0.0 && dt_s > 0.0);
  config_ = config;
  max_step_ = config.rate_limit_deg_s * kRadPerDeg * dt_s;
  dead_band_ = config.dead_band_deg * kRadPerDeg;
  moving_.assign(n_turbines, false);
}

void YawActuator::apply(std::span<const double> target, std::span<const double> applied, std::span<double> command) {
  WFLAB_DEMAND(target.size() == moving_.size() && applied.size() == moving_.size() && command.size() == moving_.size());
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    const double error = target[i] - applied[i];
    if (!moving_[i] && std::abs(error) > dead_band_) moving_[i] = true;
    if (!moving_[i]) {
      command[i] = applied[i];
      continue;
    }
    const double step = max_step_ > 0.0 ? std::clamp(error, -max_step_, max_step_) : error;
    command[i] = step == error ? target[i] : applied[i] + step;
    if (command[i] == target[i]) moving_[i] = false;
  }
}

}  // namespace wflab::control
