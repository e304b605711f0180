#include "wflab/io/inflow_schedule.hpp"

#include "wflab/io/case_schema.hpp"
#include "wflab/io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace wflab::io {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

using csv::trim;

// The fields of a line, each trimmed (io/csv.hpp).
std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out = csv::split(text);
  for (auto& f : out) f = trim(f);
  return out;
}

bool parse(const std::string& t, double& out) { return csv::parse_number(t, out); }

std::string num(double v) { return detail::format_number(v); }
}  // namespace

model::InflowPoint inflow_point_from_speed(double t_s, double speed_ms, double direction_deg) {
  const double th = direction_deg * kDegToRad;
  return {t_s, speed_ms * std::cos(th), speed_ms * std::sin(th)};
}

std::string inflow_overridden_by_schedule(const model::ModelParams& m, const std::string& schedule_key) {
  const auto& s = m.inflow_schedule;
  if (s.empty()) return "";
  const auto [u0, v0] = s.at(0.0);
  const double tol = 1e-9 * std::max(std::hypot(u0, v0), std::hypot(m.u_inf, m.v_inf));
  if (std::abs(m.u_inf - u0) <= tol && std::abs(m.v_inf - v0) <= tol) return "";
  const auto& first = s.points.front();
  return "inflow.u_ms = " + num(m.u_inf) + " m/s, inflow.v_ms = " + num(m.v_inf) + " m/s take no effect: " + schedule_key +
         " sets the inflow at every time (before its first point at t = " + num(first.t_s) + " s it holds u = " +
         num(first.u) + ", v = " + num(first.v) + " m/s; a run from uniform flow starts at u = " + num(u0) + ", v = " +
         num(v0) + " m/s)";
}

std::vector<ConfigIssue> check_inflow_schedule(const model::InflowSchedule& s, const std::string& key) {
  std::vector<ConfigIssue> issues;
  for (std::size_t r = 0; r < s.points.size(); ++r) {
    const auto& p = s.points[r];
    const std::string at = key + "[" + std::to_string(r) + "]";
    if (!std::isfinite(p.t_s)) {
      issues.push_back({at + ".t_s", num(p.t_s), "a finite time [s]"});
    } else if (r > 0 && std::isfinite(s.points[r - 1].t_s) && !(p.t_s > s.points[r - 1].t_s)) {
      issues.push_back({at + ".t_s", num(p.t_s), "a time after the previous point's " + num(s.points[r - 1].t_s) +
                                                     " s (times strictly increasing)"});
    }
    if (!std::isfinite(p.u) || !(p.u > 0)) {
      issues.push_back({at + ".u_ms", num(p.u), "an inflow u > 0 m/s (the flow enters at x = 0)"});
      continue;
    }
    if (!std::isfinite(p.v)) {
      issues.push_back({at + ".v_ms", num(p.v), "a finite inflow v [m/s]"});
      continue;
    }
    const double dir = std::atan(p.v / p.u) / kDegToRad;
    if (std::abs(dir) > kMaxInflowDirectionDeg)
      issues.push_back({at + ".v_ms", num(p.v),
                        "an inflow direction atan(v/u) within +-" + num(kMaxInflowDirectionDeg) + " deg (this is " +
                            num(dir) + " deg; the lateral boundaries are open, spec §10)"});
  }
  return issues;
}

model::InflowSchedule read_inflow_csv(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw ConfigError(key, path, "an existing, readable inflow CSV file (t_s,u_ms,v_ms or t_s,speed_ms,direction_deg)");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(key, path, "a CSV file with a header line (the file is empty)");
  const auto header = split(line);
  const bool uv = header == std::vector<std::string>{"t_s", "u_ms", "v_ms"};
  const bool sd = header == std::vector<std::string>{"t_s", "speed_ms", "direction_deg"};
  if (!uv && !sd)
    throw ConfigError(key + " " + path + " line 1 (header)", trim(line), "the header t_s,u_ms,v_ms or t_s,speed_ms,direction_deg");
  model::InflowSchedule s;
  std::vector<ConfigIssue> issues;
  std::vector<int> lines;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    const auto cells = split(line);
    const std::string where = key + " " + path + " line " + std::to_string(lineno);
    if (cells.size() != 3) {
      issues.push_back({where, trim(line), "3 comma-separated numbers"});
      continue;
    }
    double v[3];
    bool ok = true;
    for (int c = 0; c < 3; ++c) {
      if (!parse(cells[static_cast<std::size_t>(c)], v[c]) || !std::isfinite(v[c])) {
        issues.push_back({where + " column " + header[static_cast<std::size_t>(c)], cells[static_cast<std::size_t>(c)],
                          "a finite number"});
        ok = false;
      }
    }
    if (!ok) continue;
    if (sd) {
      if (!(v[1] > 0)) {
        issues.push_back({where + " column speed_ms", cells[1], "a wind speed > 0 m/s"});
        continue;
      }
      if (std::abs(v[2]) > kMaxInflowDirectionDeg) {
        issues.push_back({where + " column direction_deg", cells[2],
                          "a direction within +-" + num(kMaxInflowDirectionDeg) + " deg (the lateral boundaries are open, spec §10)"});
        continue;
      }
      s.points.push_back(inflow_point_from_speed(v[0], v[1], v[2]));
    } else {
      s.points.push_back({v[0], v[1], v[2]});
    }
    lines.push_back(lineno);
  }
  if (s.points.empty() && issues.empty()) issues.push_back({key, path, "at least one row after the header"});
  // The rules on the points, named by file line and column.
  for (auto& i : check_inflow_schedule(s, "row")) {
    const auto r = static_cast<std::size_t>(std::stoul(i.key.substr(4)));
    const std::string col = i.key.substr(i.key.find('.') + 1);
    const std::string column = sd ? (col == "t_s" ? "t_s" : col == "u_ms" ? "speed_ms" : "direction_deg") : col;
    issues.push_back({key + " " + path + " line " + std::to_string(lines[r]) + " column " + column, i.value, i.allowed});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return s;
}

}  // namespace wflab::io
