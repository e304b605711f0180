#pragma once
/// @file Time-varying inflow (spec/wfsim-model.md §10): a schedule of (u, v) at the inflow
/// boundary, linear in time between its points, held before the first and after the last.
#include <cmath>
#include <utility>
#include <vector>

namespace wflab::model {

/// One point of an inflow schedule.
struct InflowPoint {
  double t_s = 0.0;  ///< simulated time [s]
  double u = 8.0;    ///< inflow u [m/s]
  double v = 0.0;    ///< inflow v [m/s]
  friend bool operator==(const InflowPoint&, const InflowPoint&) = default;
};

/// Inflow (u, v) over time. Empty: the case's constant inflow. Points strictly increasing in
/// time (validated by io/).
struct InflowSchedule {
  std::vector<InflowPoint> points;

  [[nodiscard]] bool empty() const noexcept { return points.empty(); }

  /// (u, v) at time t: the first point's before it, the last's after it, linear in between
  /// (a point's own time gives exactly its values). @pre !empty().
  [[nodiscard]] std::pair<double, double> at(double t) const {
    if (t <= points.front().t_s) return {points.front().u, points.front().v};
    if (t >= points.back().t_s) return {points.back().u, points.back().v};
    std::size_t r = 1;
    while (points[r].t_s <= t) ++r;  // points[r-1].t_s <= t < points[r].t_s
    const InflowPoint& a = points[r - 1];
    const InflowPoint& b = points[r];
    if (t == a.t_s) return {a.u, a.v};
    const double w = (t - a.t_s) / (b.t_s - a.t_s);
    return {a.u + w * (b.u - a.u), a.v + w * (b.v - a.v)};
  }

  /// The largest inflow speed of any point [m/s] (0 if empty).
  [[nodiscard]] double max_speed() const {
    double s = 0.0;
    for (const auto& p : points) s = std::max(s, std::hypot(p.u, p.v));
    return s;
  }

  friend bool operator==(const InflowSchedule&, const InflowSchedule&) = default;
};

}  // namespace wflab::model
