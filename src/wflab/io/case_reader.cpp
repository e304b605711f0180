#include "wflab/io/case_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <utility>

#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/io/case_layout.hpp"
#include "wflab/io/case_schema.hpp"
#include "wflab/io/inflow_schedule.hpp"

namespace wflab::io::detail {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

}  // namespace

std::string as_written(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return is_quoted(n) ? quoted(n.Scalar()) : n.Scalar();
    case YAML::NodeType::Sequence:
    case YAML::NodeType::Map: {
      YAML::Emitter e;
      e.SetMapFormat(YAML::Flow);
      e.SetSeqFormat(YAML::Flow);
      e << n;
      std::string s = e.c_str();
      constexpr std::size_t kMax = 60;
      if (s.size() > kMax) s = s.substr(0, kMax) + "...";
      return s;
    }
    default: return "";
  }
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing";
    default: return is_quoted(n) ? "a string" : "a scalar";
  }
}

namespace {

// Plain scalars and explicit !!int / !!float tags may be numbers; quoted or !!str ones may not.
bool may_be_number(const YAML::Node& n) {
  return n.Tag() == "?" || n.Tag() == "tag:yaml.org,2002:int" ||
         n.Tag() == "tag:yaml.org,2002:float";
}

// A decimal real by the one number rule (core/number.hpp); it also reads "inf"/"nan", which the
// callers reject as non-finite with their own message.
bool parse_real(std::string_view s, double& out) {
  const auto v = parse_double(s);
  if (v) out = *v;
  return v.has_value();
}

bool is_integer_text(std::string_view s) {
  if (s.starts_with('+') || s.starts_with('-')) s.remove_prefix(1);
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

bool is_yaml_special_real(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s == ".inf" || s == "+.inf" || s == "-.inf" || s == ".nan";
}

class CaseReader {
 public:
  explicit CaseReader(std::string source) : source_(std::move(source)) {}

  CaseConfig read(const YAML::Node& root) {
    CaseConfig c;
    c.name = default_name();
    check_keys(root, "", detail::root_keys(), "at the top level");
    if (const YAML::Node n = root["name"]; n) {
      if (auto s = read_string(n, "name", "case name")) c.name = *s;
    }
    for (const auto& s : detail::case_sections()) read_section(root, s, c);
    read_inflow_schedule(root, c);
    read_farm(root, c);
    return c;
  }

  [[nodiscard]] std::vector<ConfigIssue>& issues() { return issues_; }
  [[nodiscard]] const Provenance& provenance() const { return prov_; }

  // A scenario file (io/scenario.hpp): its inflow section is the case file's schedule.
  Scenario read_scenario(const YAML::Node& root) {
    Scenario s;
    s.name = default_name();
    check_keys(root, "", {"name", "description", "duration_s", "inflow", "faults"}, "at the top level of a scenario");
    if (const YAML::Node n = root["name"]; n)
      if (auto v = read_string(n, "name", "scenario name")) s.name = *v;
    if (const YAML::Node n = root["description"]; n)
      if (auto v = read_string(n, "description", "scenario description")) s.description = *v;
    double d = 0;
    if (read_member(root, "", "duration_s", "scenario length [s]", true, d)) {
      if (!(d > 0)) add("duration_s", format_real(d), "scenario length [s]: must be > 0");
      s.duration_s = d;
    }
    const YAML::Node inflow = root["inflow"];
    if (!inflow || !inflow.IsMap()) {
      add("inflow", inflow ? as_written(inflow) : "", "a mapping with schedule (a list of points) or schedule_file");
      return s;
    }
    check_keys(inflow, "inflow", {"schedule", "schedule_file"}, "in inflow");
    if (!inflow["schedule"] && !inflow["schedule_file"]) add("inflow.schedule", "", "required: the scenario's inflow points");
    CaseConfig c;
    read_inflow_schedule(root, c);
    s.inflow = c.model.inflow_schedule;
    for (auto& i : check_inflow_schedule(s.inflow, "inflow.schedule")) issues_.push_back(std::move(i));
    return s;
  }

 private:
  std::string source_;
  std::vector<ConfigIssue> issues_;
  Provenance prov_;

  void add(std::string key, std::string value, std::string allowed) {
    prov_.unusable.insert(key);
    issues_.push_back({std::move(key), std::move(value), std::move(allowed)});
  }

  [[nodiscard]] std::string default_name() const {
    std::string stem = std::filesystem::path(source_).stem().string();
    return stem.empty() ? "unnamed" : stem;
  }

  // Unknown, duplicate and non-scalar keys of a mapping.
  // `suggest` (default: `allowed`) gives the "did you mean"; `allowed_text` (default: `where` and
  // the allowed keys) what the message lists.
  void check_keys(const YAML::Node& map, const std::string& path,
                  const std::vector<std::string>& allowed, const std::string& where,
                  const std::vector<std::string>* suggest = nullptr, const std::string& allowed_text = "") {
    std::set<std::string> seen;
    const std::string full_prefix = path.empty() ? "" : path + ".";
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        add(path.empty() ? source_ : path, as_written(key),
            "a key must be a plain name (allowed " + where + ": " + join_names(allowed) + ")");
        continue;
      }
      const std::string name = key.Scalar();
      const std::string full = full_prefix + name;
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        const std::string hint = did_you_mean(name, suggest ? *suggest : allowed);
        add(full, as_written(it->second),
            "unknown key" + (hint.empty() ? "" : "; " + hint) + " (allowed " +
                (allowed_text.empty() ? where + ": " + join_names(allowed) : allowed_text) + ")");
      } else if (!seen.insert(name).second) {
        add(full, as_written(it->second), "duplicate key: each key may be given only once");
      }
    }
  }

  // Returns true if n holds a usable scalar; otherwise reports why not.
  bool expect_scalar(const YAML::Node& n, const std::string& path, std::string_view what,
                     std::string_view expected) {
    if (n.IsNull()) {
      add(path, "",
          std::string(what) + ": the key has no value; expected " + std::string(expected));
      return false;
    }
    if (!n.IsScalar()) {
      add(path, as_written(n),
          std::string(what) + ": expected " + std::string(expected) + ", got " + kind_of(n));
      return false;
    }
    prov_.written[path] = as_written(n);
    return true;
  }

  std::optional<double> read_real(const YAML::Node& n, const std::string& path,
                                  std::string_view what) {
    if (!expect_scalar(n, path, what, "a number")) return std::nullopt;
    const std::string w = as_written(n);
    if (!may_be_number(n)) {
      add(path, w, std::string(what) + ": expected a number, got a string (remove the quotes)");
      return std::nullopt;
    }
    double v = 0.0;
    if (!parse_real(n.Scalar(), v)) {
      add(path, w,
          std::string(what) + (is_yaml_special_real(n.Scalar()) ? ": must be a finite number"
                                                                : ": expected a number"));
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      add(path, w, std::string(what) + ": must be a finite number");
      return std::nullopt;
    }
    return v;
  }

  std::optional<int> read_int(const YAML::Node& n, const std::string& path, std::string_view what) {
    if (!expect_scalar(n, path, what, "an integer")) return std::nullopt;
    const std::string w = as_written(n);
    if (!may_be_number(n)) {
      add(path, w, std::string(what) + ": expected an integer, got a string (remove the quotes)");
      return std::nullopt;
    }
    std::string_view s = n.Scalar();
    if (!is_integer_text(s)) {
      double v = 0.0;
      if (parse_real(s, v) && std::isfinite(v)) {
        add(path, w,
            std::string(what) + ": expected an integer, got a non-integer number" +
                (v == std::trunc(v) && std::abs(v) < 1e15
                     ? " (write " + std::to_string(static_cast<long long>(v)) + ")"
                     : ""));
      } else {
        add(path, w, std::string(what) + ": expected an integer");
      }
      return std::nullopt;
    }
    const auto v = parse_integer(s);
    if (!v || *v > std::numeric_limits<int>::max() || *v < std::numeric_limits<int>::min()) {
      add(path, w,
          std::string(what) + ": integer out of range (at most " +
              std::to_string(std::numeric_limits<int>::max()) + ")");
      return std::nullopt;
    }
    return static_cast<int>(*v);
  }

  std::optional<bool> read_bool(const YAML::Node& n, const std::string& path,
                                std::string_view what) {
    if (!expect_scalar(n, path, what, "true or false")) return std::nullopt;
    const std::string w = as_written(n);
    const std::string& s = n.Scalar();
    if (!is_quoted(n)) {
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    add(path, w,
        std::string(what) + ": expected true or false" +
            (is_quoted(n) ? ", got a string (remove the quotes)" : ""));
    return std::nullopt;
  }

  std::optional<std::string> read_string(const YAML::Node& n, const std::string& path,
                                         std::string_view what) {
    if (!expect_scalar(n, path, what, "a string")) return std::nullopt;
    return n.Scalar();
  }

  // Reads one row into its member (a class member, not a local class: local classes cannot hold templates).
  struct FieldReader {
    CaseReader& r;
    const YAML::Node& n;
    const std::string& path;
    const FieldSpec& f;
    CaseConfig& c;
    void operator()(double model::ModelParams::*p) const {
      if (auto v = r.read_real(n, path, f.what)) c.model.*p = *v;
    }
    void operator()(int model::ModelParams::*p) const {
      if (auto v = r.read_int(n, path, f.what)) c.model.*p = *v;
    }
    void operator()(bool model::ModelParams::*p) const {
      if (auto v = r.read_bool(n, path, f.what)) c.model.*p = *v;
    }
    void operator()(double solver::SolverOptions::*p) const {
      if (auto v = r.read_real(n, path, f.what)) c.solver.*p = *v;
    }
    void operator()(int solver::SolverOptions::*p) const {
      if (auto v = r.read_int(n, path, f.what)) c.solver.*p = *v;
    }
    template <detail::NamedEnum E>
    void operator()(E solver::SolverOptions::*p) const {
      const auto s = r.read_string(n, path, f.what);
      if (!s) return;
      if (const auto k = detail::enum_from_name<E>(*s)) {
        c.solver.*p = *k;
        return;
      }
      const std::string hint = did_you_mean(*s, f.names());
      std::string allowed(f.what);
      allowed += ": one of ";
      allowed += join_names(f.names());
      if (!hint.empty()) {
        allowed += "; ";
        allowed += hint;
      }
      r.add(path, as_written(n), allowed);
    }
  };

  void read_field(const YAML::Node& n, const FieldSpec& f, CaseConfig& c) {
    const std::string path = f.path();
    std::visit(FieldReader{*this, n, path, f, c}, f.member);
  }

  void mark_section_unusable(std::string_view section) {
    for (const auto& f : detail::case_fields()) {
      if (f.section == section) prov_.unusable.insert(f.path());
    }
  }

  [[nodiscard]] static std::string required_keys(std::string_view section) {
    std::vector<std::string> keys;
    for (const auto& f : detail::case_fields()) {
      if (f.section == section && f.required) keys.emplace_back(f.key);
    }
    return join_names(keys);
  }

  void read_section(const YAML::Node& root, const detail::SectionSpec& s, CaseConfig& c) {
    const std::string name(s.name);
    const YAML::Node node = root[name];
    const std::vector<std::string> keys = detail::section_keys(s.name);
    if (!node) {
      if (detail::section_required(s.name)) {
        add(name, "",
            "required section (" + std::string(s.what) + ") is missing; it needs " +
                required_keys(s.name));
      }
      mark_section_unusable(s.name);
      return;
    }
    if (!node.IsMap()) {
      add(name, as_written(node),
          std::string(s.what) + ": expected a mapping with keys " + join_names(keys) + ", got " +
              kind_of(node));
      mark_section_unusable(s.name);
      return;
    }
    std::vector<std::string> allowed = keys;
    if (s.name == "inflow") allowed.insert(allowed.end(), {"schedule", "schedule_file"});  // not scalars: read_inflow_schedule
    if (s.name == "domain")  // a misspelt margin key is one of the margin domain's
      check_keys(node, name, allowed, "in " + name, &detail::domain_keys_of_both_forms(), detail::domain_keys_text());
    else
      check_keys(node, name, allowed, "in " + name);
    for (const auto& f : detail::case_fields()) {
      if (f.section != s.name) continue;
      const YAML::Node v = node[std::string(f.key)];
      if (!v) {
        if (f.required) add(f.path(), "", std::string(f.what) + ": required key is missing");
        continue;
      }
      read_field(v, f, c);
    }
  }

  // inflow.schedule: [{t_s, u_ms, v_ms} or {t_s, speed_ms, direction_deg}, ...], or
  // inflow.schedule_file: a CSV (io/inflow_schedule.hpp), relative to the case file's folder.
  void read_inflow_schedule(const YAML::Node& root, CaseConfig& c) {
    const YAML::Node inflow = root["inflow"];
    if (!inflow || !inflow.IsMap()) return;
    const YAML::Node list = inflow["schedule"];
    const YAML::Node file = inflow["schedule_file"];
    const std::string what = "the inflow schedule, a list of {t_s, u_ms, v_ms} or {t_s, speed_ms, direction_deg}";
    if (list && file) {
      add("inflow.schedule_file", as_written(file), "either inflow.schedule or inflow.schedule_file, not both");
      return;
    }
    if (file) {
      const auto path = read_string(file, "inflow.schedule_file", "inflow schedule CSV file");
      if (!path) return;
      std::filesystem::path p(*path);
      if (p.is_relative()) p = std::filesystem::path(source_).parent_path() / p;
      try {
        c.model.inflow_schedule = read_inflow_csv(p.string(), "inflow.schedule_file");
      } catch (const ConfigError& e) {
        for (const auto& i : e.issues()) add(i.key, i.value, i.allowed);
      }
      return;
    }
    if (!list) return;
    if (!list.IsSequence() || list.size() == 0) {
      add("inflow.schedule", as_written(list), what + " with at least one point");
      return;
    }
    for (std::size_t r = 0; r < list.size(); ++r) {
      const YAML::Node e = list[r];
      const std::string path = "inflow.schedule[" + std::to_string(r) + "]";
      if (!e.IsMap()) {
        add(path, as_written(e), "a point {t_s, u_ms, v_ms} or {t_s, speed_ms, direction_deg}, got " + kind_of(e));
        continue;
      }
      const bool polar = e["speed_ms"] || e["direction_deg"];
      check_keys(e, path, polar ? std::vector<std::string>{"t_s", "speed_ms", "direction_deg"}
                                : std::vector<std::string>{"t_s", "u_ms", "v_ms"},
                 "in an inflow point");
      double t = 0, a = 0, b = 0;
      bool ok = read_member(e, path, "t_s", "time [s]", true, t);
      if (polar) {
        ok = read_member(e, path, "speed_ms", "wind speed [m/s]", true, a) && ok;
        ok = read_member(e, path, "direction_deg", "wind direction [deg]", false, b) && ok;
        if (!ok) continue;
        if (!(a > 0)) {
          add(path + ".speed_ms", format_real(a), "a wind speed > 0 m/s");
          continue;
        }
        if (std::abs(b) > kMaxInflowDirectionDeg) {
          add(path + ".direction_deg", format_real(b),
              "a direction within +-" + format_real(kMaxInflowDirectionDeg) + " deg (the lateral boundaries are open, spec §10)");
          continue;
        }
        c.model.inflow_schedule.points.push_back(inflow_point_from_speed(t, a, b));
      } else {
        ok = read_member(e, path, "u_ms", "inflow u [m/s]", true, a) && ok;
        ok = read_member(e, path, "v_ms", "inflow v [m/s]", false, b) && ok;
        if (ok) c.model.inflow_schedule.points.push_back({t, a, b});
      }
    }
  }

  // A real member of a mapping; false (and an issue, if required) when missing or malformed.
  bool read_member(const YAML::Node& map, const std::string& path, const std::string& key, std::string_view what,
                   bool required, double& out) {
    const YAML::Node n = map[key];
    const std::string full = path.empty() ? key : path + "." + key;
    if (!n) {
      if (required) add(full, "", std::string(what) + ": required key is missing");
      return !required;
    }
    if (auto v = read_real(n, full, what)) {
      out = *v;
      return true;
    }
    return false;
  }

  void read_farm(const YAML::Node& root, CaseConfig& c) {
    const std::string list_key = "farm.turbines";
    const std::string list_what = "the list of turbines, one {x_m: .., y_m: ..} each ([] for none)";
    const YAML::Node farm = root["farm"];
    if (!farm) {
      add("farm", "", "required section (wind farm) is missing; it needs turbines: " + list_what);
      prov_.unusable.insert(list_key);
      return;
    }
    if (!farm.IsMap()) {
      add("farm", as_written(farm),
          "wind farm: expected a mapping with key turbines, got " + kind_of(farm));
      prov_.unusable.insert(list_key);
      return;
    }
    check_keys(farm, "farm", {"turbines"}, "in farm");
    const YAML::Node list = farm["turbines"];
    if (!list) {
      add(list_key, "", "required key is missing: " + list_what);
      return;
    }
    if (!list.IsSequence()) {
      add(list_key, as_written(list),
          (list.IsNull() ? std::string("the key has no value; expected ")
                         : std::string("expected ")) +
              list_what + (list.IsNull() ? "" : ", got " + kind_of(list)));
      return;
    }
    for (std::size_t t = 0; t < list.size(); ++t) {
      const YAML::Node entry = list[t];
      const std::string path = turbine_path(t);
      model::TurbinePosition pos;
      if (!entry.IsMap()) {
        add(path, as_written(entry),
            "a turbine: expected a mapping {x_m: .., y_m: ..}, got " + kind_of(entry));
        prov_.unusable.insert(path + ".x_m");
        prov_.unusable.insert(path + ".y_m");
      } else {
        check_keys(entry, path, detail::turbine_keys(), "in a turbine");
        read_coordinate(entry, path + ".x_m", "turbine x position [m]", pos.x);
        read_coordinate(entry, path + ".y_m", "turbine y position [m]", pos.y);
        // This rotor's own D, c_f, c_p, hub height (optional; the turbine section's otherwise).
        const std::pair<const char*, std::optional<double>*> own[] = {{"diameter_m", &pos.diameter},
                                                                      {"force_scale", &pos.force_scale},
                                                                      {"power_scale", &pos.power_scale},
                                                                      {"hub_height_m", &pos.hub_height}};
        for (const auto& [key, slot] : own) {
          const std::string k = path + "." + key;
          if (const YAML::Node n = entry[key]) {
            if (auto v = read_real(n, k, "this turbine's own value")) {
              if (*v > 0.0) *slot = *v;
              else add(k, as_written(n), "this turbine's own value: must be > 0");
            }
          }
        }
      }
      c.model.turbines.push_back(pos);
    }
  }

  void read_coordinate(const YAML::Node& entry, const std::string& path, std::string_view what,
                       double& out) {
    const std::string key = path.substr(path.rfind('.') + 1);
    const YAML::Node n = entry[key];
    if (!n) {
      add(path, "", std::string(what) + ": required key is missing");
      return;
    }
    if (auto v = read_real(n, path, what)) out = *v;
  }
};

}  // namespace

CaseRead read_case_tree(const YAML::Node& root, const std::string& source) {
  CaseReader reader(source);
  CaseConfig config = reader.read(root);
  return {std::move(config), std::move(reader.issues()), reader.provenance()};
}

ScenarioRead read_scenario_tree(const YAML::Node& root, const std::string& source) {
  CaseReader reader(source);
  Scenario s = reader.read_scenario(root);
  return {std::move(s), std::move(reader.issues())};
}

}  // namespace wflab::io::detail
