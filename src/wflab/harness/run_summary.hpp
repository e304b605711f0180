#pragma once
/// @file The typed record of one complete run: the document of a run folder's summary.json
/// (docs/outputs.md, schema docs/schemas/run-summary.schema.json). run_case() fills it, `wflab run`,
/// `wflab bench`, the sweeps and Python read it back through from_json(), so every reader sees the
/// same keys and types, and a file of another schema version is refused by name.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wflab/harness/loads.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/io/json_reader.hpp"

namespace wflab::harness {

/// The schema version written into every summary.json ("schema_version"). Raise it when a key
/// is renamed, removed or changes meaning (adding a key does not need it), together with the
/// "const" of schema_version in docs/schemas/run-summary.schema.json.
inline constexpr int kRunSummaryVersion = 1;

struct RunSummary {
  int schema_version = kRunSummaryVersion;
  struct Build {  ///< "wflab": the build that made the run
    std::string version, git_commit, build_type, compiler;
  } wflab;
  struct Machine {  ///< "machine"
    std::string cpu;
    long logical_cores = 0;
  } machine;
  std::string case_file;                         ///< "" for a case built in memory
  nlohmann::json case_doc = nlohmann::json::object();  ///< "case": io::case_to_json (reads back as a case file)
  struct Run {  ///< "run"
    double start_time_s = 0, end_time_s = 0;
    long steps = 0;
    double duration_s = 0;  ///< steps · dt [s]
    /// Where the run came from, as the caller says (load_state, save_state, scenario, sweep, ...):
    /// written as further keys of "run"; a key of its own above wins.
    nlohmann::json provenance = nlohmann::json::object();
  } run;
  struct Bounds {  ///< "controller.bounds", in the file's units
    double ct_min = 0, ct_max = 0, yaw_min_deg = 0, yaw_max_deg = 0;
  };
  struct Controller {  ///< "controller"
    std::string name;
    nlohmann::json config = nlohmann::json::object();  ///< the resolved configuration (every field)
    std::string estimator;
    long threads = 1;
    Bounds bounds;
    /// overrides, config_file, settings, from: further keys of "controller", as for run.provenance.
    nlohmann::json provenance = nlohmann::json::object();
  } controller;
  struct ControllerModel {  ///< "robustness.controller_model" when it is not the plant's
    double force_scale = 1, power_scale = 1, lm_slope = 0, u_inf_ms = 0, v_inf_ms = 0;
    long nx = 0, ny = 0;
    bool estimate_resampled = false, equal_to_plant = false;
  };
  struct Robustness {  ///< "robustness": the perturbations between controller and plant
    double power_noise_rel_sigma = 0;
    std::uint64_t noise_seed = 1;
    double yaw_rate_deg_s = 0, ct_rate_per_step = 0;
    std::optional<ControllerModel> controller_model;  ///< none: "plant" (the controller's model is the plant's)
  } robustness;
  std::string solver_backend;
  struct Timing {  ///< "timing" [s]
    double wall_s = 0, median_step_s = 0, mean_step_s = 0, max_step_s = 0, update_s_median = 0;
  } timing;
  struct BoundsRecord {  ///< "bounds": what the harness had to clip
    long violations_ct = 0, violations_yaw = 0;
    std::vector<long> steps_at_bound_ct, steps_at_bound_yaw;  ///< per turbine
    double max_abs_yaw_deg = 0;
  } bounds;
  struct Final {  ///< "final": the last step
    double t_s = 0, p_total_w = 0;
    std::vector<double> p_w, u_ms, ct_prime, yaw_deg;  ///< per turbine; commands in "final.commands"
  } final_step;
  struct Metrics {  ///< "metrics" (closed loop against greedy, controllers.md §5)
    RunMetrics against_greedy;  ///< its keys at the top level of "metrics"
    double energy_mwh = 0, greedy_energy_mwh = 0, energy_gain_pct = 0;
    long final_window_steps = 0, settle_average_steps = 0;
    /// The greedy baseline's farm DELs (loads.farm of its run; NaN in a summary written before them)
    double greedy_del_thrust_n = std::numeric_limits<double>::quiet_NaN();
    double greedy_del_moment_nm = std::numeric_limits<double>::quiet_NaN();
  };
  std::optional<Metrics> metrics;  ///< none for an open-loop run or without the greedy comparison
  struct Estimation {  ///< "estimation": a run whose controller saw an estimate (not `perfect`)
    std::string name;                 ///< open_loop | enkf
    std::string wind_preview;         ///< what the controller's model knew of the wind (also controller.wind_preview)
    nlohmann::json settings = nlohmann::json::object();  ///< the estimator's resolved settings
    nlohmann::json sensors = nlohmann::json::array();    ///< the sensors: name, sigma, every_steps
    /// RMSE of û, v̂ over the controller's grid against the plant [m/s]: means over the run and
    /// over its last quarter.
    double rmse_u_ms_mean = 0, rmse_v_ms_mean = 0, rmse_u_ms_last_quarter = 0, rmse_v_ms_last_quarter = 0;
    double inflow_u_ms_final = 0, inflow_v_ms_final = 0;  ///< the estimated inflow after the last step
    double estimator_s_median = 0;    ///< wall time of a step's assimilation (also timing.estimator_s_median)
  };
  std::optional<Estimation> estimation;  ///< none with the `perfect` estimator
  /// "faults": what each configured fault did and when (FaultInjector::describe()); none without faults
  std::optional<nlohmann::json> faults;
  /// "loads": DELs and actuator activity (harness/loads.hpp); none in a summary written before them
  std::optional<LoadsSummary> loads;
};

/// The "loads" object of summary.json (and of a bench record).
[[nodiscard]] nlohmann::json to_json(const LoadsSummary& loads);
/// The inverse of to_json(LoadsSummary).
/// @throws ConfigError naming the key path if a key is missing or of the wrong type.
[[nodiscard]] LoadsSummary loads_from(const io::JsonReader& r);

/// The keys of RunMetrics in summary.json's "metrics" and a bench record (non-finite values: null).
[[nodiscard]] nlohmann::json to_json(const RunMetrics& metrics);

/// RunMetrics from the object `r` (the inverse of to_json(RunMetrics); settle_s and
/// cumulative_update_s_to_settle, copies of the first band's, are not read).
/// @throws ConfigError naming the key path if a key is missing or of the wrong type.
[[nodiscard]] RunMetrics run_metrics_from(const io::JsonReader& r);

/// The summary.json document (non-finite numbers become null, as everywhere in wflab's JSON).
[[nodiscard]] nlohmann::json to_json(const RunSummary& s);

/// The summary of a summary.json document; `source` (the file) names it in errors.
/// @throws ConfigError naming source, the key path and the value if the document is not a run
///   summary of version kRunSummaryVersion: no or another schema_version ("written by an older or
///   newer wflab; rerun the run"), a missing key or a value of the wrong type. A null number reads
///   as NaN.
[[nodiscard]] RunSummary run_summary_from_json(const nlohmann::json& doc, const std::string& source);

/// summary.json of a run folder (`path` a folder or the file), read and checked as above.
/// @throws ConfigError naming the file if it is missing, unreadable, not valid JSON or not a run
///   summary of this version (as run_summary_from_json).
[[nodiscard]] RunSummary read_run_summary(const std::filesystem::path& path);

/// Writes to_json(summary) to `path` atomically.
/// @throws IoError if it cannot be written.
void write_run_summary(const std::filesystem::path& path, const RunSummary& summary);

}  // namespace wflab::harness
