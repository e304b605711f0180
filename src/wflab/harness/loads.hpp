#pragma once
/// @file Loads and actuator activity of a recorded run (issue 25): rainflow counting (ASTM
/// E1049-85 §5.4.4), damage-equivalent loads of the thrust and of the tower-base moment proxy, and
/// how far and how often the actuators moved. Analysis of a finished run, beside metrics.hpp: it
/// reads the run's timeseries, never the plant.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::io {
class TimeseriesRecorder;
}

namespace wflab::harness {

/// One counted cycle of a signal: range S = |peak − valley|, mean ½(peak + valley), and its count
/// (1 for a full cycle, 0.5 for a half cycle).
struct RainflowCycle {
  double range = 0.0;
  double mean = 0.0;
  double count = 0.0;
  friend bool operator==(const RainflowCycle&, const RainflowCycle&) = default;
};

/// The turning points of x: its first value, every value where the slope changes sign (a flat
/// stretch counts once), and its last value. Empty for an empty x; one point for a constant x.
[[nodiscard]] std::vector<double> turning_points(std::span<const double> x);

/// Rainflow counting of x by the three-point rule of ASTM E1049-85 §5.4.4, on its turning points,
/// with the signal's first point as the starting point S: with X the most recent range and Y the
/// one before it, while |X| >= |Y|, Y is one half cycle if it contains S (its first point is
/// dropped and S moves on) and one full cycle otherwise (both its points are dropped). The
/// ranges left at the end (the residue) are half cycles. Cycles in the order they were counted,
/// the residue's last.
[[nodiscard]] std::vector<RainflowCycle> rainflow_count(std::span<const double> x);

/// DEL = (Σ_j n_j S_j^m / N_eq)^(1/m), the amplitude of N_eq cycles of one range that does the
/// damage of the counted cycles under a Wöhler curve of exponent m (Miner's rule). 0 without cycles.
/// @throws ConfigError naming "loads.wohler_exponent" or "loads.equivalent_cycles" unless m and
///   n_eq are positive and finite.
[[nodiscard]] double damage_equivalent_load(std::span<const RainflowCycle> cycles, double m, double n_eq);

/// How the loads of a run are evaluated (the defaults are the tower's).
struct LoadsOptions {
  double wohler_exponent = 4.0;  ///< m: 4 for a steel tower; 10 for composite blades
  /// N_eq; 0 = the run's duration in seconds (an equivalent load at 1 Hz)
  double equivalent_cycles = 0.0;
  /// a step whose |Δγ| exceeds this [deg] moves the yaw drive (yaw_duty, yaw_reversals)
  double yaw_dead_band_deg = 0.01;
};

/// The names of LoadsOptions' fields in error messages (a CLI names its flags instead).
struct LoadsOptionKeys {
  std::string wohler_exponent = "loads.wohler_exponent";
  std::string equivalent_cycles = "loads.equivalent_cycles";
  std::string yaw_dead_band_deg = "loads.yaw_dead_band_deg";
};

/// @throws ConfigError with every bad field, each naming its key (`keys`), its value and what is
///   allowed: m > 0, N_eq >= 0 (0 = the run's duration), dead band >= 0 [deg], all finite.
void validate(const LoadsOptions& options, const LoadsOptionKeys& keys = {});

/// The loads and actuator activity of a run (summary.json "loads"): per turbine, and over the farm.
struct LoadsSummary {
  double wohler_exponent = 4.0;    ///< m used
  double equivalent_cycles = 0.0;  ///< N_eq used (resolved: the run's duration when the option is 0)
  double yaw_dead_band_deg = 0.0;
  struct PerTurbine {
    std::vector<double> del_thrust_n, del_moment_nm;  ///< DEL of F_i [N] and of M_i [N m]
    std::vector<double> yaw_travel_deg;  ///< Σ_k |γ_k − γ_{k−1}| from the initial yaw
    std::vector<long> yaw_reversals;     ///< changes of direction among the moves beyond the dead band
    std::vector<double> yaw_duty;        ///< share of steps with |Δγ| > dead band
    std::vector<double> ct_travel;       ///< Σ_k |C'_T,k − C'_T,k−1| from the initial C'_T
    std::vector<long> steps_at_ct_min, steps_at_ct_max, steps_at_yaw_min, steps_at_yaw_max;
  } turbines;
  /// Farm totals: sums over the turbines (DELs summed, not the DEL of the summed thrust: each
  /// tower fatigues on its own), yaw_duty the mean over the turbines.
  struct Farm {
    double del_thrust_n = 0, del_moment_nm = 0, yaw_travel_deg = 0, yaw_duty = 0, ct_travel = 0;
    long yaw_reversals = 0, steps_at_ct_min = 0, steps_at_ct_max = 0, steps_at_yaw_min = 0, steps_at_yaw_max = 0;
  } farm;
};

/// The loads of a run from its timeseries (columns F_i_N, M_i_Nm, CT_i, yaw_i_deg), `initial` the
/// commands applied before its first step (the Δ of the first step is taken from them), `bounds`
/// the run's input bounds (a step counts at a bound when the applied command equals it) and
/// `duration_s` the run's length (N_eq when options.equivalent_cycles is 0).
/// @pre the recorder has at least one row and the initial commands one entry per turbine.
/// @throws ConfigError from validate(options).
[[nodiscard]] LoadsSummary compute_loads(const io::TimeseriesRecorder& timeseries, const model::TurbineCommands& initial,
                                         const control::Bounds& bounds, double duration_s, const LoadsOptions& options);

}  // namespace wflab::harness
