#include "wflab/harness/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "wflab/core/assert.hpp"

namespace wflab::harness {

namespace {
double tail_mean(const std::vector<double>& v, long w) {
  const auto n = static_cast<long>(v.size());
  const long start = std::max(0L, n - std::max(1L, w));
  return std::accumulate(v.begin() + start, v.end(), 0.0) / static_cast<double>(n - start);
}

std::vector<double> moving_average(const std::vector<double>& v, long w) {
  if (w <= 1) return v;
  std::vector<double> out(v.size());
  double s = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += v[i];
    if (i >= static_cast<std::size_t>(w)) s -= v[i - static_cast<std::size_t>(w)];
    out[i] = s / static_cast<double>(std::min<std::size_t>(i + 1, static_cast<std::size_t>(w)));
  }
  return out;
}

Settling settle(const std::string& band, const std::vector<double>& p, double p_final, double half_width,
                const std::vector<double>& update_s, double dt) {
  Settling s;
  s.band = band;
  long last_out = -1;  // 0-based index of the last step outside the band
  for (long j = static_cast<long>(p.size()) - 1; j >= 0; --j) {
    if (std::abs(p[static_cast<std::size_t>(j)] - p_final) > half_width) {
      last_out = j;
      break;
    }
  }
  s.settled = last_out != static_cast<long>(p.size()) - 1;
  s.k_s = last_out + 1;  // steps 1..k_s include the last one outside; from k_s + 1 on inside
  // Not settled: no settling time (the run's length would read like one).
  s.settle_s = s.settled ? static_cast<double>(s.k_s) * dt : std::numeric_limits<double>::quiet_NaN();
  s.cumulative_update_s = s.settled ? std::accumulate(update_s.begin(), update_s.begin() + s.k_s, 0.0)
                                    : std::numeric_limits<double>::quiet_NaN();
  return s;
}
}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

double energy_mwh(const std::vector<double>& p_total_w, double dt_s) {
  double e = 0;
  for (double p : p_total_w) e += p;
  return e * dt_s / 3.6e9;
}

std::vector<double> real_time_ratio(const std::vector<double>& update_s, double dt_s) {
  std::vector<double> r(update_s.size());
  double c = 0;
  for (std::size_t k = 0; k < update_s.size(); ++k) {
    c += update_s[k];
    r[k] = c / (static_cast<double>(k + 1) * dt_s);
  }
  return r;
}

RealTimeRatio real_time_ratio_summary(const std::vector<double>& update_s, double dt_s) {
  if (update_s.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const auto r = real_time_ratio(update_s, dt_s);
  return {*std::max_element(r.begin(), r.end()), r.back()};
}

RunMetrics compute_metrics(const std::vector<double>& p, const std::vector<double>& update_s,
                           const std::vector<double>& greedy, const MetricsOptions& o) {
  WFLAB_DEMAND(!p.empty() && p.size() == greedy.size() && p.size() == update_s.size());
  RunMetrics m;
  m.p_final_w = tail_mean(p, o.final_window_steps);
  m.p_greedy_w = tail_mean(greedy, o.final_window_steps);
  m.gain_pct = 100.0 * (m.p_final_w - m.p_greedy_w) / m.p_greedy_w;
  m.gain_last_step_pct = 100.0 * (p.back() - greedy.back()) / greedy.back();
  for (long w : o.extra_final_windows) {
    const double pf = tail_mean(p, w);
    const double pg = tail_mean(greedy, w);
    m.gain_other_windows_pct.emplace_back(w, 100.0 * (pf - pg) / pg);
  }
  m.update_s_median = median(update_s);
  m.update_s_mean = std::accumulate(update_s.begin(), update_s.end(), 0.0) / static_cast<double>(update_s.size());
  m.update_s_max = *std::max_element(update_s.begin(), update_s.end());
  const auto smooth = moving_average(p, o.settle_average_steps);
  // With no gained power (greedy itself) the band is the round-off of P_final.
  const double gained = std::max(std::abs(m.p_final_w - m.p_greedy_w), 1e-9 * std::abs(m.p_final_w));
  for (const auto& [name, frac] : {std::pair{"2%", 0.02}, {"5%", 0.05}, {"1%", 0.01}})
    m.settling.push_back(settle(name, smooth, m.p_final_w, frac * gained, update_s, o.dt_s));
  m.settling.push_back(settle("0.5% of P_final", smooth, m.p_final_w, 0.005 * std::abs(m.p_final_w), update_s, o.dt_s));
  const RealTimeRatio r = real_time_ratio_summary(update_s, o.dt_s);
  m.r_max = r.r_max;
  m.r_final = r.r_final;
  return m;
}

nlohmann::json RunMetrics::to_json() const {
  nlohmann::json j = {{"P_final_W", p_final_w},
                      {"P_greedy_W", p_greedy_w},
                      {"gain_pct", gain_pct},
                      {"gain_last_step_pct", gain_last_step_pct},
                      {"update_s_median", update_s_median},
                      {"update_s_mean", update_s_mean},
                      {"update_s_max", update_s_max},
                      {"R_max", r_max},
                      {"R_final", r_final}};
  nlohmann::json other = nlohmann::json::object();
  for (const auto& [w, g] : gain_other_windows_pct) other["window_" + std::to_string(w) + "_steps"] = g;
  j["gain_pct_other_windows"] = other;
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& s : settling) {
    bands.push_back({{"band", s.band}, {"k_s", s.k_s}, {"settle_s", s.settle_s},
                     {"cumulative_update_s_to_settle", s.cumulative_update_s}, {"settled", s.settled}});
  }
  j["settling"] = bands;
  if (!settling.empty()) {
    j["settle_s"] = settling.front().settle_s;
    j["cumulative_update_s_to_settle"] = settling.front().cumulative_update_s;
  }
  return j;
}

}  // namespace wflab::harness
