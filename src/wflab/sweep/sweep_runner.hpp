#pragma once
/// @file Running one task of a sweep and merging the rows (STYLE §12a): a spin-up or a scenario,
/// each through harness::run_case, each in its own folder under the sweep's output folder:
///
///     OUT/sweep.json              the resolved sweep and its fingerprint (a folder holds one sweep)
///     OUT/spinups/<key>/          greedy spin-up run folder + state.ckp, shared by equal plants
///     OUT/<scenario id>/          an ordinary run folder + row.json (written last: the mark of a
///                                 complete scenario)
///     OUT/results.{csv,json,md}   one row per scenario, in scenario order
///
/// Every function here is independent of which process calls it and in which order, so results
/// do not depend on the number of workers. No MPI, no processes: apps/ schedules.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wflab/core/atomic_file.hpp"
#include "wflab/sweep/sweep_plan.hpp"

namespace wflab::sweep {

/// The schema version of results.json and of every row.json ("schema_version"); raise it with the
/// "const"s in docs/schemas/sweep-results.schema.json when a key is renamed, removed or changes
/// meaning. A rerun runs a scenario again whose row.json has another version.
inline constexpr int kSweepResultsVersion = 2;  // 2: final_P_W renamed P_last_step_W

/// Creates OUT and writes OUT/sweep.json, or checks that an existing one is this sweep's.
/// @throws ConfigError (key "--out") if OUT holds another sweep (different fingerprint).
/// @throws IoError if OUT cannot be created or written.
void prepare_output(const SweepPlan& plan, const std::filesystem::path& out);

/// The spin-up folder of scenario `s` (OUT/spinups/<key>).
[[nodiscard]] std::filesystem::path spinup_dir(const ScenarioSpec& s, const std::filesystem::path& out);

/// True if the spin-up checkpoint of `s` exists, loads for its plant and was made by this build
/// (its summary.json's wflab.git_commit).
[[nodiscard]] bool spinup_ready(const ScenarioSpec& s, const std::filesystem::path& out);

/// Runs the greedy spin-up of `s` from uniform flow and saves its checkpoint.
/// @throws NumericalError if it fails (the scenarios that need it then become failed rows).
void run_spinup(const ScenarioSpec& s, const std::filesystem::path& out);

/// The row of a complete scenario folder (row.json of this very scenario, of this schema version
/// and made by this build: its git_commit), or none if the folder is missing, incomplete, of
/// another scenario, of another version or of another build (then it is to be run again).
[[nodiscard]] std::optional<nlohmann::json> completed_row(const ScenarioSpec& s, const std::filesystem::path& out);

/// The git_commit of the build that wrote the row.json of scenario `s` ("unknown" for a row
/// without one), or none if there is no row of this scenario.
[[nodiscard]] std::optional<std::string> row_build(const ScenarioSpec& s, const std::filesystem::path& out);

/// Runs scenario `s` into OUT/<id>/ (a leftover folder is removed first) from its spin-up's
/// checkpoint and returns its row, also written to OUT/<id>/row.json. A numerical failure or a
/// value the controller refuses at reset is a row with status "failed" and the error.
/// @throws IoError if the results cannot be written.
[[nodiscard]] nlohmann::json run_scenario(const SweepPlan& plan, const ScenarioSpec& s, const std::filesystem::path& out);

/// The failed row of scenario `s` that could not run (its spin-up failed, or its worker was lost):
/// not written to its folder, so a rerun runs it again; wall_s is 0.
[[nodiscard]] nlohmann::json failed_row(const ScenarioSpec& s, const std::string& error);

/// Columns of results.csv whose values are wall-clock timings (they differ between runs).
[[nodiscard]] const std::vector<std::string>& timing_columns();

/// Writes OUT/results.csv, results.json and results.md from one row per scenario (in plan order),
/// each atomically with `durability` (process_kill for the rewrites while the sweep runs).
/// @pre rows.size() == plan.scenarios.size()
void write_results(const SweepPlan& plan, const std::vector<nlohmann::json>& rows, const std::filesystem::path& out,
                   Durability durability = Durability::power_loss);

}  // namespace wflab::sweep
