#include "wflab/sweep/sweep_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/estimator_config.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/io/yaml_tree.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::sweep {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// A file's bytes ("" if it cannot be read: the reader that needs it reports that).
std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}
using Assignments = std::vector<std::pair<std::string, ordered_json>>;

const std::vector<std::string> kTopKeys = {"name", "description", "base_case", "spinup_s", "duration_s", "fixed",
                                           "dimensions", "scenarios"};
const std::vector<std::string> kCaseSections = {"domain", "time", "air", "inflow", "turbine", "turbulence", "solver", "farm"};

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string as_text(const ordered_json& n) { return io::json_text(n); }

// A value as the (key-sorted) JSON of run records.
json plain(const ordered_json& n) { return json::parse(n.dump()); }

std::string first_segment(const std::string& key) { return key.substr(0, key.find('.')); }
bool is_case_field(const std::string& key) {
  return key.find('.') != std::string::npos &&
         std::find(kCaseSections.begin(), kCaseSections.end(), first_segment(key)) != kCaseSections.end();
}
bool is_setting(const std::string& key) { return key.starts_with("settings.") && key.size() > 9; }

// Flattens a controller settings map into dotted keys; lists become comma-separated text.
void flatten_settings(const ordered_json& n, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (n.is_object()) {
    for (const auto& [k, v] : n.items()) flatten_settings(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (n.is_array()) {
    std::string s;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (i) s += ',';
      s += as_text(n[i]);
    }
    out[prefix] = s;
  } else {
    out[prefix] = as_text(n);
  }
}

std::string sanitize(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return r.substr(0, 24);
}

/// The problems of one scenario, each key with the scenario's `where` in front.
struct Problems {
  const std::string& where;
  std::vector<ConfigIssue>& issues;

  void add(const std::string& key, const std::string& value, const std::string& allowed) const {
    issues.push_back({where.empty() ? key : where + ": " + key, value, allowed});
  }
  /// `out` = j if it is a finite number > lo (lo_strict) or >= lo; else a problem.
  void number(const std::string& key, const ordered_json& j, double lo, bool lo_strict, double& out) const {
    if (!j.is_number() || !std::isfinite(j.get<double>()) || (lo_strict ? !(j.get<double>() > lo) : !(j.get<double>() >= lo))) {
      add(key, as_text(j), std::string("a finite number ") + (lo_strict ? "> " : ">= ") + json(lo).dump());
      return;
    }
    out = j.get<double>();
  }
};

/// A scenario's run length: its own or the sweep's duration_s [s] (0: none given), and its inflow
/// scenario's length [s] (0: none), which counts when no duration is given.
struct Lengths {
  double duration_s = 0;
  double inflow_scenario_s = 0;
};

class Resolver {
 public:
  fs::path sweep_dir;
  std::string base_case;  // path as resolved (relative to the cwd)
  double spinup_s = 0, duration_s = 0;

  std::string resolve_path(const std::string& p) const {
    return fs::path(p).is_absolute() ? p : (sweep_dir / p).lexically_normal().string();
  }

  // Resolves one scenario; problems go to `issues` with `where` in front of the key.
  std::optional<ScenarioSpec> resolve(const Assignments& a, const std::string& where, std::vector<ConfigIssue>& issues) const {
    const std::size_t before = issues.size();
    const Problems problems{where, issues};
    ScenarioSpec s;
    Lengths lengths{duration_s, 0};  // the sweep's duration, unless the scenario sets its own
    std::string case_path = base_case;
    const ordered_json* controller_node = nullptr;
    Assignments case_fields;
    for (const auto& [k, v] : a) {
      s.values[k] = plain(v);
      if (k == "case") case_path = resolve_path(as_text(v));
      if (k == "controller") controller_node = &v;
      if (is_case_field(k)) case_fields.emplace_back(k, v);
    }
    s.case_file = case_path;
    const bool have_case = read_plant(case_path, case_fields, s, problems);
    for (const auto& [k, v] : a) {
      if (is_case_field(k) || is_setting(k) || k == "case" || k == "controller") continue;
      read_scenario_key(k, v, case_path, s, lengths, problems);
    }
    // The controller and its settings, built once here so a bad setting fails before anything runs.
    read_controller(a, controller_node, s, problems);
    read_estimator(have_case, s, problems);
    if (have_case) check_against_the_case(case_path, case_fields, lengths, s, problems);
    if (issues.size() > before) return std::nullopt;
    stamp_keys(s);
    return s;
  }

 private:
  /// The plant's case: the case file with the case fields set, through the strict case reader.
  /// False (and its problems) if it cannot be read.
  static bool read_plant(const std::string& case_path, const Assignments& case_fields, ScenarioSpec& s,
                         const Problems& problems) {
    try {
      s.plant = io::load_case_with_fields(case_path, case_fields);
      return true;
    } catch (const ConfigError& err) {
      for (const auto& i : err.issues())
        problems.add(i.key, i.value, i.key == "case" ? i.allowed + " (paths relative to the sweep file)" : i.allowed);
      return false;
    }
  }

  /// One key that is not a case field, a controller setting, `case` or `controller`: one of
  /// scenario_keys() (else a problem with a "did you mean"), read into `s`.
  void read_scenario_key(const std::string& k, const ordered_json& v, const std::string& case_path, ScenarioSpec& s,
                         Lengths& lengths, const Problems& problems) const {
    const auto& allowed = scenario_keys();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      const std::string hint = did_you_mean(k, allowed);
      problems.add(k, as_text(v), "a case field (" + join_names(kCaseSections) + " . KEY) or one of " +
                                      join_names(allowed) + (hint.empty() ? "" : "; " + hint));
      return;
    }
    if (k == "duration_s") {
      problems.number(k, v, 0.0, true, lengths.duration_s);
    } else if (k == "estimator") {
      s.estimator = as_text(v);
      try {
        harness::Estimator check(s.estimator);
      } catch (const ConfigError& err) {
        for (const auto& i : err.issues()) problems.add(k, i.value, i.allowed);
      }
    } else if (k == "estimator_config") {
      if (as_text(v) != "none") s.estimator_config_file = resolve_path(as_text(v));
    } else if (k == "scenario") {
      const std::string name = as_text(v);
      if (name == "none") return;
      const std::string file = (name.find('/') != std::string::npos || name.ends_with(".yaml"))
                                   ? resolve_path(name)
                                   : (fs::path(case_path).parent_path() / "scenarios" / (name + ".yaml")).string();
      try {
        const io::Scenario sc = io::load_scenario_file(file);
        s.inflow_scenario = sc.name;
        s.inflow_scenario_file = file;
        s.scenario_inflow = sc.inflow;
        s.perturb.faults = sc.faults;
        lengths.inflow_scenario_s = sc.duration_s;
      } catch (const ConfigError& err) {
        for (const auto& i : err.issues()) problems.add(k, name, i.key + " = " + i.value + ": " + i.allowed);
      }
    } else if (k == "noise.power_rel_sigma") {
      problems.number(k, v, 0.0, false, s.perturb.power_noise_rel_sigma);
    } else if (k == "noise.seed") {
      if (!v.is_number_integer() || v.get<long long>() < 0) problems.add(k, as_text(v), "an integer >= 0");
      else s.perturb.noise_seed = static_cast<std::uint64_t>(v.get<long long>());
    } else if (k == "limits.yaw_rate_deg_s") {
      problems.number(k, v, 0.0, false, s.perturb.yaw_rate_deg_s);
    } else if (k == "limits.ct_rate_per_step") {
      problems.number(k, v, 0.0, false, s.perturb.ct_rate_per_step);
    } else if (k == "mismatch.force_scale_rel") {
      problems.number(k, v, -1.0, true, s.mismatch.force_scale_rel);
    } else if (k == "mismatch.power_scale_rel") {
      problems.number(k, v, -1.0, true, s.mismatch.power_scale_rel);
    } else if (k == "mismatch.lm_slope_rel") {
      problems.number(k, v, -1.0, false, s.mismatch.lm_slope_rel);
    } else if (k == "mismatch.u_ms_rel") {
      problems.number(k, v, -1.0, true, s.mismatch.u_ms_rel);
    } else if (k == "mismatch.case") {
      if (as_text(v) == "none") return;
      const std::string file = resolve_path(as_text(v));
      try {
        s.mismatch.controller_case = io::load_case_file(file);
        s.mismatch.controller_case_file = file;
      } catch (const ConfigError& err) {
        for (const auto& i : err.issues()) problems.add(k, as_text(v), i.key + " = " + i.value + ": " + i.allowed);
      }
    }
  }

  /// The estimator's settings from its name and estimator_config (in either order), checked
  /// against the case with the scenario's faults.
  static void read_estimator(bool have_case, ScenarioSpec& s, const Problems& problems) {
    try {
      s.estimator_settings = s.estimator_config_file.empty()
                                 ? io::estimator_settings_from_json({}, s.estimator, "estimator")
                                 : io::load_estimator_settings(s.estimator_config_file, s.estimator);
    } catch (const ConfigError& err) {
      for (const auto& i : err.issues()) problems.add("estimator_config", i.value, i.key + ": " + i.allowed);
      return;
    }
    if (!have_case) return;
    for (auto& i : io::check_estimator_settings(s.estimator_settings, s.plant.model))
      problems.add("estimator_config", i.value, i.key + ": " + i.allowed);
    for (auto& i : io::check_faults(s.perturb.faults, s.plant.model.turbines.size(),
                                    s.estimator == "perfect" ? 0 : s.estimator_settings.measurements.probes.size(),
                                    s.plant.model.dt, s.inflow_scenario_file))
      problems.add("scenario", s.inflow_scenario, i.key + " = " + i.value + ": " + i.allowed);
  }

  /// The controller (a name, or name/label/settings) and its settings (also settings.KEY keys).
  static void read_controller(const Assignments& a, const ordered_json* controller_node, ScenarioSpec& s,
                              const Problems& problems) {
    if (!controller_node) {
      problems.add("controller", "", "a controller (one of " + join_names(control::controller_names()) +
                                  ") in fixed, dimensions or every entry of scenarios");
    } else if (controller_node->is_object()) {
      for (const auto& [ck, cv] : controller_node->items()) {
        if (ck == "name") s.controller = as_text(cv);
        else if (ck == "label") s.controller_label = sanitize(as_text(cv));
        else if (ck == "settings") flatten_settings(cv, "", s.settings);
        else problems.add("controller." + ck, as_text(cv), "name, label or settings");
      }
      if (s.controller.empty()) problems.add("controller.name", "", "a controller name (" + join_names(control::controller_names()) + ")");
    } else {
      s.controller = as_text(*controller_node);
    }
    for (const auto& [k, v] : a)
      if (is_setting(k)) s.settings[k.substr(9)] = as_text(v);
    if (s.controller_label.empty()) s.controller_label = sanitize(s.controller);
    if (!s.controller.empty()) {
      control::Settings settings(s.controller);
      for (const auto& [k, v] : s.settings) settings.set(k, v);
      try {
        (void)control::make_controller(s.controller, settings);
      } catch (const ConfigError& err) {
        // An unknown name comes keyed "controller" (the key already), a bad setting by its path.
        for (const auto& i : err.issues()) problems.add(i.key == "controller" ? i.key : "controller setting " + i.key, i.value, i.allowed);
      }
    }
  }

  /// The run length in steps of the case's dt, and what the case rules out: no turbines, an inflow
  /// scenario or a swept constant inflow on a case with a schedule, a controller case of another farm.
  void check_against_the_case(const std::string& case_path, const Assignments& case_fields, Lengths lengths,
                              ScenarioSpec& s, const Problems& problems) const {
    const double dt = s.plant.model.dt;
    try {
      if (lengths.duration_s == 0) lengths.duration_s = lengths.inflow_scenario_s;
      if (lengths.duration_s > 0) s.steps = harness::steps_for(lengths.duration_s, dt, "duration_s");
      else problems.add("duration_s", "", "a run length in seconds > 0: the sweep's duration_s, the scenario's, or its inflow scenario's");
      if (spinup_s > 0) s.spinup_steps = harness::steps_for(spinup_s, dt, "spinup_s");
    } catch (const ConfigError& err) {
      for (const auto& i : err.issues()) problems.add(i.key, i.value, i.allowed);
    }
    if (s.plant.model.turbines.empty()) problems.add("case", case_path, "a case with at least one turbine");
    if (!s.inflow_scenario.empty() && !s.plant.model.inflow_schedule.empty())
      problems.add("scenario", s.inflow_scenario, "a case with a constant inflow (the scenario brings the schedule)");
    // A case's inflow schedule sets the inflow at every time: a sweep value of its constant
    // inflow would run the same flow under another name (docs/cases.md).
    if (!s.plant.model.inflow_schedule.empty())
      for (const auto& [k, v] : case_fields)
        if (k == "inflow.u_ms" || k == "inflow.v_ms")
          problems.add(k, as_text(v), "no " + k + " for a case with inflow.schedule (" + case_path +
                                   "): the schedule sets the inflow at every time, before its first point its first "
                                   "value, so this value would take no effect; sweep the schedule's case files instead");
    if (const auto& cc = s.mismatch.controller_case) {
      const auto& p = s.plant.model;
      if (cc->model.length_x != p.length_x || cc->model.length_y != p.length_y || cc->model.turbines.size() != p.turbines.size())
        problems.add("mismatch.case", s.mismatch.controller_case_file,
              "a case with the plant's domain lengths and number of turbines (its grid resolution may differ: the "
              "estimator interpolates the plant's state onto it)");
    }
  }

  /// The spin-up key (scenarios with the same one share a spin-up) and the fingerprint of
  /// everything that changes the results.
  static void stamp_keys(ScenarioSpec& s) {
    io::CaseConfig spin = s.plant;
    spin.name = "spinup";
    s.spinup_key = hex(io::fingerprint_bytes(io::case_to_yaml(spin) + "\nspinup_steps: " + std::to_string(s.spinup_steps)));
    json canon = {{"plant", io::case_to_yaml(s.plant)}, {"controller", s.controller}, {"settings", s.settings},
                  {"estimator", s.estimator}, {"scenario_file", s.inflow_scenario_file},
                  {"steps", s.steps}, {"spinup_steps", s.spinup_steps},
                  {"noise", {s.perturb.power_noise_rel_sigma, s.perturb.noise_seed}},
                  {"limits", {s.perturb.yaw_rate_deg_s, s.perturb.ct_rate_per_step}},
                  {"mismatch", {s.mismatch.force_scale_rel, s.mismatch.power_scale_rel, s.mismatch.lm_slope_rel, s.mismatch.u_ms_rel,
                                s.mismatch.controller_case ? io::case_to_yaml(*s.mismatch.controller_case) : ""}}};
    json pts = json::array();
    for (const auto& p : s.scenario_inflow.points) pts.push_back({p.t_s, p.u, p.v});
    canon["scenario_inflow"] = pts;
    // Keys added later enter the fingerprint only when used, so older sweeps' rows stay theirs.
    if (!s.estimator_config_file.empty()) canon["estimator_config"] = hex(io::fingerprint_bytes(file_text(s.estimator_config_file)));
    if (!s.perturb.faults.empty()) {
      json fl = json::array();
      for (const auto& f : s.perturb.faults)
        fl.push_back({estimation::to_string(f.kind), f.turbine, f.probe, estimation::to_string(f.sensors), f.from_s, f.to_s});
      canon["faults"] = fl;
    }
    s.fingerprint = hex(io::fingerprint_bytes(canon.dump()));
  }
};

std::vector<ConfigIssue> dedupe(std::vector<ConfigIssue> v) {
  std::vector<ConfigIssue> out;
  std::set<std::string> seen;
  for (auto& i : v)
    if (seen.insert(i.to_string()).second) out.push_back(std::move(i));
  return out;
}
}  // namespace

model::ModelParams Mismatch::apply(const model::ModelParams& plant) const {
  model::ModelParams m = controller_case ? controller_case->model : plant;
  if (controller_case) m.inflow_schedule = plant.inflow_schedule;  // the wind is the wind; its speed seen is u_ms_rel
  m.force_scale *= 1.0 + force_scale_rel;
  m.power_scale *= 1.0 + power_scale_rel;
  m.lm_slope *= 1.0 + lm_slope_rel;
  if (u_ms_rel != 0.0) {
    m.u_inf *= 1.0 + u_ms_rel;
    m.v_inf *= 1.0 + u_ms_rel;
    for (auto& p : m.inflow_schedule.points) p.u *= 1.0 + u_ms_rel, p.v *= 1.0 + u_ms_rel;
  }
  return m;
}

std::vector<std::size_t> SweepPlan::spinup_owners() const {
  std::vector<std::size_t> owners;
  std::set<std::string> seen;
  for (const auto& s : scenarios)
    if (s.spinup_steps > 0 && seen.insert(s.spinup_key).second) owners.push_back(s.index);
  return owners;
}

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = {"case", "controller", "settings.KEY", "scenario", "estimator", "estimator_config", "duration_s",
                                                "noise.power_rel_sigma", "noise.seed", "limits.yaw_rate_deg_s",
                                                "limits.ct_rate_per_step", "mismatch.force_scale_rel",
                                                "mismatch.power_scale_rel", "mismatch.lm_slope_rel", "mismatch.u_ms_rel",
                                                "mismatch.case"};
  return keys;
}

namespace {
SweepPlan read_sweep_file(const std::string& path);
}  // namespace

SweepPlan load_sweep_file(const std::string& path) {
  try {
    return read_sweep_file(path);
  } catch (const ConfigError& e) {  // every problem names the sweep file, as a case file's do
    std::vector<ConfigIssue> issues = e.issues();
    for (auto& i : issues)
      if (!i.key.starts_with(path)) i.key = path + ": " + i.key;
    throw ConfigError(std::move(issues));
  }
}

namespace {
/// The top-level keys that are not the scenarios: every key known, the name, description,
/// base_case (into the resolver) and the durations (into the plan and the resolver).
void read_top_keys(const ordered_json& root, SweepPlan& plan, Resolver& r, std::vector<ConfigIssue>& issues) {
  auto top_number = [&](const char* key, bool required, double& out) {
    if (!root.contains(key)) return;
    const ordered_json& j = root[key];
    if (!j.is_number() || !std::isfinite(j.get<double>()) || j.get<double>() < 0 || (required && j.get<double>() == 0))
      issues.push_back({key, as_text(j), required ? "a duration in seconds > 0" : "a duration in seconds >= 0"});
    else
      out = j.get<double>();
  };
  for (const auto& [k, v] : root.items()) {
    if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end()) {
      const std::string hint = did_you_mean(k, kTopKeys);
      issues.push_back({k, as_text(v), "one of " + join_names(kTopKeys) + (hint.empty() ? "" : "; " + hint)});
    }
  }
  if (root.contains("name")) plan.name = as_text(root["name"]);
  if (root.contains("description")) plan.description = as_text(root["description"]);
  if (!root.contains("base_case") || !root["base_case"].is_string())
    issues.push_back({"base_case", root.contains("base_case") ? as_text(root["base_case"]) : "", "the path of a case file, relative to the sweep file"});
  else r.base_case = r.resolve_path(root["base_case"].get<std::string>());
  top_number("duration_s", false, plan.duration_s);
  top_number("spinup_s", false, plan.spinup_s);
  if (root.contains("duration_s") && plan.duration_s == 0) issues.push_back({"duration_s", "0", "a run length in seconds > 0"});
  r.duration_s = plan.duration_s;
  r.spinup_s = plan.spinup_s;
}

using Dimensions = std::vector<std::pair<std::string, std::vector<ordered_json>>>;

/// What the file lists: the fixed assignments, and either dimensions (their product) or an
/// explicit list of scenarios (nullptr: none).
struct Listing {
  Assignments fixed;
  Dimensions dims;
  const ordered_json* list = nullptr;
};

/// `fixed`, `dimensions` (their keys into plan.dimension_keys) and `scenarios`, with the
/// problems of their shapes.
Listing read_listing(const ordered_json& root, SweepPlan& plan, std::vector<ConfigIssue>& issues) {
  Listing l;
  if (root.contains("fixed")) {
    const ordered_json& f = root["fixed"];
    if (!f.is_object()) issues.push_back({"fixed", as_text(f), "a mapping of key: value"});
    else for (const auto& [k, v] : f.items()) l.fixed.emplace_back(k, v);
  }
  const bool has_d = root.contains("dimensions"), has_list = root.contains("scenarios");
  if (has_d && has_list) issues.push_back({"scenarios", "", "either dimensions (their product) or an explicit list of scenarios, not both"});
  if (!has_d && !has_list) issues.push_back({"dimensions", "", "a mapping of key: [values] (or an explicit list under scenarios)"});
  if (has_d) {
    const ordered_json& d = root["dimensions"];
    if (!d.is_object()) {
      issues.push_back({"dimensions", as_text(d), "a mapping of key: [values, ...]"});
    } else {
      for (const auto& [k, v] : d.items()) {
        if (!v.is_array() || v.empty()) {
          issues.push_back({"dimensions." + k, as_text(v), "a non-empty list of values"});
          continue;
        }
        l.dims.emplace_back(k, std::vector<ordered_json>(v.begin(), v.end()));
        plan.dimension_keys.push_back(k);
      }
    }
  }
  if (has_list) {
    l.list = &root["scenarios"];
    if (!l.list->is_array() || l.list->empty()) issues.push_back({"scenarios", as_text(*l.list), "a non-empty list of mappings"});
  }
  return l;
}

/// The scenarios' assignments, each with its place in the file for the problems.
struct Expansion {
  std::vector<Assignments> all;
  std::vector<std::string> wheres;
};

/// The product of the dimensions (the last one fastest). Each value is resolved alone first
/// (with the first value of every other dimension), so a bad value is named by its place in the
/// file, not by the scenarios it spoils. @throws ConfigError with the problems of those values.
Expansion product_of_dimensions(const Listing& l, const Resolver& r, std::vector<ConfigIssue>& issues) {
  const Dimensions& dims = l.dims;
  for (std::size_t di = 0; di < dims.size(); ++di) {
    for (std::size_t vi = 0; vi < dims[di].second.size(); ++vi) {
      Assignments a = l.fixed;
      for (std::size_t o = 0; o < dims.size(); ++o) a.emplace_back(dims[o].first, o == di ? dims[o].second[vi] : dims[o].second[0]);
      (void)r.resolve(a, "dimensions." + dims[di].first + "[" + std::to_string(vi) + "]", issues);
    }
  }
  if (!issues.empty()) throw ConfigError(dedupe(std::move(issues)));
  Expansion e;
  std::vector<std::size_t> idx(dims.size(), 0);
  for (bool more = true; more;) {
    Assignments a = l.fixed;
    std::string where;
    for (std::size_t o = 0; o < dims.size(); ++o) {
      a.emplace_back(dims[o].first, dims[o].second[idx[o]]);
      where += (o ? ", " : "scenario with ") + dims[o].first + " = " + as_text(dims[o].second[idx[o]]);
    }
    e.all.push_back(a);
    e.wheres.push_back(where);
    more = false;
    for (std::size_t o = dims.size(); o-- > 0;) {
      if (++idx[o] < dims[o].second.size()) { more = true; break; }
      idx[o] = 0;
    }
  }
  return e;
}

/// The explicit list of scenarios, each over the fixed assignments; every key met goes into
/// plan.dimension_keys (first seen first).
Expansion explicit_list(const Listing& l, SweepPlan& plan, std::vector<ConfigIssue>& issues) {
  Expansion e;
  const ordered_json& list = *l.list;
  std::set<std::string> keys;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_object()) {
      issues.push_back({"scenarios[" + std::to_string(i) + "]", as_text(list[i]), "a mapping of key: value"});
      continue;
    }
    Assignments a = l.fixed;
    for (const auto& [k, v] : list[i].items()) {
      a.emplace_back(k, v);
      if (keys.insert(k).second) plan.dimension_keys.push_back(k);
    }
    e.all.push_back(a);
    e.wheres.push_back("scenarios[" + std::to_string(i) + "]");
  }
  return e;
}

/// Every scenario's id (sN_<label>_<fingerprint>) and the plan's fingerprint; a scenario that
/// repeats an earlier one is a problem.
void name_scenarios(SweepPlan& plan, std::vector<ConfigIssue>& issues) {
  const int width = static_cast<int>(std::to_string(plan.scenarios.size() - 1).size());
  std::string all_fp = plan.name;
  std::set<std::string> fps;
  for (auto& s : plan.scenarios) {
    char num[32];
    std::snprintf(num, sizeof num, "s%0*zu", width, s.index);
    s.id = std::string(num) + "_" + s.controller_label + "_" + s.fingerprint.substr(0, 8);
    all_fp += "|" + s.id + ":" + s.fingerprint;
    if (!fps.insert(s.fingerprint).second)
      issues.push_back({"scenario " + s.id, s.values.dump(), "scenarios that differ (this one repeats an earlier scenario)"});
  }
  plan.fingerprint = hex(io::fingerprint_bytes(all_fp));
}

SweepPlan read_sweep_file(const std::string& path) {
  if (!fs::is_regular_file(path)) throw ConfigError(path, "", "no such sweep file (or it cannot be read)");
  const ordered_json root = io::load_yaml_as_json(path);
  if (!root.is_object()) throw ConfigError(path, as_text(root), "a sweep is a mapping with the keys " + join_names(kTopKeys));

  SweepPlan plan;
  plan.file = path;
  plan.name = fs::path(path).stem().string();
  std::vector<ConfigIssue> issues;
  Resolver r;
  r.sweep_dir = fs::path(path).parent_path();
  read_top_keys(root, plan, r, issues);
  const Listing listing = read_listing(root, plan, issues);
  if (!issues.empty()) throw ConfigError(dedupe(std::move(issues)));

  const Expansion e = listing.list ? explicit_list(listing, plan, issues) : product_of_dimensions(listing, r, issues);
  for (std::size_t i = 0; i < e.all.size(); ++i) {
    auto s = r.resolve(e.all[i], e.wheres[i], issues);
    if (!s) continue;
    s->index = plan.scenarios.size();
    plan.scenarios.push_back(std::move(*s));
  }
  if (!issues.empty()) throw ConfigError(dedupe(std::move(issues)));
  name_scenarios(plan, issues);
  if (!issues.empty()) throw ConfigError(dedupe(std::move(issues)));
  return plan;
}
}  // namespace

}  // namespace wflab::sweep
