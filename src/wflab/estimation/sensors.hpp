#pragma once
/// @file What a farm measures (estimation.md §1): turbine powers, nacelle anemometers (the
/// rotor-mean u) and point probes of u or v (a met mast, a LiDAR), each with a noise level and a
/// sample period. The same measurement model h(X, q) serves the plant (the harness's measurements,
/// plus noise) and every member of an estimator (its predicted measurements).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::model {
class WindFarmModel;
}

namespace wflab::estimation {

/// A point probe of one velocity component (settings; positions in domain metres).
struct ProbeSettings {
  double x_m = 0.0;
  double y_m = 0.0;
  char component = 'u';     ///< 'u' or 'v'
  double sigma_ms = 0.1;    ///< noise standard deviation [m/s] (estimation.md §1: flow probes 0.1 m/s)
  double period_s = 0.0;    ///< sample period [s]; 0 = every step
  friend bool operator==(const ProbeSettings&, const ProbeSettings&) = default;
};

/// The `measurements:` section. Defaults: power of every turbine with WFObs's power sensor
/// (σ = 2·10⁴ W, i.e. R = 1e8 W², sensorSet_power_only / filterSet_WES2018), no anemometers,
/// no probes.
struct MeasurementSettings {
  bool power = true;
  double power_sigma_w = 2.0e4;
  double power_period_s = 0.0;
  bool rotor_u = false;           ///< the rotor-mean u of every turbine (nacelle anemometer)
  double rotor_u_sigma_ms = 0.1;
  double rotor_u_period_s = 0.0;
  std::vector<ProbeSettings> probes;
  std::uint64_t seed = 1;         ///< of the measurement noise (the plant's sensors)
  friend bool operator==(const MeasurementSettings&, const MeasurementSettings&) = default;
};

enum class SensorKind { power, rotor_u, probe_u, probe_v };

/// One sensor: what it measures, where (for localisation) and how well.
struct Sensor {
  SensorKind kind = SensorKind::power;
  int turbine = -1;          ///< 0-based turbine of a power or rotor_u sensor
  double x_m = 0.0;          ///< position: a turbine's rotor centre or the probe's point
  double y_m = 0.0;
  double sigma = 0.0;        ///< noise standard deviation [W or m/s]
  long every_steps = 1;      ///< sampled at the steps k with k % every_steps == 0
  std::string name;          ///< timeseries column stem: "P_3", "U_3", "probe_1_u"
  std::string unit;          ///< "W" or "ms"
};

/// The sensors of `settings` on the farm of `model`, in order: powers (turbine order), rotor
/// velocities, probes. @pre the settings were validated by io/ (probes inside the domain,
/// sigma >= 0, periods a whole number of steps).
[[nodiscard]] std::vector<Sensor> make_sensors(const MeasurementSettings& settings, const model::WindFarmModel& model);

/// The noise-free values h(X, q) of every sensor on `state` (of `model`) with `commands` applied:
/// the powers and rotor-mean u of model.outputs(), probes by bilinear interpolation on the
/// staggered grid (u[i][J] at (X'_i, Y_J), v[I][j] at (X_I, Y'_j), as WFObs's interpolants).
void predict(const std::vector<Sensor>& sensors, const model::WindFarmModel& model, const model::FlowState& state,
             const model::TurbineCommands& commands, Eigen::Ref<Eigen::VectorXd> out);

/// Where a velocity unknown of x sits (the same placement as the probes'), for localisation:
/// rows 0..nu-1 the u unknowns, then the v unknowns (the p unknowns are not located).
void velocity_unknown_positions(const model::WindFarmModel& model, Eigen::VectorXd& x_m, Eigen::VectorXd& y_m);

/// y_k: one value per sensor and whether it is there at this step (absent: a sample period, a
/// drop-out). An absent value is never used; its entry of `value` is unspecified.
struct Observation {
  Eigen::VectorXd value;
  std::vector<char> present;
  [[nodiscard]] std::size_t count_present() const {
    std::size_t c = 0;
    for (char p : present) c += p != 0;
    return c;
  }
};

}  // namespace wflab::estimation
