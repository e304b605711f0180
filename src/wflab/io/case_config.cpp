#include "wflab/io/case_config.hpp"

#include <yaml-cpp/yaml.h>

#include "wflab/io/checkpoint.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "wflab/io/case_checker.hpp"
#include "wflab/io/case_layout.hpp"
#include "wflab/io/case_reader.hpp"
#include "wflab/io/case_schema.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/io/yaml_tree.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::io {

using detail::as_written;
using detail::format_real;
using detail::kind_of;
using detail::value_text;

namespace {

// Issues grouped as the file reads: by top-level key in schema order (unknown top-level keys and
// file-level problems first), turbines by index; stable, so each group keeps its own order.
// A turbine's issue names it as check-config, the outputs and the plots do too: "T7: ..." for
// farm.turbines[6] (the key path counts from 0, the names from 1).
void name_turbines(std::vector<ConfigIssue>& issues) {
  const std::string prefix = "farm.turbines[";
  for (auto& i : issues) {
    if (!i.key.starts_with(prefix)) continue;
    const char* digits = i.key.c_str() + prefix.size();
    char* end = nullptr;
    const long t = std::strtol(digits, &end, 10);
    if (end == digits || *end != ']') continue;
    i.allowed = "T" + std::to_string(t + 1) + ": " + i.allowed;
  }
}

void sort_issues(std::vector<ConfigIssue>& issues) {
  name_turbines(issues);
  const auto& roots = detail::root_keys();
  const auto rank = [&](const std::string& key) {
    const std::string head = key.substr(0, key.find_first_of(".["));
    const auto it = std::find(roots.begin(), roots.end(), head);
    const long root = it == roots.end() ? -1 : static_cast<long>(it - roots.begin());
    long turbine = -1;
    const std::string prefix = "farm.turbines[";
    if (key.starts_with(prefix)) turbine = std::strtol(key.c_str() + prefix.size(), nullptr, 10);
    return std::pair{root, turbine};
  };
  std::stable_sort(issues.begin(), issues.end(), [&](const ConfigIssue& a, const ConfigIssue& b) {
    return rank(a.key) < rank(b.key);
  });
}

std::string yaml_double_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<ConfigIssue> check_case(const CaseConfig& config) {
  auto issues = detail::check_case_values(config, nullptr);
  name_turbines(issues);
  return issues;
}

void validate_case(const CaseConfig& config) {
  auto issues = check_case(config);
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

CaseConfig parse_case_yaml(const std::string& text, const std::string& source_name) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null()) {
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " +
              std::to_string(e.mark.column + 1);
    }
    throw ConfigError(source_name, "", "not valid YAML: " + e.msg + where);
  }
  if (docs.size() > 1) {
    throw ConfigError(
        source_name, "",
        "holds " + std::to_string(docs.size()) + " YAML documents; a case file holds exactly one");
  }
  if (docs.empty() || docs.front().IsNull()) {
    throw ConfigError(source_name, "",
                      "the document is empty; a case needs at least the sections domain, inflow, "
                      "turbine and farm");
  }
  YAML::Node root = docs.front();
  if (!root.IsMap()) {
    throw ConfigError(source_name, as_written(root),
                      "a case is a mapping with the keys " + join_names(detail::root_keys()) +
                          ", got " + kind_of(root));
  }

  detail::CaseRead read;
  std::vector<ConfigIssue> layout_issues;
  try {
    detail::resolve_layout(root, layout_issues);  // grid farms, margin domains -> explicit keys
    if (!layout_issues.empty()) throw ConfigError(std::move(layout_issues));  // the rest would be noise
    read = detail::read_case_tree(root, source_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name, "", std::string("could not be read: ") + e.what());
  }
  auto& issues = read.issues;
  auto more = detail::check_case_values(read.config, &read.provenance);
  issues.insert(issues.end(), std::make_move_iterator(more.begin()),
                std::make_move_iterator(more.end()));
  if (!issues.empty()) {
    sort_issues(issues);
    throw ConfigError(std::move(issues));
  }
  return read.config;
}

Scenario load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "no such scenario file (or it cannot be read)");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", "not valid YAML: " + e.msg + (e.mark.is_null() ? "" : " at line " + std::to_string(e.mark.line + 1)));
  }
  if (!root.IsMap()) throw ConfigError(path, as_written(root), "a scenario is a mapping with name, duration_s and inflow");
  detail::ScenarioRead read = detail::read_scenario_tree(root, path);
  auto issues = read.issues;
  for (auto& i : issues) i.key = path + ": " + i.key;
  if (root["faults"]) {  // io/fault_config.hpp reads them from the JSON tree of the same text
    const auto doc = yaml_to_json(text.str(), path);
    read.scenario.faults = read_faults(doc.at("faults"), path, "faults", issues);
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return read.scenario;
}

CaseConfig load_case_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw ConfigError(path, "", "no such case file");
  if (fs::is_directory(st))
    throw ConfigError(path, "", "is a directory, expected a YAML case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "the case file cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "", "the case file could not be read");
  return parse_case_yaml(text.str(), path);
}

std::string case_to_yaml(const CaseConfig& config) {
  std::string out = "# wflab case, resolved: every parameter written out, defaults included.\n";
  out += "name: " + yaml_double_quoted(config.name) + "\n";
  for (const auto& s : detail::case_sections()) {
    out += std::string(s.name) + ":\n";
    for (const auto& f : detail::case_fields()) {
      if (f.section == s.name)
        out += "  " + std::string(f.key) + ": " + value_text(config, f) + "\n";
    }
    if (s.name == "inflow" && !config.model.inflow_schedule.empty()) {
      out += "  schedule:\n";
      for (const auto& p : config.model.inflow_schedule.points)
        out += "    - {t_s: " + format_real(p.t_s) + ", u_ms: " + format_real(p.u) + ", v_ms: " + format_real(p.v) + "}\n";
    }
  }
  out += "farm:\n";
  if (config.model.turbines.empty()) {
    out += "  turbines: []\n";
  } else {
    out += "  turbines:\n";
    for (const auto& t : config.model.turbines) {
      out += "    - {x_m: " + format_real(t.x) + ", y_m: " + format_real(t.y);
      if (t.diameter) out += ", diameter_m: " + format_real(*t.diameter);
      if (t.force_scale) out += ", force_scale: " + format_real(*t.force_scale);
      if (t.power_scale) out += ", power_scale: " + format_real(*t.power_scale);
      if (t.hub_height) out += ", hub_height_m: " + format_real(*t.hub_height);
      out += "}\n";
    }
  }
  return out;
}

}  // namespace wflab::io

namespace wflab::io {

std::uint64_t physics_fingerprint(const model::ModelParams& params) {
  CaseConfig c;
  c.name = "fingerprint";
  c.model = params;
  // An inflow schedule drives a state but is not part of it: a greedy spin-up's checkpoint
  // starts a run of the same farm under a time-varying inflow.
  c.model.inflow_schedule = {};
  // Hub heights only turn the thrust into the moment proxy: the flow does not see them.
  for (auto& t : c.model.turbines) t.hub_height.reset();
  // Solver settings are not physics (every backend converges to the same state), and the text
  // holds only their defaults. Keys added to the solver section after the fingerprint was
  // defined are left out, so checkpoints written before them stay valid.
  std::string text = case_to_yaml(c);
  for (const auto& f : detail::case_fields()) {
    const bool later_solver_key = f.section == "solver" && (f.key == "krylov_preconditioner" || f.key == "schur_solver");
    if (!later_solver_key && !(f.section == "turbine" && f.key == "hub_height_m")) continue;
    std::string line = "  ";
    line += f.key;
    line += ": ";
    line += value_text(c, f);
    line += '\n';
    if (const auto at = text.find(line); at != std::string::npos) text.erase(at, line.size());
  }
  return fingerprint_bytes(text);
}

}  // namespace wflab::io
