#include "wflab/io/fault_config.hpp"

#include <filesystem>

#include "wflab/io/settings_reader.hpp"
#include "wflab/io/yaml_tree.hpp"

namespace wflab::io {

namespace {
using detail::Json;
using detail::Reader;
using detail::text_of;
using estimation::FaultKind;
using estimation::FaultSensors;

const std::vector<std::string>& type_names() {
  static const std::vector<std::string> n{"dropout", "stuck", "trip"};
  return n;
}
const std::vector<std::string>& sensor_names() {
  static const std::vector<std::string> n{"all", "power", "rotor_u"};
  return n;
}
}  // namespace

std::vector<estimation::Fault> read_faults(const Json& list, const std::string& source, const std::string& where,
                                           std::vector<ConfigIssue>& issues) {
  Reader rd(source, issues);
  std::vector<estimation::Fault> out;
  if (list.is_null()) return out;
  if (!list.is_array()) {
    rd.issue(where, json_text(list), "a list of faults {type: dropout|stuck|trip, turbine or probe, from_s, to_s}");
    return out;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const Json& e = list[i];
    if (!rd.check_keys(e, at, {"type", "turbine", "probe", "sensor", "from_s", "to_s"})) continue;
    estimation::Fault f;
    bool ok = true;
    const auto& types = type_names();
    const auto it = e.contains("type") && e.at("type").is_string()
                        ? std::find(types.begin(), types.end(), e.at("type").get<std::string>())
                        : types.end();
    if (it == types.end()) {
      const std::string given = e.contains("type") ? json_text(e.at("type")) : "";
      const std::string hint = did_you_mean(given, types);
      rd.issue(at + ".type", given, "required: one of " + join_names(types) + (hint.empty() ? "" : "; " + hint));
      ok = false;
    } else {
      f.kind = static_cast<FaultKind>(it - types.begin());
    }
    long turbine = 0, probe = 0;
    rd.read_int(e, at, "turbine", turbine, 1, 1000000, "a turbine number >= 1 (1-based, the case's order)");
    rd.read_int(e, at, "probe", probe, 1, 1000000, "a probe number >= 1 (1-based, the order of measurements.probes)");
    f.turbine = static_cast<int>(turbine), f.probe = static_cast<int>(probe);
    if (ok && f.kind == FaultKind::trip && !e.contains("turbine")) rd.issue(at + ".turbine", "", "required: the turbine that trips");
    if (ok && f.kind == FaultKind::trip && e.contains("probe")) rd.issue(at + ".probe", json_text(e.at("probe")), "not for a trip (a turbine trips)");
    if (ok && f.kind != FaultKind::trip && e.contains("turbine") == e.contains("probe"))
      rd.issue(at, json_text(e), "one of turbine (its sensors) or probe");
    f.sensors = ok && f.kind == FaultKind::stuck ? FaultSensors::power : FaultSensors::all;
    if (e.contains("sensor")) {
      const Json& v = e.at("sensor");
      const auto& sn = sensor_names();
      const auto s = v.is_string() ? std::find(sn.begin(), sn.end(), v.get<std::string>()) : sn.end();
      if (s == sn.end() || (ok && f.kind == FaultKind::trip) || e.contains("probe"))
        rd.issue(at + ".sensor", json_text(v), "one of " + join_names(sn) + " (a turbine's drop-out or stuck fault only)");
      else f.sensors = static_cast<FaultSensors>(s - sn.begin());
    }
    for (const char* k : {"from_s", "to_s"})
      if (!e.contains(k)) rd.issue(at + "." + k, "", "required: a time from the start of the run [s]");
    f.from_s = NAN, f.to_s = NAN;
    rd.read(e, at, "from_s", f.from_s, 0.0, false, INFINITY, "a time >= 0 s from the start of the run");
    rd.read(e, at, "to_s", f.to_s, 0.0, false, INFINITY, "a time from the start of the run [s]");
    if (!std::isnan(f.from_s) && !std::isnan(f.to_s) && !(f.to_s > f.from_s))
      rd.issue(at + ".to_s", text_of(f.to_s), "a time after from_s (" + text_of(f.from_s) + " s)");
    out.push_back(f);
  }
  return out;
}

std::vector<estimation::Fault> load_faults_file(const std::string& path, bool scenario_file) {
  const std::string key = scenario_file ? path : "--faults";
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(key, path, "an existing YAML file with a faults: list");
  Json doc;
  try {
    doc = load_yaml_as_json(path);
  } catch (const ConfigError& e) {
    throw ConfigError(key, path, std::string("valid YAML (") + e.what() + ")");
  }
  std::vector<ConfigIssue> issues;
  if (!scenario_file) {
    Reader rd(path, issues);
    if (rd.check_keys(doc, "", {"faults"}) && !doc.contains("faults"))
      rd.issue("faults", "", "required: the list of faults");
  }
  auto faults = doc.is_object() && doc.contains("faults") ? read_faults(doc.at("faults"), path, "faults", issues)
                                                          : std::vector<estimation::Fault>{};
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return faults;
}

std::vector<ConfigIssue> check_faults(const std::vector<estimation::Fault>& faults, std::size_t n_turbines,
                                      std::size_t n_probes, double dt_s, const std::string& source) {
  std::vector<ConfigIssue> issues;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const auto& f = faults[i];
    const std::string at = source + ": faults[" + std::to_string(i) + "]";
    if (f.turbine > 0 && static_cast<std::size_t>(f.turbine) > n_turbines)
      issues.push_back({at + ".turbine", std::to_string(f.turbine), "a turbine of the case, 1.." + std::to_string(n_turbines)});
    if (f.probe > 0 && static_cast<std::size_t>(f.probe) > n_probes)
      issues.push_back({at + ".probe", std::to_string(f.probe),
                        n_probes == 0 ? std::string("a probe of the estimator's measurements (there are none: probes need an estimator "
                                                    "other than perfect with measurements.probes)")
                                      : "a probe of the estimator's measurements, 1.." + std::to_string(n_probes)});
    for (const auto& [k, t] : {std::pair<const char*, double>{"from_s", f.from_s}, {"to_s", f.to_s}}) {
      const double n = t / dt_s;
      if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
        issues.push_back({at + "." + k, text_of(t), "a whole number of the case's time steps (dt_s = " + text_of(dt_s) + " s)"});
    }
  }
  return issues;
}

}  // namespace wflab::io
