#pragma once
/// @file Inputs and outputs of the turbines for one step (STYLE §3).
#include <vector>

namespace wflab::model {

/// Per-turbine inputs held during one step: disk-based thrust coefficient C'_T [-] and yaw [rad].
struct TurbineCommands {
  std::vector<double> ct_prime;
  std::vector<double> yaw;  ///< [rad]; positive yaw pushes the wake towards +y (spec §4.2, §7.3)

  /// All turbines at the same C'_T and yaw.
  static TurbineCommands uniform(std::size_t n, double ct_prime, double yaw_rad) {
    return {std::vector<double>(n, ct_prime), std::vector<double>(n, yaw_rad)};
  }
};

/// Per-turbine outputs of one step, computed from the state at the start of the step (spec §4.3).
struct TurbineOutputs {
  std::vector<double> power;   ///< P_t [W]
  std::vector<double> rotor_u; ///< mean of u over the rotor cells [m/s]
  std::vector<double> thrust;  ///< F_t, the rotor's thrust force [N] (RotorEvaluation::thrust, spec §4.2)
  /// M_t = F_t · hub height [N m]: a proxy of the tower-base fore-aft bending moment (the thrust
  /// acting at the hub, the tower's own wind load and the rotor's weight moment left out)
  std::vector<double> tower_moment;
  [[nodiscard]] double total_power() const {
    double s = 0.0;
    for (double p : power) s += p;
    return s;
  }
};

}  // namespace wflab::model
