#pragma once
// Numbers in the CLI's reports (scenario_optimum.cpp, bench_optimum.cpp): a double as text, "—"
// when it is not finite, and a number read from a JSON object, NaN when it is not there.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace wflab::cli::report_numbers {

/// `v` printed with the printf `format` ("%.3f", ...), or "—" if it is not finite.
inline std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// j[key] if j is an object with a number at `key`, else NaN.
inline double num(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

}  // namespace wflab::cli::report_numbers
