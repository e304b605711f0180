#include "wflab/harness/loads.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/output.hpp"

namespace wflab::harness {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;  // as io::TimeseriesRecorder converts

std::string text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

RainflowCycle cycle_of(double a, double b, double count) { return {std::abs(b - a), 0.5 * (a + b), count}; }
}  // namespace

std::vector<double> turning_points(std::span<const double> x) {
  std::vector<double> tp;
  if (x.empty()) return tp;
  tp.push_back(x[0]);
  int direction = 0;  // sign of the slope since the last turning point (0: none yet)
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double d = x[k] - tp.back();
    if (d == 0.0) continue;
    const int s = d > 0.0 ? 1 : -1;
    if (s == direction) {
      tp.back() = x[k];  // still rising (falling): the extreme moves on
    } else {
      tp.push_back(x[k]);
      direction = s;
    }
  }
  return tp;
}

std::vector<RainflowCycle> rainflow_count(std::span<const double> x) {
  const std::vector<double> tp = turning_points(x);
  std::vector<RainflowCycle> cycles;
  // The points not yet discarded; the starting point S is always the first of them (step 5
  // discards S itself and moves it to the next point).
  std::vector<double> st;
  st.reserve(tp.size());
  for (double p : tp) {
    st.push_back(p);
    while (st.size() >= 3) {
      const std::size_t n = st.size();
      const double range_x = std::abs(st[n - 1] - st[n - 2]);
      const double range_y = std::abs(st[n - 2] - st[n - 3]);
      if (range_x < range_y) break;
      if (n == 3) {  // Y contains S: a half cycle, S moves to Y's second point
        cycles.push_back(cycle_of(st[0], st[1], 0.5));
        st.erase(st.begin());
      } else {  // a full cycle; Y's two points are discarded
        cycles.push_back(cycle_of(st[n - 3], st[n - 2], 1.0));
        st.erase(st.end() - 3, st.end() - 1);
      }
    }
  }
  for (std::size_t k = 1; k < st.size(); ++k) cycles.push_back(cycle_of(st[k - 1], st[k], 0.5));  // residue
  return cycles;
}

double damage_equivalent_load(std::span<const RainflowCycle> cycles, double m, double n_eq) {
  if (!(m > 0.0) || !std::isfinite(m)) throw ConfigError("loads.wohler_exponent", text(m), "a finite number > 0");
  if (!(n_eq > 0.0) || !std::isfinite(n_eq))
    throw ConfigError("loads.equivalent_cycles", text(n_eq), "a finite number of cycles > 0");
  double damage = 0.0;
  for (const auto& c : cycles) damage += c.count * std::pow(c.range, m);
  return std::pow(damage / n_eq, 1.0 / m);
}

void validate(const LoadsOptions& o, const LoadsOptionKeys& keys) {
  std::vector<ConfigIssue> issues;
  if (!(o.wohler_exponent > 0.0) || !std::isfinite(o.wohler_exponent))
    issues.push_back({keys.wohler_exponent, text(o.wohler_exponent),
                      "a finite Wöhler exponent m > 0 (4 for a steel tower, 10 for composite blades)"});
  if (!(o.equivalent_cycles >= 0.0) || !std::isfinite(o.equivalent_cycles))
    issues.push_back({keys.equivalent_cycles, text(o.equivalent_cycles),
                      "a finite number of equivalent cycles >= 0 (0: the run's duration in seconds, 1 Hz)"});
  if (!(o.yaw_dead_band_deg >= 0.0) || !std::isfinite(o.yaw_dead_band_deg))
    issues.push_back({keys.yaw_dead_band_deg, text(o.yaw_dead_band_deg), "a finite angle >= 0 deg"});
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

LoadsSummary compute_loads(const io::TimeseriesRecorder& ts, const model::TurbineCommands& initial,
                           const control::Bounds& bounds, double duration_s, const LoadsOptions& options) {
  validate(options);
  const std::size_t rows = ts.n_rows();
  const std::size_t n = ts.n_turbines();
  WFLAB_DEMAND(rows >= 1 && initial.ct_prime.size() == n && initial.yaw.size() == n);
  LoadsSummary s;
  s.wohler_exponent = options.wohler_exponent;
  s.equivalent_cycles = options.equivalent_cycles > 0.0 ? options.equivalent_cycles : duration_s;
  s.yaw_dead_band_deg = options.yaw_dead_band_deg;
  auto& pt = s.turbines;
  const double yaw_min_deg = bounds.yaw_min * kRadToDeg, yaw_max_deg = bounds.yaw_max * kRadToDeg;
  std::vector<double> signal(rows);
  const auto del_of = [&](std::size_t column) {
    for (std::size_t k = 0; k < rows; ++k) signal[k] = ts.row(k)[column];
    return damage_equivalent_load(rainflow_count(signal), s.wohler_exponent, s.equivalent_cycles);
  };
  for (std::size_t t = 0; t < n; ++t) {
    pt.del_thrust_n.push_back(del_of(ts.thrust_column(t)));
    pt.del_moment_nm.push_back(del_of(ts.moment_column(t)));
    double yaw_prev = initial.yaw[t] * kRadToDeg, ct_prev = initial.ct_prime[t];
    double yaw_travel = 0, ct_travel = 0;
    long moves = 0, reversals = 0, at_ct_min = 0, at_ct_max = 0, at_yaw_min = 0, at_yaw_max = 0;
    int last_direction = 0;
    for (std::size_t k = 0; k < rows; ++k) {
      const auto row = ts.row(k);
      const double yaw = row[ts.yaw_column(t)], ct = row[ts.ct_column(t)];
      const double dyaw = yaw - yaw_prev;
      yaw_travel += std::abs(dyaw);
      ct_travel += std::abs(ct - ct_prev);
      if (std::abs(dyaw) > options.yaw_dead_band_deg) {
        ++moves;
        const int direction = dyaw > 0 ? 1 : -1;
        if (last_direction != 0 && direction != last_direction) ++reversals;
        last_direction = direction;
      }
      at_ct_min += ct == bounds.ct_min;
      at_ct_max += ct == bounds.ct_max;
      at_yaw_min += yaw == yaw_min_deg;
      at_yaw_max += yaw == yaw_max_deg;
      yaw_prev = yaw, ct_prev = ct;
    }
    pt.yaw_travel_deg.push_back(yaw_travel);
    pt.yaw_reversals.push_back(reversals);
    pt.yaw_duty.push_back(static_cast<double>(moves) / static_cast<double>(rows));
    pt.ct_travel.push_back(ct_travel);
    pt.steps_at_ct_min.push_back(at_ct_min);
    pt.steps_at_ct_max.push_back(at_ct_max);
    pt.steps_at_yaw_min.push_back(at_yaw_min);
    pt.steps_at_yaw_max.push_back(at_yaw_max);
  }
  auto& f = s.farm;
  for (std::size_t t = 0; t < n; ++t) {
    f.del_thrust_n += pt.del_thrust_n[t];
    f.del_moment_nm += pt.del_moment_nm[t];
    f.yaw_travel_deg += pt.yaw_travel_deg[t];
    f.yaw_duty += pt.yaw_duty[t] / static_cast<double>(n);
    f.ct_travel += pt.ct_travel[t];
    f.yaw_reversals += pt.yaw_reversals[t];
    f.steps_at_ct_min += pt.steps_at_ct_min[t];
    f.steps_at_ct_max += pt.steps_at_ct_max[t];
    f.steps_at_yaw_min += pt.steps_at_yaw_min[t];
    f.steps_at_yaw_max += pt.steps_at_yaw_max[t];
  }
  return s;
}

}  // namespace wflab::harness
