#pragma once
/// @file The typed row of a bench's results.json ("runs", docs/outputs.md; schema
/// docs/schemas/bench-results.schema.json): one run of `wflab bench`'s plan, complete (its numbers
/// from its RunSummary) or failed (its error). The bench writes it, the report and the plots read it.
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "wflab/harness/metrics.hpp"
#include "wflab/harness/run_summary.hpp"

namespace wflab::harness {

/// The schema version of results.json ("schema_version" at its top level); raise it with the
/// "const" in docs/schemas/bench-results.schema.json when a key is renamed, removed or changes meaning.
inline constexpr int kBenchResultsVersion = 1;

/// A complete run (status "ok"): the numbers of its summary.json the tables use.
struct BenchComplete {
  long steps = 0, threads = 1;
  std::string estimator;
  double plant_step_s_median = 0;
  std::vector<long> steps_at_bound_ct, steps_at_bound_yaw;
  long violations_ct = 0, violations_yaw = 0;
  double max_abs_yaw_deg = 0, p_last_step_w = 0;
  std::optional<RunMetrics> metrics;  ///< none (the keys null) for a run without the greedy comparison
  long final_window_steps = 0;
  std::optional<LoadsSummary> loads;  ///< "loads" of its summary (null in a row written before them)
  /// its greedy baseline's farm DELs (summary metrics.greedy_del_*; NaN without the comparison)
  double greedy_del_thrust_n = std::numeric_limits<double>::quiet_NaN();
  double greedy_del_moment_nm = std::numeric_limits<double>::quiet_NaN();
};
/// A failed run (status "failed").
struct BenchFailure {
  std::string error_kind;             ///< "numerical" (the run failed) or "io" (its output could not be written or read back)
  std::string error;                  ///< the message
  std::optional<double> failed_at_s;  ///< numerical: simulated time of the failure since the run's start [s]
  std::vector<std::string> files_left;  ///< what is in its folder
  nlohmann::json before_failure;  ///< numerical: the update times of the steps it kept (null if none)
  /// numerical: the bench's plan expects it (a sensitivity row that diverges by design, documented
  /// in docs/reproducing-the-paper.md): a result, not a fault; `wflab bench` exits 0 for it.
  bool expected = false;
};

/// One row of results.json.
struct BenchRecord {
  std::string label;       ///< also the run's folder (dir)
  std::string controller;  ///< registry name
  std::string changes;     ///< what differs from the paper's setup
  std::vector<std::string> overrides;       ///< controller settings key=value
  std::optional<std::string> paper_method;  ///< the paper's method it reproduces (none: a sensitivity run)
  double duration_s = 0;
  std::string dir;
  double wall_s = 0;
  using Complete = BenchComplete;
  using Failed = BenchFailure;
  std::variant<Complete, Failed> outcome;
  nlohmann::json study;  ///< the AMPC study's numbers of a study run, else null
  /// Keys the bench adds after all runs (achievable_gain_pct, final_commands: bench_optimum.cpp).
  nlohmann::json after_runs = nlohmann::json::object();

  /// The record of a complete run from its summary.
  static BenchRecord complete(std::string label, std::string controller, std::string changes,
                              std::vector<std::string> overrides, std::optional<std::string> paper_method,
                              double duration_s, std::string dir, double wall_s, const RunSummary& summary);
  [[nodiscard]] bool ok() const { return std::holds_alternative<Complete>(outcome); }
};

/// The results.json row: the keys of docs/outputs.md (a complete run's metric keys are at its top level).
[[nodiscard]] nlohmann::json to_json(const BenchRecord& r);

/// The record of a results.json row; `source` and `path` name it in errors.
/// @throws ConfigError naming source, the key path and the value if a key is missing or of the wrong type.
[[nodiscard]] BenchRecord bench_record_from_json(const nlohmann::json& row, const std::string& source,
                                                 const std::string& path);

/// The records of a results.json document.
/// @throws ConfigError naming source if schema_version is missing or not kBenchResultsVersion
///   ("written by another wflab; rerun the bench") or a row is not a record.
[[nodiscard]] std::vector<BenchRecord> bench_records_from_results(const nlohmann::json& results, const std::string& source);

}  // namespace wflab::harness
