#include "wflab/io/input_schedule.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "wflab/core/error.hpp"
#include "wflab/io/case_schema.hpp"
#include "wflab/io/csv.hpp"

namespace wflab::io {

namespace {
constexpr double kMaxCt = 10.0;
constexpr double kMaxYawDeg = 90.0;
constexpr double kDegToRad = std::numbers::pi / 180.0;

using csv::split;
using csv::trim;

// A finite number (the trimmed text; io/csv.hpp).
bool parse_double(const std::string& text, double& out) { return csv::parse_number(text, out) && std::isfinite(out); }

// Adds an issue if a C'_T or yaw [deg] value is out of the plant's range.
void check_ranges(const std::string& key, double ct, double yaw_deg, std::vector<ConfigIssue>& issues,
                  const std::string& ct_text, const std::string& yaw_text) {
  if (!(ct >= 0.0 && ct <= kMaxCt))
    issues.push_back({key + " C'_T", ct_text, "a thrust coefficient C'_T in [0, 10]"});
  if (!(std::abs(yaw_deg) < kMaxYawDeg))
    issues.push_back({key + " yaw", yaw_text, "a yaw angle in degrees, -90 < yaw < 90"});
}
}  // namespace

std::vector<double> parse_per_turbine_list(const std::string& key, const std::string& text, std::size_t n) {
  const auto parts = split(text, ',');
  std::vector<double> values;
  for (const auto& p : parts) {
    double v = 0;
    if (!parse_double(p, v)) {
      throw ConfigError(key, text, "a number, or a comma-separated list of " + std::to_string(n) +
                                       " numbers (one per turbine)");
    }
    values.push_back(v);
  }
  if (values.size() == 1) return std::vector<double>(n, values.front());
  if (values.size() != n) {
    throw ConfigError(key, text, "one value for every turbine, or a list of exactly " + std::to_string(n) +
                                     " values (got " + std::to_string(values.size()) + ")");
  }
  return values;
}

InputSchedule constant_inputs(const std::string& ct_text, const std::string& yaw_deg_text, std::size_t n) {
  const auto ct = parse_per_turbine_list("--ct", ct_text, n);
  const auto yaw = parse_per_turbine_list("--yaw", yaw_deg_text, n);
  std::vector<ConfigIssue> issues;
  for (std::size_t t = 0; t < n; ++t) {
    if (!(ct[t] >= 0.0 && ct[t] <= kMaxCt))
      issues.push_back({"--ct", ct_text, "C'_T in [0, 10] for every turbine (turbine " + std::to_string(t + 1) + ")"});
    if (!(std::abs(yaw[t]) < kMaxYawDeg))
      issues.push_back({"--yaw", yaw_deg_text, "yaw in degrees, -90 < yaw < 90 (turbine " + std::to_string(t + 1) + ")"});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  InputSchedule s;
  s.times_s.push_back(-std::numeric_limits<double>::infinity());
  model::TurbineCommands c;
  c.ct_prime = ct;
  for (double y : yaw) c.yaw.push_back(y * kDegToRad);
  s.commands.push_back(std::move(c));
  return s;
}

InputSchedule read_input_schedule(const std::string& path, std::size_t n, double start_time_s) {
  std::ifstream in(path);
  if (!in) throw ConfigError("--inputs", path, "an existing, readable CSV file");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError("--inputs", path, "a CSV file with a header line (the file is empty)");
  std::vector<std::string> expected{"t_s"};
  for (std::size_t t = 1; t <= n; ++t) expected.push_back("CT_" + std::to_string(t));
  for (std::size_t t = 1; t <= n; ++t) expected.push_back("yaw_" + std::to_string(t) + "_deg");
  std::vector<std::string> header;
  for (const auto& h : split(trim(line), ',')) header.push_back(trim(h));
  if (header != expected) {
    std::string want;
    for (std::size_t i = 0; i < expected.size(); ++i) want += (i ? "," : "") + expected[i];
    throw ConfigError("--inputs " + path + " line 1 (header)", trim(line),
                      "exactly the header " + want + " (" + std::to_string(n) + " turbines)");
  }
  InputSchedule s;
  std::vector<ConfigIssue> issues;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    const auto cells = split(line, ',');
    const std::string where = "--inputs " + path + " line " + std::to_string(lineno);
    if (cells.size() != expected.size()) {
      issues.push_back({where, trim(line), std::to_string(expected.size()) + " comma-separated values"});
      continue;
    }
    std::vector<double> v(cells.size());
    bool ok = true;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!parse_double(cells[c], v[c])) {
        issues.push_back({where + " column " + expected[c], trim(cells[c]), "a finite number"});
        ok = false;
      }
    }
    if (!ok) continue;
    if (!s.times_s.empty() && !(v[0] > s.times_s.back())) {
      issues.push_back({where + " column t_s", trim(cells[0]), "a time after the previous row's " +
                                                                    std::to_string(s.times_s.back()) + " s"});
      continue;
    }
    model::TurbineCommands cmd;
    for (std::size_t t = 0; t < n; ++t) {
      const double ct = v[1 + t];
      const double yaw = v[1 + n + t];
      check_ranges(where + " turbine " + std::to_string(t + 1), ct, yaw, issues, trim(cells[1 + t]),
                   trim(cells[1 + n + t]));
      cmd.ct_prime.push_back(ct);
      cmd.yaw.push_back(yaw * kDegToRad);
    }
    s.times_s.push_back(v[0]);
    s.commands.push_back(std::move(cmd));
  }
  if (s.times_s.empty() && issues.empty())
    issues.push_back({"--inputs", path, "at least one row of inputs after the header"});
  if (!s.times_s.empty() && s.times_s.front() > start_time_s) {
    std::ostringstream os;
    os << "a first row at or before the run's start time t = " << start_time_s << " s";
    issues.push_back({"--inputs " + path + " line 2 column t_s", std::to_string(s.times_s.front()), os.str()});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return s;
}

namespace {
std::string number_text(double v) { return detail::format_number(v); }
}  // namespace

InputSchedule schedule_from_rows(const std::string& key, const std::vector<double>& times_s,
                                 const std::vector<std::vector<double>>& ct,
                                 const std::vector<std::vector<double>>& yaw_deg, std::size_t n,
                                 double start_time_s) {
  std::vector<ConfigIssue> issues;
  if (times_s.empty()) throw ConfigError(key, "no rows", "at least one row of inputs");
  if (ct.size() != times_s.size() || yaw_deg.size() != times_s.size())
    throw ConfigError(key, std::to_string(times_s.size()) + " times, " + std::to_string(ct.size()) + " C'_T rows, " +
                               std::to_string(yaw_deg.size()) + " yaw rows",
                      "one C'_T row and one yaw row per time");
  InputSchedule s;
  for (std::size_t r = 0; r < times_s.size(); ++r) {
    const std::string where = key + " row " + std::to_string(r);
    if (!std::isfinite(times_s[r])) {
      issues.push_back({where + " t_s", number_text(times_s[r]), "a finite time [s]"});
      continue;
    }
    if (r > 0 && !(times_s[r] > times_s[r - 1]))
      issues.push_back({where + " t_s", number_text(times_s[r]), "a time after the previous row's " +
                                                                     number_text(times_s[r - 1]) + " s"});
    if (ct[r].size() != n || yaw_deg[r].size() != n) {
      issues.push_back({where, std::to_string(ct[r].size()) + " C'_T and " + std::to_string(yaw_deg[r].size()) + " yaw values",
                        "one C'_T and one yaw per turbine (" + std::to_string(n) + ")"});
      continue;
    }
    model::TurbineCommands cmd;
    for (std::size_t t = 0; t < n; ++t) {
      check_ranges(where + " turbine " + std::to_string(t + 1), ct[r][t], yaw_deg[r][t], issues, number_text(ct[r][t]),
                   number_text(yaw_deg[r][t]));
      cmd.ct_prime.push_back(ct[r][t]);
      cmd.yaw.push_back(yaw_deg[r][t] * kDegToRad);
    }
    s.times_s.push_back(times_s[r]);
    s.commands.push_back(std::move(cmd));
  }
  if (std::isfinite(times_s.front()) && times_s.front() > start_time_s) {
    std::ostringstream os;
    os << "a first row at or before the run's start time t = " << start_time_s << " s";
    issues.push_back({key + " row 0 t_s", number_text(times_s.front()), os.str()});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return s;
}

void check_input_ranges(const std::string& ct_key, const std::vector<double>& ct, const std::string& yaw_key,
                        const std::vector<double>& yaw_deg) {
  std::vector<ConfigIssue> issues;
  for (std::size_t t = 0; t < ct.size(); ++t)
    if (!(ct[t] >= 0.0 && ct[t] <= kMaxCt))
      issues.push_back({ct_key + "[" + std::to_string(t) + "]", number_text(ct[t]),
                        "C'_T in [0, 10] (turbine " + std::to_string(t + 1) + ")"});
  for (std::size_t t = 0; t < yaw_deg.size(); ++t)
    if (!(std::abs(yaw_deg[t]) < kMaxYawDeg))
      issues.push_back({yaw_key + "[" + std::to_string(t) + "]", number_text(yaw_deg[t]),
                        "yaw in degrees, -90 < yaw < 90 (turbine " + std::to_string(t + 1) + ")"});
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

}  // namespace wflab::io
