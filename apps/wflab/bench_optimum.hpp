#pragma once
// The bench's comparison with the model's steady optimum (apps/wflab/bench_optimum.cpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace wflab::cli {

/// Runs `wflab optimize` for the power and for SFO's cost J into OUT/optimum_power/ and
/// OUT/optimum_sfo_cost/ (starts: greedy, the final inputs of the bench's SFO runs, two seeded
/// random points) and adds to every completed run "achievable_gain_pct" {power, sfo_cost} and its
/// "final_commands". Returns results["optimum"]. A failed optimisation is recorded, not thrown.
[[nodiscard]] nlohmann::json run_bench_optimum(const std::string& case_file, const std::filesystem::path& out,
                                               nlohmann::json& runs, bool quiet);

/// The results.md section of results["optimum"] ("" without one).
[[nodiscard]] std::string render_optimum_markdown(const nlohmann::json& results);

}  // namespace wflab::cli
