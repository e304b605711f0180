#pragma once
// `wflab bench` results: the paper's headline numbers (controllers.md §6), their comparison with
// wflab's, and results.json rendered as Markdown (results.md).
#include <nlohmann/json.hpp>
#include <string>

namespace wflab::cli {

/// The paper's per-update time and cumulative update time to settle of one method
/// ([BENCH] §4.2; controllers.md §6). `settle_cumulative_s` < 0: not reported.
struct PaperTiming {
  const char* method;  ///< "SFO", "ESC", "AMPC-RTI"
  double update_s;     ///< mean computation time per update [s]
  double settle_cumulative_s;
};

/// The paper's timing of `method`, or nullptr if the paper reports none ("" or unknown).
[[nodiscard]] const PaperTiming* paper_timing(const std::string& method);

/// The comparison block of results.json: every headline number of controllers.md §6 next to
/// wflab's (with the ratio paper/wflab where both are numbers), and the paper's qualitative
/// claims (ordering of final power, real-time ratio) checked against the runs.
/// @param runs the "runs" array of results.json: objects with label, status, paper_method and
///        the metrics fields (update_s_mean, settling, gain_pct, R_max, max_abs_yaw_deg, ...)
[[nodiscard]] nlohmann::json compare_with_paper(const nlohmann::json& runs);

/// results.json as Markdown: header (case, machine, build, commit, wall time), the runs table
/// with the paper's figures and ratios in it, every settling band, the comparison with the paper
/// and the failed runs with their messages.
[[nodiscard]] std::string render_results_markdown(const nlohmann::json& results);

}  // namespace wflab::cli
