#pragma once
/// @file Faults of a run (issue 23 item 5): what goes wrong in a real farm while it is controlled.
/// A sensor drop-out (a turbine's sensors, or a probe, report nothing for an interval), a stuck
/// sensor (it keeps reporting the value it had when the fault began) and a turbine trip (the
/// plant holds the turbine's C'_T at 0 for an interval, whatever the controller asks). The
/// harness applies them (harness/faults.hpp); io/ reads them from a scenario file's or a
/// `--faults` file's `faults:` list. Times count from the start of the run, as a scenario's.
#include <string>
#include <vector>

namespace wflab::estimation {

enum class FaultKind { dropout, stuck, trip };

/// Which of a turbine's sensors a drop-out or a stuck fault hits.
enum class FaultSensors { all, power, rotor_u };

struct Fault {
  FaultKind kind = FaultKind::dropout;
  int turbine = 0;  ///< 1-based turbine (0: the fault is on a probe)
  int probe = 0;    ///< 1-based probe of the measurements' list (0: the fault is on a turbine)
  FaultSensors sensors = FaultSensors::all;  ///< a turbine's drop-out or stuck fault: which sensors
  double from_s = 0.0;  ///< active while from_s <= t - t_start < to_s
  double to_s = 0.0;
  friend bool operator==(const Fault&, const Fault&) = default;
};

/// "dropout", "stuck", "trip".
[[nodiscard]] const char* to_string(FaultKind k);
/// "all", "power", "rotor_u".
[[nodiscard]] const char* to_string(FaultSensors s);

}  // namespace wflab::estimation
