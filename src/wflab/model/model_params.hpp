#pragma once
/// @file Parameters of the WFSim flow model (spec/wfsim-model.md §6). Plain values, SI units,
/// fixed after construction of a WindFarmModel. Defaults are the paper's benchmark case. How each
/// step is solved is solver::SolverOptions (solver/solver_options.hpp).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/model/inflow.hpp"

namespace wflab::model {

/// Rotor centre of one turbine [m], in domain coordinates (x streamwise from the inflow), and
/// its own rotor values where they differ from the case's (an extension: WFSim has one D, c_f
/// and c_p per case). Unset = ModelParams::rotor_diameter, force_scale, power_scale.
struct TurbinePosition {
  TurbinePosition() = default;
  TurbinePosition(double x_m, double y_m) : x(x_m), y(y_m) {}
  double x = 0.0;
  double y = 0.0;
  std::optional<double> diameter;     ///< D [m] of this rotor
  std::optional<double> force_scale;  ///< c_f of this rotor
  std::optional<double> power_scale;  ///< c_p of this rotor
  std::optional<double> hub_height;   ///< hub height [m] of this turbine (loads only, not the flow)
  friend bool operator==(const TurbinePosition&, const TurbinePosition&) = default;
};

/// Everything that defines the flow model of one case.
struct ModelParams {
  // Domain and mesh (spec §1.1). nx, ny are numbers of grid lines.
  double length_x = 2518.8;  ///< Lx [m]
  double length_y = 1558.4;  ///< Ly [m]
  int nx = 50;               ///< Nx, grid lines in x
  int ny = 25;               ///< Ny, grid lines in y

  double dt = 1.0;            ///< sampling time h [s]; the discretisation uses tau = h/2 (spec §2.4)
  bool start_uniform = true;  ///< false: first step is a steady solve (tau = inf, Picard, spec §5.2)

  double rho = 1.2;     ///< air density [kg/m^3]
  double u_inf = 8.0;   ///< inflow u [m/s]
  double v_inf = 0.0;   ///< inflow v [m/s]
  double p_init = 0.0;  ///< initial pressure [Pa]
  /// Time-varying inflow (spec §10); empty = the constant (u_inf, v_inf). With a schedule, step k
  /// uses its value at the start of the step, and a run from uniform flow starts at its t = 0 value.
  InflowSchedule inflow_schedule;
  /// The inflow a state carries may come from any direction (a model stepped on an estimate
  /// whose inflow is estimated, wind_preview: persistence): the linearisation's patterns then
  /// cover the mixing length of every direction, as for a schedule that turns. Not physics: not
  /// in the case file or the fingerprint.
  bool any_inflow_direction = false;

  double rotor_diameter = 126.4;  ///< D [m] of every turbine that does not set its own
  double force_scale = 1.9;       ///< c_f, thrust scaling (spec §4.2)
  double power_scale = 0.99;      ///< c_p, power scaling (spec §4.3)
  /// Hub height [m] of every turbine that does not set its own (NREL 5 MW: 90 m). Not part of the
  /// 2-D flow model: it turns the thrust into the tower-base moment proxy (TurbineOutputs::tower_moment).
  double hub_height = 90.0;

  double lm_slope = 0.05;  ///< mixing-length ramp slope [-] (spec §3)
  double d_lower = 140.0;  ///< start of the mixing-length ramp behind a rotor [m]
  double d_upper = 1000.0; ///< end of the ramp [m]

  std::vector<TurbinePosition> turbines;  ///< rotor centres, in the order of all per-turbine data

  /// Turbine t's D, c_f, c_p (its own, or the case's).
  [[nodiscard]] double diameter_of(std::size_t t) const { return turbines[t].diameter.value_or(rotor_diameter); }
  [[nodiscard]] double force_scale_of(std::size_t t) const { return turbines[t].force_scale.value_or(force_scale); }
  [[nodiscard]] double power_scale_of(std::size_t t) const { return turbines[t].power_scale.value_or(power_scale); }
  [[nodiscard]] double hub_height_of(std::size_t t) const { return turbines[t].hub_height.value_or(hub_height); }
  /// The largest rotor diameter of the farm (rotor_diameter without turbines).
  [[nodiscard]] double max_diameter() const {
    double d = turbines.empty() ? rotor_diameter : 0.0;
    for (std::size_t t = 0; t < turbines.size(); ++t) d = diameter_of(t) > d ? diameter_of(t) : d;
    return d;
  }

  /// Exact, member-wise (a config read back from its own YAML must compare equal).
  friend bool operator==(const ModelParams&, const ModelParams&) = default;
};

}  // namespace wflab::model
