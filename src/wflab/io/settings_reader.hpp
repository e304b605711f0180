#pragma once
/// @file (io/ internal) A reader of one settings document (a JSON tree of a YAML file or a Python
/// dict) that collects every problem instead of stopping at the first: unknown keys with "did you
/// mean", wrong types, values out of range, each as `source: key = value: allowed`. Used by the
/// estimator settings (estimator_config.cpp) and the faults (fault_config.cpp).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/io/yaml_tree.hpp"

namespace wflab::io::detail {

using Json = nlohmann::ordered_json;

inline std::string text_of(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Reads the keys of one map, each at most once, and collects every problem.
class Reader {
 public:
  Reader(std::string source, std::vector<ConfigIssue>& issues) : source_(std::move(source)), issues_(issues) {}

  [[nodiscard]] std::string path(const std::string& key) const { return source_ + ": " + key; }
  void issue(const std::string& key, const std::string& value, const std::string& allowed) {
    issues_.push_back({path(key), value, allowed});
  }

  /// A map's keys against `allowed` (unknown ones named, with the nearest).
  bool check_keys(const Json& map, const std::string& where, const std::vector<std::string>& allowed) {
    if (!map.is_object()) {
      issue(where, json_text(map), "a map");
      return false;
    }
    for (const auto& [k, v] : map.items()) {
      (void)v;
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      const std::string hint = did_you_mean(k, allowed);
      issue(where.empty() ? k : where + "." + k, k,
            "a key of " + (where.empty() ? std::string("the file") : where) + " (" + join_names(allowed) + ")" +
                (hint.empty() ? "" : "; " + hint));
    }
    return true;
  }

  std::optional<double> number(const Json& v, const std::string& key) {
    if (v.is_number()) {
      const double d = v.get<double>();
      if (std::isfinite(d)) return d;
    } else if (v.is_string()) {
      if (auto d = parse_finite(v.get<std::string>())) return d;
    }
    issue(key, json_text(v), "a finite number");
    return std::nullopt;
  }

  void read(const Json& map, const std::string& where, const std::string& key, double& out, double lo, bool lo_open,
            double hi, const std::string& allowed) {
    if (!map.contains(key)) return;
    const std::string k = where.empty() ? key : where + "." + key;
    const auto v = number(map.at(key), k);
    if (!v) return;
    if (*v < lo || (lo_open && *v == lo) || *v > hi) {
      issue(k, text_of(*v), allowed);
      return;
    }
    out = *v;
  }

  void read_int(const Json& map, const std::string& where, const std::string& key, long& out, long lo, long hi,
                const std::string& allowed) {
    if (!map.contains(key)) return;
    const std::string k = where.empty() ? key : where + "." + key;
    const Json& v = map.at(key);
    std::optional<long> n;
    if (v.is_number_integer()) n = v.get<long>();
    else if (v.is_string()) n = parse_integer(v.get<std::string>());
    if (!n || *n < lo || *n > hi) {
      issue(k, json_text(v), allowed);
      return;
    }
    out = *n;
  }

  void read_bool(const Json& map, const std::string& where, const std::string& key, bool& out) {
    if (!map.contains(key)) return;
    const Json& v = map.at(key);
    if (v.is_boolean()) out = v.get<bool>();
    else issue(where + "." + key, json_text(v), "true or false");
  }

 private:
  std::string source_;
  std::vector<ConfigIssue>& issues_;
};

}  // namespace wflab::io::detail
