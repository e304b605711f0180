#pragma once
// The AMPC design study of issue 24 (`wflab bench --only ampc_design`, `make bench-ampc-design`):
// the MPC choices the paper names and leaves out (terminal cost, model-based initial guess,
// horizons, iterations per update), each configuration 3000 s from the bench's greedy state, SFO
// beside them; its numbers, its table and the rule that picks the bench's ampc_rti_best row.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wflab/harness/bench_record.hpp"

namespace wflab::cli {

/// The group of the study: `wflab bench --only ampc_design`.
inline constexpr const char* kAmpcDesign = "ampc_design";
/// The study's SFO row (its energies and final power are the targets' reference).
inline constexpr const char* kAmpcDesignSfo = "ampc_design_sfo";
/// The study's author's-rule row (the paper's AMPC over the study's length).
inline constexpr const char* kAmpcDesignAuthor = "ampc_design_author";

/// A design run's numbers from its per-step CSV (timeseries.csv, or the steps a failed run kept):
/// the farm energy over the first 500, 1000 s and the whole run [J] and greedy's (the spin-up's
/// last power held) over the same spans, the smallest gain over greedy from 100 s on, the mean
/// power of the last 100 steps, the real-time ratio's maximum without the first update.
/// @throws IoError (read back) if the CSV has no P_total_W or update_s column.
[[nodiscard]] nlohmann::json ampc_design_metrics(const std::filesystem::path& csv, double p_greedy_w, double dt);

/// Which of the targets a design run meets, against the study's SFO row (null where a
/// number is missing): never below greedy after 100 s; more energy than SFO over the first 1000 s;
/// final power (last 100 s) within 2 % of SFO's final or above; R_max < 1.
[[nodiscard]] nlohmann::json ampc_design_targets(const harness::BenchRecord& run, const harness::BenchRecord* sfo);

/// The label the rule of docs/reproducing-the-paper.md ("AMPC design study: the rule") picks among
/// the study's complete AMPC runs: most targets met, then most energy over the run; "" if none.
[[nodiscard]] std::string ampc_design_pick(const std::vector<harness::BenchRecord>& runs);

/// The study's section of results.md ("" without design runs).
[[nodiscard]] std::string render_ampc_design_markdown(const std::vector<harness::BenchRecord>& runs);

}  // namespace wflab::cli
