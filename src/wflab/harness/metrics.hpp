#pragma once
/// @file The benchmark's metrics (controllers.md §5) from a run's per-step record.
#include <nlohmann/json.hpp>
#include <vector>

namespace wflab::harness {

/// Median of v (0 for an empty v; the mean of the two middle values for an even count).
[[nodiscard]] double median(std::vector<double> v);

struct MetricsOptions {
  double dt_s = 1.0;
  long final_window_steps = 100;  ///< W: P̄_final = mean of P over the last W steps (ESC: 12 566)
  long settle_average_steps = 1;  ///< P̃ = moving average over this many steps (ESC: 1047)
  std::vector<long> extra_final_windows;  ///< also report the gain over these windows (ESC: 1047)
};

/// Settling by one band definition.
struct Settling {
  std::string band;                 ///< "2%", "5%", "1%" of the gained power, or "0.5% of P_final"
  long k_s = 0;                     ///< first step from which P̃ stays in the band (1-based; 0 = from the start);
                                    ///< the run's length K when not settled
  double settle_s = 0.0;            ///< k_s · dt; NaN (null in JSON, "not settled" in tables) when not settled
  double cumulative_update_s = 0.0; ///< Σ_{j ≤ k_s} update time; NaN when not settled
  bool settled = false;             ///< false if the last step is outside the band
};

struct RunMetrics {
  double p_final_w = 0, p_greedy_w = 0;
  double gain_pct = 0;            ///< 100 (P̄_final − P̄_greedy) / P̄_greedy over W
  double gain_last_step_pct = 0;  ///< the same with the last step's values
  std::vector<std::pair<long, double>> gain_other_windows_pct;
  double update_s_median = 0, update_s_mean = 0, update_s_max = 0;
  std::vector<Settling> settling;  ///< the 2 % band first
  double r_max = 0, r_final = 0;   ///< real-time ratio R_k = Σ_{j≤k} t_j / (k dt)
  [[nodiscard]] nlohmann::json to_json() const;
};

/// @pre p_total and greedy_p_total have the same length K >= 1 (greedy: the continuation with
/// greedy inputs from the same state), update_s has K entries.
[[nodiscard]] RunMetrics compute_metrics(const std::vector<double>& p_total, const std::vector<double>& update_s,
                                         const std::vector<double>& greedy_p_total, const MetricsOptions& options);

/// The energy of a run [MWh]: Σ P_k · dt over its steps.
[[nodiscard]] double energy_mwh(const std::vector<double>& p_total_w, double dt_s);

/// The real-time ratio R_k = Σ_{j≤k} t_j / (k dt) for k = 1..K (controllers.md §5; one update per
/// step of dt_s, t_j the update times). The only computation of R_k in wflab: the metrics, the
/// bench (failed runs, the AMPC study), the scenario bench and the sweeps take it from here.
[[nodiscard]] std::vector<double> real_time_ratio(const std::vector<double>& update_s, double dt_s);

/// R_max = max_k R_k and R_final = R_K of real_time_ratio(); both NaN for no updates.
struct RealTimeRatio {
  double r_max = 0, r_final = 0;
};
[[nodiscard]] RealTimeRatio real_time_ratio_summary(const std::vector<double>& update_s, double dt_s);

}  // namespace wflab::harness
