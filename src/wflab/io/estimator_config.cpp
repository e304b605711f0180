#include "wflab/io/estimator_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/io/settings_reader.hpp"
#include "wflab/io/yaml_tree.hpp"

namespace wflab::io {

namespace {
using Json = nlohmann::ordered_json;
using detail::Reader;
using detail::text_of;

constexpr double kInf = INFINITY;

void read_estimator_section(Reader& rd, const Json& sec, const std::string& name, estimation::EstimatorSettings& s) {
  std::vector<std::string> keys{"initial_state", "initial_inflow_u_ms", "initial_inflow_direction_deg"};
  const std::vector<std::string> enkf_keys{"members", "inflation", "localization_m", "process_noise_u", "process_noise_v",
                                           "initial_variance_u", "initial_variance_v", "estimate_inflow",
                                           "initial_inflow_sigma_ms", "initial_inflow_sigma_deg", "inflow_walk_ms",
                                           "inflow_walk_deg", "member_krylov_rel_tol", "threads", "seed"};
  if (name == "enkf") keys.insert(keys.end(), enkf_keys.begin(), enkf_keys.end());
  if (!rd.check_keys(sec, name, keys)) return;
  if (sec.contains("initial_state")) {
    const Json& v = sec.at("initial_state");
    const std::string t = v.is_string() ? v.get<std::string>() : json_text(v);
    if (t == "uniform") s.initial_state = estimation::InitialEstimate::uniform;
    else if (t == "plant") s.initial_state = estimation::InitialEstimate::plant;
    else if (!t.empty() && v.is_string()) s.initial_state = estimation::InitialEstimate::checkpoint, s.initial_checkpoint = t;
    else rd.issue(name + ".initial_state", t, "uniform, plant or the path of a checkpoint of the controller's grid");
  }
  double u = NAN, d = NAN;
  rd.read(sec, name, "initial_inflow_u_ms", u, 0.0, true, kInf, "an inflow speed > 0 m/s");
  rd.read(sec, name, "initial_inflow_direction_deg", d, -30.0, false, 30.0,
          "a direction in [-30, 30] deg (WFSim's open lateral edges: small directions only)");
  if (!std::isnan(u)) s.initial_inflow_u_ms = u;
  if (!std::isnan(d)) s.initial_inflow_direction_deg = d;
  if (name != "enkf") return;
  auto& e = s.enkf;
  long members = e.members, threads = e.threads, seed = static_cast<long>(e.seed);
  rd.read_int(sec, name, "members", members, 2, 10000, "an ensemble size N >= 2 (WFObs: 50)");
  rd.read_int(sec, name, "threads", threads, 1, 256, "a number of threads >= 1");
  rd.read_int(sec, name, "seed", seed, 0, std::numeric_limits<long>::max(), "an integer seed >= 0");
  e.members = static_cast<int>(members), e.threads = static_cast<int>(threads), e.seed = static_cast<std::uint64_t>(seed);
  rd.read(sec, name, "inflation", e.inflation, 1.0, false, 10.0, "a factor r in [1, 10] (1 = no inflation; WFObs: 1.025)");
  if (sec.contains("localization_m") && sec.at("localization_m").is_string() && sec.at("localization_m").get<std::string>() == "off")
    e.localization_m = 0.0;
  else
    rd.read(sec, name, "localization_m", e.localization_m, 0.0, false, kInf,
            "a length c >= 0 m (the support is 2c; 0 or off = no localisation; WFObs: 131)");
  const std::string var = "a variance >= 0 [m^2/s^2]";
  rd.read(sec, name, "process_noise_u", e.process_noise_u, 0.0, false, kInf, var);
  rd.read(sec, name, "process_noise_v", e.process_noise_v, 0.0, false, kInf, var);
  rd.read(sec, name, "initial_variance_u", e.initial_variance_u, 0.0, false, kInf, var);
  rd.read(sec, name, "initial_variance_v", e.initial_variance_v, 0.0, false, kInf, var);
  rd.read_bool(sec, name, "estimate_inflow", e.estimate_inflow);
  rd.read(sec, name, "initial_inflow_sigma_ms", e.initial_inflow_sigma_ms, 0.0, false, kInf, "a standard deviation >= 0 m/s");
  rd.read(sec, name, "initial_inflow_sigma_deg", e.initial_inflow_sigma_deg, 0.0, false, 30.0, "a standard deviation in [0, 30] deg");
  rd.read(sec, name, "inflow_walk_ms", e.inflow_walk_ms, 0.0, false, kInf, "a standard deviation per step >= 0 m/s");
  rd.read(sec, name, "inflow_walk_deg", e.inflow_walk_deg, 0.0, false, 30.0, "a standard deviation per step in [0, 30] deg");
  rd.read(sec, name, "member_krylov_rel_tol", e.member_krylov_rel_tol, 0.0, true, 1e-3,
          "a relative tolerance in (0, 1e-3] for the members' GMRES solves");
}

void read_measurements(Reader& rd, const Json& sec, estimation::MeasurementSettings& m) {
  if (!rd.check_keys(sec, "measurements", {"power", "rotor_u", "probes", "seed"})) return;
  // power / rotor_u: false, true, or a map of their noise and sample period.
  const auto sensor = [&](const std::string& key, bool& on, double& sigma, double& period, const std::string& sigma_key,
                          const std::string& unit) {
    if (!sec.contains(key)) return;
    const Json& v = sec.at(key);
    const std::string where = "measurements." + key;
    if (v.is_boolean()) {
      on = v.get<bool>();
      return;
    }
    if (!rd.check_keys(v, where, {sigma_key, "period_s"})) return;
    on = true;
    rd.read(v, where, sigma_key, sigma, 0.0, false, kInf, "a noise standard deviation >= 0 " + unit);
    rd.read(v, where, "period_s", period, 0.0, false, kInf, "a sample period >= 0 s (0 = every step)");
  };
  sensor("power", m.power, m.power_sigma_w, m.power_period_s, "sigma_w", "W");
  sensor("rotor_u", m.rotor_u, m.rotor_u_sigma_ms, m.rotor_u_period_s, "sigma_ms", "m/s");
  if (sec.contains("probes")) {
    const Json& list = sec.at("probes");
    if (!list.is_array()) {
      rd.issue("measurements.probes", json_text(list), "a list of probes {x_m, y_m, component, sigma_ms, period_s}");
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = "measurements.probes[" + std::to_string(i) + "]";
        const Json& p = list[i];
        if (!rd.check_keys(p, where, {"x_m", "y_m", "component", "sigma_ms", "period_s"})) continue;
        estimation::ProbeSettings pr;
        if (!p.contains("x_m") || !p.contains("y_m")) rd.issue(where, json_text(p), "a probe with x_m and y_m (its position in metres)");
        rd.read(p, where, "x_m", pr.x_m, -kInf, false, kInf, "a position in metres");
        rd.read(p, where, "y_m", pr.y_m, -kInf, false, kInf, "a position in metres");
        if (p.contains("component")) {
          const Json& c = p.at("component");
          if (c == "u" || c == "v") pr.component = c.get<std::string>()[0];
          else rd.issue(where + ".component", json_text(c), "u or v");
        }
        rd.read(p, where, "sigma_ms", pr.sigma_ms, 0.0, false, kInf, "a noise standard deviation >= 0 m/s");
        rd.read(p, where, "period_s", pr.period_s, 0.0, false, kInf, "a sample period >= 0 s (0 = every step)");
        m.probes.push_back(pr);
      }
    }
  }
  long seed = static_cast<long>(m.seed);
  rd.read_int(sec, "measurements", "seed", seed, 0, std::numeric_limits<long>::max(), "an integer seed >= 0");
  m.seed = static_cast<std::uint64_t>(seed);
}
}  // namespace

estimation::EstimatorSettings estimator_settings_from_json(const Json& doc, const std::string& estimator,
                                                           const std::string& source) {
  const auto& names = estimation::estimator_names();
  if (std::find(names.begin(), names.end(), estimator) == names.end()) {
    const std::string hint = did_you_mean(estimator, names);
    throw ConfigError("estimator", estimator, "one of " + join_names(names) + (hint.empty() ? "" : "; " + hint));
  }
  estimation::EstimatorSettings s;
  s.name = estimator;
  if (doc.is_null()) return s;
  std::vector<ConfigIssue> issues;
  Reader rd(source, issues);
  std::vector<std::string> top{"measurements", "wind_preview", "warmup_s"};
  top.insert(top.end(), names.begin(), names.end());
  if (rd.check_keys(doc, "", top)) {
    for (const auto& n : names)
      if (n != estimator && doc.contains(n))
        rd.issue(n, "a section for " + n, "settings of the estimator that runs (" + estimator + "), or no section");
    if (doc.contains(estimator)) read_estimator_section(rd, doc.at(estimator), estimator, s);
    if (doc.contains("measurements")) read_measurements(rd, doc.at("measurements"), s.measurements);
    if (doc.contains("wind_preview")) {
      const Json& v = doc.at("wind_preview");
      const auto& wp = estimation::wind_preview_names();
      const auto it = v.is_string() ? std::find(wp.begin(), wp.end(), v.get<std::string>()) : wp.end();
      if (it == wp.end()) rd.issue("wind_preview", json_text(v), "one of " + join_names(wp));
      else s.wind_preview = static_cast<estimation::WindPreview>(it - wp.begin());
    }
    rd.read(doc, "", "warmup_s", s.warmup_s, 0.0, false, kInf,
            "a warm-up >= 0 s (the controller waits that long for the estimate; 0 = none)");
    if (estimator == "perfect" && s.warmup_s > 0)
      rd.issue("warmup_s", text_of(s.warmup_s), "0 with the perfect estimator (it has nothing to converge)");
  }
  if (estimator == "enkf") {
    if (s.measurements.power && !(s.measurements.power_sigma_w > 0))
      issues.push_back({source + ": measurements.power.sigma_w", text_of(s.measurements.power_sigma_w),
                        "a noise level > 0 W for the enkf (it is the filter's R)"});
    if (s.measurements.rotor_u && !(s.measurements.rotor_u_sigma_ms > 0))
      issues.push_back({source + ": measurements.rotor_u.sigma_ms", text_of(s.measurements.rotor_u_sigma_ms),
                        "a noise level > 0 m/s for the enkf (it is the filter's R)"});
    for (std::size_t i = 0; i < s.measurements.probes.size(); ++i)
      if (!(s.measurements.probes[i].sigma_ms > 0))
        issues.push_back({source + ": measurements.probes[" + std::to_string(i) + "].sigma_ms",
                          text_of(s.measurements.probes[i].sigma_ms), "a noise level > 0 m/s for the enkf (it is the filter's R)"});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return s;
}

estimation::EstimatorSettings load_estimator_settings(const std::string& path, const std::string& estimator) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError("--estimator-config", path, "an existing YAML file");
  Json doc;
  try {
    doc = load_yaml_as_json(path);
  } catch (const ConfigError& e) {
    throw ConfigError("--estimator-config", path, std::string("valid YAML (") + e.what() + ")");
  }
  return estimator_settings_from_json(doc, estimator, path);
}

std::vector<ConfigIssue> check_estimator_settings(const estimation::EstimatorSettings& s, const model::ModelParams& plant) {
  std::vector<ConfigIssue> issues;
  const auto whole = [&](double period, const std::string& key) {
    if (period <= 0) return;
    const double n = period / plant.dt;
    if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n) || std::round(n) < 1)
      issues.push_back({key, text_of(period), "a whole number of the case's time steps (dt_s = " + text_of(plant.dt) + " s)"});
  };
  whole(s.measurements.power_period_s, "measurements.power.period_s");
  whole(s.measurements.rotor_u_period_s, "measurements.rotor_u.period_s");
  for (std::size_t i = 0; i < s.measurements.probes.size(); ++i) {
    const auto& p = s.measurements.probes[i];
    const std::string key = "measurements.probes[" + std::to_string(i) + "]";
    whole(p.period_s, key + ".period_s");
    if (p.x_m < 0 || p.x_m > plant.length_x || p.y_m < 0 || p.y_m > plant.length_y) {
      std::ostringstream at, allowed;  // (streams: GCC 12 warns, wrongly, on "(" + std::string&&)
      at << "(" << p.x_m << ", " << p.y_m << ") m";
      allowed << "a point inside the domain, x in [0, " << plant.length_x << "] m and y in [0, " << plant.length_y << "] m";
      issues.push_back({key, at.str(), allowed.str()});
    }
  }
  return issues;
}

}  // namespace wflab::io
