#pragma once
/// @file Actuator-disk turbine model: rotor velocities, thrust, power (spec/wfsim-model.md §4).
#include <span>
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

namespace wflab::model {

/// Constants of one turbine's actuator disk (ModelParams: the case's, or the turbine's own).
struct ActuatorParams {
  double rho = 1.2;           ///< [kg/m^3]
  double force_scale = 1.9;   ///< c_f
  double power_scale = 0.99;  ///< c_p
  double diameter = 126.4;    ///< D [m]
  [[nodiscard]] double area() const;  ///< A = pi D^2 / 4 [m^2]
};

/// One rotor evaluated on the fields at the start of a step.
struct RotorEvaluation {
  double power = 0.0;    ///< P = c_p ½ρA C'_T mean_J(Ue_J^3) [W] (spec §4.3, c_f absent)
  double rotor_u = 0.0;  ///< mean over R_t of u[i_t][J] [m/s]
  /// Rotor thrust force F = A mean_J(f_J) = c_f ½ρA C'_T mean_J(Ue_J²) [N]: the force the disk
  /// applies to the flow (spec §4.2, c_f included), the 2-D model's thrust per unit area spread over
  /// the rotor area (the physical disk thrust ½ρA C'_T Ue² is F / c_f).
  double thrust = 0.0;
};

/// Inflow angle phi_in = atan(v[1][1] / u[1][1]) from the corner ghost values (spec §4.1).
[[nodiscard]] double inflow_angle(const Grid& grid, std::span<const double> u, std::span<const double> v);

/// Rotor velocities U_J = |(u[i_t][J], ½(v[i_t][J] + v[i_t][J+1]))|, Ue_J = cos(yaw) U_J,
/// thrust per unit area f_J = c_f ½ρ C'_T Ue_J² written to thrust (count() entries, if not
/// empty), and the power and thrust force of the rotor (spec §4.1–4.3). yaw in rad.
RotorEvaluation evaluate_rotor(const Grid& grid, std::span<const double> u, std::span<const double> v,
                               const RotorCells& cells, double ct_prime, double yaw,
                               const ActuatorParams& params, std::span<double> thrust);

}  // namespace wflab::model
