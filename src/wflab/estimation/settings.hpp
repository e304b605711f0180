#pragma once
/// @file Which estimator a run uses and everything it is configured with (io/ reads it from
/// `--estimator-config` YAML or a Python dict; harness/ builds the estimator from it).
#include <optional>
#include <string>
#include <vector>

#include "wflab/estimation/enkf.hpp"
#include "wflab/estimation/sensors.hpp"

namespace wflab::estimation {

/// Where the estimate starts (estimation.md §4).
enum class InitialEstimate {
  uniform,     ///< uniform flow at the initial inflow (the default: a real estimator does not know the flow)
  plant,       ///< the plant's start state (on the controller's grid)
  checkpoint,  ///< a checkpoint file of the controller's grid
};

/// What a model-based controller's model knows of the wind ahead (issue 23 item 3).
enum class WindPreview {
  perfect,      ///< the plant's inflow schedule (the paper's setting)
  persistence,  ///< the inflow of its estimate, held over the horizon
};

/// A run's estimator settings. Defaults: `perfect` (the plant's state, as in the paper).
struct EstimatorSettings {
  std::string name = "perfect";  ///< perfect | open_loop | enkf
  InitialEstimate initial_state = InitialEstimate::uniform;
  std::string initial_checkpoint;             ///< the file, for InitialEstimate::checkpoint
  std::optional<double> initial_inflow_u_ms;  ///< default: the plant's inflow speed at the start
  std::optional<double> initial_inflow_direction_deg;  ///< default: the plant's inflow direction at the start
  /// Default: perfect with the `perfect` estimator, persistence with any other.
  std::optional<WindPreview> wind_preview;
  /// The estimator's warm-up [s]: for the run's first warmup_s a model-based controller is not
  /// called and the run's initial inputs are held, while the estimate converges from its start (a
  /// farm does not hand its controller an estimator that has just been switched on). 0 = none.
  double warmup_s = 0.0;
  EnkfSettings enkf;
  MeasurementSettings measurements;

  [[nodiscard]] WindPreview preview() const {
    return wind_preview.value_or(name == "perfect" ? WindPreview::perfect : WindPreview::persistence);
  }
};

/// "perfect", "open_loop", "enkf".
[[nodiscard]] const std::vector<std::string>& estimator_names();
/// "perfect", "persistence".
[[nodiscard]] const std::vector<std::string>& wind_preview_names();
[[nodiscard]] std::string to_string(WindPreview p);

}  // namespace wflab::estimation
