#pragma once
/// @file A yaw drive's constraints inside a controller (issue 25): a rate limit and a dead band.
/// The harness's rate limits (harness::Perturbations) are the plant's; these are the controller's
/// own choice of how to drive the yaw (WFCRL caps the yaw rate at 0.3 deg/s; real yaw controllers
/// act on a misalignment only beyond a dead band), so its cost in power and its saving in yaw
/// travel can be measured (summary.json "loads").
#include <span>
#include <string>
#include <vector>

namespace wflab::control {

class Settings;

/// The settings, as a controller reads them (keys yaw_rate_limit_deg_s, yaw_dead_band_deg).
struct YawActuatorConfig {
  double rate_limit_deg_s = 0.0;  ///< at most this yaw rate [deg/s]; 0 = no limit
  double dead_band_deg = 0.0;     ///< a drive at rest starts only when the target is farther than this [deg]; 0 = none
  [[nodiscard]] bool active() const { return rate_limit_deg_s > 0.0 || dead_band_deg > 0.0; }
};

/// Reads the two keys from `s` (defaults 0) and checks them (check_yaw_actuator).
[[nodiscard]] YawActuatorConfig read_yaw_actuator(Settings& s);
/// Records in `s` (thrown by its finish()) each field that is not finite and >= 0, naming the key
/// and the value.
void check_yaw_actuator(const YawActuatorConfig& c, Settings& s);

/// Per turbine, the next yaw command from the controller's target and the yaw applied over the
/// last step: a drive at rest holds the applied yaw while |target − applied| <= dead band; once
/// the target is farther it starts, and moves towards the target by at most rate · dt a step
/// until it reaches it, then rests again (hysteresis: it does not stop at the edge of the band).
class YawActuator {
 public:
  /// @pre config has been validated (both >= 0), dt_s > 0.
  void reset(const YawActuatorConfig& config, double dt_s, std::size_t n_turbines);
  /// The commands [rad] for `target` [rad] from `applied` [rad] (one entry per turbine each).
  void apply(std::span<const double> target, std::span<const double> applied, std::span<double> command);
  [[nodiscard]] const YawActuatorConfig& config() const noexcept { return config_; }

 private:
  YawActuatorConfig config_;
  double max_step_ = 0.0;  // [rad] per step; 0 = no limit
  double dead_band_ = 0.0;  // [rad]
  std::vector<bool> moving_;
};

}  // namespace wflab::control
