#pragma once
// The quasi-static optimum of `wflab bench --scenario` (apps/wflab/scenario_optimum.cpp, issue 25
// item 4): optim::track_optima for the power and for SFO's cost J along the scenario's wind,
// OUT/moving_optimum.json, each run's tracking of both, and their results.md section.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/optim/moving_optimum.hpp"

namespace wflab::cli {

struct ScenarioOptimum {
  std::vector<optim::MovingOptimum> optima;  ///< power, then sfo_cost
  nlohmann::json summary;                    ///< scenario_results.json's "quasi_static_optimum" (status ok | failed)
};

/// The problems of --optimum-every / --optimum-at for a scenario of `duration_s` (none when
/// --no-optimum), each naming the flag and the value.
[[nodiscard]] std::vector<ConfigIssue> check_scenario_optimum(const BenchOptions& o, double duration_s);

/// Computes the quasi-static optima (nullopt with --no-optimum) with `wflab optimize`'s steady
/// model and defaults and SFO's default cost weights, and writes OUT/moving_optimum.json. If a
/// waypoint has no steady state from any start, no optima and a summary {status: failed, error}
/// (naming its time and inflow): the runs go on without it.
[[nodiscard]] std::optional<ScenarioOptimum> run_scenario_optimum(const io::CaseConfig& config, const io::Scenario& sc,
                                                                  double duration_s, const BenchOptions& o,
                                                                  const std::filesystem::path& out);

/// A run's tracking of both optima ({"power": {...}, "sfo_cost": {...}}), from its timeseries;
/// null if the optimum failed.
[[nodiscard]] nlohmann::json tracking_json(const ScenarioOptimum& optimum, const io::TimeseriesRecorder& ts, double dt);

/// The scenario_results.md section of the runs' tracking ("" without an optimum).
[[nodiscard]] std::string render_tracking_markdown(const nlohmann::json& results);

}  // namespace wflab::cli
