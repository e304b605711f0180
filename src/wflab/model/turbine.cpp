#include "wflab/model/turbine.hpp"

#include <cmath>
#include <numbers>

namespace wflab::model {

double ActuatorParams::area() const { return std::numbers::pi * diameter * diameter / 4.0; }

double inflow_angle(const Grid& grid, std::span<const double> u, std::span<const double> v) {
  const int c = grid.field(1, 1);
  return std::atan(v[c] / u[c]);
}

RotorEvaluation evaluate_rotor(const Grid& grid, std::span<const double> u, std::span<const double> v,
                               const RotorCells& cells, double ct_prime, double yaw,
                               const ActuatorParams& params, std::span<double> thrust) {
  const double cos_yaw = std::cos(yaw);
  const double thrust_coef = params.force_scale * 0.5 * params.rho * ct_prime;
  double sum_ue3 = 0.0;
  double sum_ue2 = 0.0;
  double sum_u = 0.0;
  const int i = cells.column;
  for (int j = cells.j_lo; j <= cells.j_hi; ++j) {
    const double ub = u[grid.field(i, j)];
    const double vb = 0.5 * (v[grid.field(i, j)] + v[grid.field(i, j + 1)]);
    const double ue = cos_yaw * std::sqrt(ub * ub + vb * vb);
    sum_ue3 += ue * ue * ue;
    sum_ue2 += ue * ue;
    sum_u += ub;
    if (!thrust.empty()) thrust[j - cells.j_lo] = thrust_coef * ue * ue;
  }
  const double n = cells.count();
  RotorEvaluation out;
  out.power = params.power_scale * 0.5 * params.rho * params.area() * ct_prime * sum_ue3 / n;
  out.rotor_u = sum_u / n;
  out.thrust = thrust_coef * params.area() * sum_ue2 / n;
  return out;
}

}  // namespace wflab::model
