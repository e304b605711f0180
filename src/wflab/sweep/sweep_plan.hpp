#pragma once
/// @file Sweep files (docs/sweeps.md): a base case plus dimensions, resolved into a list of
/// ordinary runs (STYLE §12a). This layer sits above harness/ and knows nothing about processes
/// or MPI; apps/ schedules the scenarios.
///
///     name: speeds_small
///     base_case: ../single_turbine_small.yaml   # relative to the sweep file
///     spinup_s: 300                             # greedy spin-up, shared by equal plants
///     duration_s: 100                           # each scenario's run
///     fixed: {controller: sfo}                  # one value per key, for every scenario
///     dimensions:                               # the product, last key varying fastest
///       inflow.u_ms: [7, 8, 9]
///       noise.power_rel_sigma: [0, 0.01]
///     # or instead of dimensions: scenarios: [{inflow.u_ms: 8, controller: esc}, ...]
///
/// Keys of `fixed`, `dimensions` and `scenarios` entries: a case field by its YAML path
/// (`inflow.u_ms`, `domain.nx`, `turbine.force_scale`, `farm.grid.rows`, ...), `case` (a case
/// file replacing base_case), `controller` (a name, or {name, label, settings}), `settings.KEY`
/// (one controller setting), `scenario` (an inflow scenario NAME of cases/scenarios/, a file, or
/// none), `estimator`, `estimator_config` (its settings file), `duration_s` (this scenario's run length), `noise.power_rel_sigma`, `noise.seed`, `limits.yaw_rate_deg_s`,
/// `limits.ct_rate_per_step`, `mismatch.force_scale_rel`, `mismatch.power_scale_rel`,
/// `mismatch.lm_slope_rel`, `mismatch.u_ms_rel`, `mismatch.case`.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wflab/estimation/settings.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/model/inflow.hpp"

namespace wflab::sweep {

/// How the controller's own model differs from the plant (relative changes; 0 = none), or a
/// second case it is built from.
struct Mismatch {
  double force_scale_rel = 0.0;  ///< c_f,ctrl = c_f (1 + rel)
  double power_scale_rel = 0.0;  ///< c_p,ctrl = c_p (1 + rel)
  double lm_slope_rel = 0.0;     ///< lm_slope,ctrl = lm_slope (1 + rel)
  double u_ms_rel = 0.0;         ///< the inflow (u, v and every schedule point) the controller assumes, scaled by (1 + rel)
  std::optional<io::CaseConfig> controller_case;  ///< mismatch.case: the controller's model from this case
  std::string controller_case_file;
  [[nodiscard]] bool active() const {
    return force_scale_rel != 0 || power_scale_rel != 0 || lm_slope_rel != 0 || u_ms_rel != 0 || controller_case;
  }
  /// The controller's model for a plant with `plant` parameters.
  [[nodiscard]] model::ModelParams apply(const model::ModelParams& plant) const;
};

/// One scenario: one ordinary run, resolved and validated.
struct ScenarioSpec {
  std::size_t index = 0;
  std::string id;                 ///< folder name under the sweep's output: "s03_sfo_1a2b3c4d"
  nlohmann::json values;          ///< every key given for it (fixed and dimensions), as written
  io::CaseConfig plant;           ///< the plant's case (its constant inflow; a scenario's schedule comes at run time)
  std::string case_file;
  std::string controller;         ///< registry name
  std::string controller_label;   ///< name, or the label given
  std::map<std::string, std::string> settings;  ///< controller settings
  std::string estimator = "perfect";
  std::string estimator_config_file;  ///< estimator_config: its settings file ("" = the defaults)
  estimation::EstimatorSettings estimator_settings;  ///< resolved from both
  std::string inflow_scenario;    ///< "" = the case's inflow
  std::string inflow_scenario_file;
  model::InflowSchedule scenario_inflow;  ///< times from the start of the run
  harness::Perturbations perturb;
  Mismatch mismatch;
  long spinup_steps = 0;          ///< 0: start from uniform flow
  long steps = 0;
  std::string spinup_key;         ///< equal for scenarios that share a spin-up (same plant, same length)
  std::string fingerprint;        ///< of everything above that changes results (hex)
};

/// A resolved sweep file.
struct SweepPlan {
  std::string name;
  std::string description;
  std::string file;
  double spinup_s = 0.0;
  double duration_s = 0.0;
  std::vector<std::string> dimension_keys;  ///< the keys that vary, in file order
  std::vector<ScenarioSpec> scenarios;
  std::string fingerprint;  ///< of the resolved sweep: a folder holds one sweep only
  /// One representative scenario per spin-up key (the first that needs it), in scenario order.
  [[nodiscard]] std::vector<std::size_t> spinup_owners() const;
};

/// Every key a scenario may set outside the case fields, for messages.
[[nodiscard]] const std::vector<std::string>& scenario_keys();

/// Reads and resolves a sweep file: every scenario's case is parsed by the strict case reader,
/// every controller built once from its settings, every scenario file read. Nothing runs.
/// @throws ConfigError with every problem found (unknown keys with "did you mean", an empty
///   dimension, a value the case, the controller or the robustness rules refuse), each naming
///   the key path in the sweep file ("dimensions.inflow.u_ms[2]"), the value and what is allowed.
[[nodiscard]] SweepPlan load_sweep_file(const std::string& path);

}  // namespace wflab::sweep
