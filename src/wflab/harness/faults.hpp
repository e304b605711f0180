#pragma once
/// @file The faults of a run applied between plant, sensors and controller (issue 23 item 5;
/// estimation/faults.hpp says what each is). A trip replaces the turbine's C'_T by 0 in the
/// inputs the plant gets (and the estimator is told: a farm's SCADA knows a turbine is down); a
/// drop-out makes the sensor's value absent for the estimator, and the controller is told the
/// turbine's last power it received before the drop-out; a stuck sensor keeps reporting the
/// value it read when the fault began, to the estimator and to the controller alike, and nobody
/// is told it is stuck. No fault ever hands the plant or a controller a NaN.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "wflab/estimation/faults.hpp"
#include "wflab/estimation/sensors.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::harness {

class FaultInjector {
 public:
  FaultInjector() = default;
  /// @param start_time_s the run's start (fault times count from it); @param dt_s the time step.
  /// @pre the faults were checked by io/ (turbines and probes exist, from_s < to_s).
  FaultInjector(std::vector<estimation::Fault> faults, double start_time_s, double dt_s, std::size_t n_turbines);

  [[nodiscard]] bool empty() const noexcept { return faults_.empty(); }

  /// Which faults are active in the step that starts at `t_s`: from_s <= t_s - start < to_s
  /// (each bound to within 1e-6 of a step). Call once per step, before the calls below.
  void begin_step(double t_s);
  /// The number of faults active in the current step.
  [[nodiscard]] int active_count() const noexcept { return active_count_; }

  /// The inputs the plant gets: C'_T 0 for a tripped turbine (yaw held as commanded).
  void apply_trips(model::TurbineCommands& q) const;
  /// The turbine powers a controller is told, from the `measured` ones of the current step:
  /// a power drop-out holds the value told before it began, a stuck power sensor the value it
  /// read at its onset. @post told.size() == measured.size().
  void filter_powers(std::span<const double> measured, std::vector<double>& told);
  /// The estimator's sensors in the current step: a drop-out makes them absent, a stuck sensor
  /// reports the value of its onset. `sensors` are those of estimation::make_sensors (turbines
  /// 0-based, probes in their list's order).
  void filter(const std::vector<estimation::Sensor>& sensors, estimation::Observation& y);

  /// For the summary: one entry per fault, as configured, with the plant times it covered
  /// (t_from_s, t_to_s), its active steps and (drop-outs) the measurements it withheld.
  [[nodiscard]] nlohmann::json describe() const;

 private:
  struct State {
    bool active = false;
    long steps = 0;
    double first_t_s = -1.0, last_t_s = -1.0;  ///< start times of its first and last active steps
    long withheld = 0;  ///< drop-out: measurements made absent
    std::vector<double> held_sensor;  ///< stuck: each sensor's value at the onset (NaN: not yet read)
    std::vector<double> held_power;   ///< stuck: each turbine's told power at the onset
  };
  [[nodiscard]] bool hits(const estimation::Fault& f, const estimation::Sensor& s, int probe) const;

  std::vector<estimation::Fault> faults_;
  std::vector<State> state_;
  double start_time_s_ = 0.0, dt_s_ = 1.0;
  std::vector<double> last_told_;
  int active_count_ = 0;
  bool onset_ = false;  ///< a stuck fault began in this step
};

}  // namespace wflab::harness
