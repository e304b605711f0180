#include "wflab/estimation/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "wflab/core/assert.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::estimation {

namespace {
long steps_of(double period_s, double dt) {
  return period_s > 0.0 ? std::max(1L, std::lround(period_s / dt)) : 1L;
}

// Bilinear interpolation of a field f[i][j] (1-based, Nx x Ny) whose entry (i, j) sits at
// (x0 + (i-1) dx, y0 + (j-1) dy), at (x, y); clamped onto the field's extent.
double bilinear(const model::Grid& g, const std::vector<double>& f, double x0, double y0, double x, double y) {
  const double a = std::clamp((x - x0) / g.dx(), 0.0, static_cast<double>(g.nx() - 1));
  const double b = std::clamp((y - y0) / g.dy(), 0.0, static_cast<double>(g.ny() - 1));
  const int i0 = std::min(static_cast<int>(a), g.nx() - 2), j0 = std::min(static_cast<int>(b), g.ny() - 2);
  const double s = a - i0, t = b - j0;
  auto at = [&](int i, int j) { return f[static_cast<std::size_t>(g.field(i + 1, j + 1))]; };
  return (1 - s) * (1 - t) * at(i0, j0) + s * (1 - t) * at(i0 + 1, j0) + (1 - s) * t * at(i0, j0 + 1) +
         s * t * at(i0 + 1, j0 + 1);
}
}  // namespace

std::vector<Sensor> make_sensors(const MeasurementSettings& s, const model::WindFarmModel& model) {
  const auto& p = model.params();
  const double dt = p.dt;
  std::vector<Sensor> out;
  const int nt = static_cast<int>(model.num_turbines());
  if (s.power)
    for (int t = 0; t < nt; ++t)
      out.push_back({SensorKind::power, t, p.turbines[static_cast<std::size_t>(t)].x, p.turbines[static_cast<std::size_t>(t)].y,
                     s.power_sigma_w, steps_of(s.power_period_s, dt), "P_" + std::to_string(t + 1), "W"});
  if (s.rotor_u)
    for (int t = 0; t < nt; ++t)
      out.push_back({SensorKind::rotor_u, t, p.turbines[static_cast<std::size_t>(t)].x, p.turbines[static_cast<std::size_t>(t)].y,
                     s.rotor_u_sigma_ms, steps_of(s.rotor_u_period_s, dt), "U_" + std::to_string(t + 1), "ms"});
  for (std::size_t i = 0; i < s.probes.size(); ++i) {
    const auto& pr = s.probes[i];
    out.push_back({pr.component == 'v' ? SensorKind::probe_v : SensorKind::probe_u, -1, pr.x_m, pr.y_m, pr.sigma_ms,
                   steps_of(pr.period_s, dt), "probe_" + std::to_string(i + 1) + "_" + std::string(1, pr.component), "ms"});
  }
  return out;
}

void predict(const std::vector<Sensor>& sensors, const model::WindFarmModel& model, const model::FlowState& state,
             const model::TurbineCommands& commands, Eigen::Ref<Eigen::VectorXd> out) {
  WFLAB_DEMAND(out.size() == static_cast<Eigen::Index>(sensors.size()));
  bool need_outputs = false;
  for (const auto& s : sensors) need_outputs = need_outputs || s.kind == SensorKind::power || s.kind == SensorKind::rotor_u;
  model::TurbineOutputs o;
  if (need_outputs) o = model.outputs(state, commands);
  const auto& g = model.grid();
  for (std::size_t r = 0; r < sensors.size(); ++r) {
    const Sensor& s = sensors[r];
    const auto e = static_cast<Eigen::Index>(r);
    switch (s.kind) {
      case SensorKind::power: out[e] = o.power[static_cast<std::size_t>(s.turbine)]; break;
      case SensorKind::rotor_u: out[e] = o.rotor_u[static_cast<std::size_t>(s.turbine)]; break;
      case SensorKind::probe_u: out[e] = bilinear(g, state.u, 0.5 * g.dx(), 0.0, s.x_m, s.y_m); break;
      case SensorKind::probe_v: out[e] = bilinear(g, state.v, 0.0, 0.5 * g.dy(), s.x_m, s.y_m); break;
    }
  }
}

void velocity_unknown_positions(const model::WindFarmModel& model, Eigen::VectorXd& x_m, Eigen::VectorXd& y_m) {
  const auto& g = model.grid();
  const int nvel = g.nu() + g.nv();
  x_m.resize(nvel);
  y_m.resize(nvel);
  for (int i = 3; i <= g.nx() - 1; ++i)
    for (int j = 2; j <= g.ny() - 1; ++j) {
      const int r = g.u_unknown(i, j);
      x_m[r] = g.x_mid(i), y_m[r] = g.y(j);
    }
  for (int i = 2; i <= g.nx() - 1; ++i)
    for (int j = 3; j <= g.ny() - 1; ++j) {
      const int r = g.v_unknown(i, j);
      x_m[r] = g.x(i), y_m[r] = g.y_mid(j);
    }
}

}  // namespace wflab::estimation
