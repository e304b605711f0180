#include "wflab/io/case_layout.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "wflab/io/case_schema.hpp"
#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::io::detail {

namespace {

std::string written(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

class Reader {
 public:
  Reader(std::vector<ConfigIssue>& issues) : issues_(issues) {}
  bool ok = true;

  void add(const std::string& key, const std::string& value, const std::string& allowed) {
    issues_.push_back({key, value, allowed});
    ok = false;
  }

  void check_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.as<std::string>("");
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      const std::string hint = did_you_mean(k, allowed);
      add(path + "." + k, written(it->second),
          "unknown key" + (hint.empty() ? "" : "; " + hint) + " (allowed: " + join_names(allowed) + ")");
    }
  }

  std::optional<double> real(const YAML::Node& map, const std::string& path, const std::string& key, bool required,
                             const std::string& rule, double lo, bool lo_strict) {
    const YAML::Node n = map[key];
    if (!n) {
      if (required) add(path + "." + key, "", rule + ": required key is missing");
      return std::nullopt;
    }
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    const auto parsed = parse_finite(s);  // the one number rule (core/number.hpp)
    if (!n.IsScalar() || n.Tag() == "!" || !parsed) {
      add(path + "." + key, written(n), rule + ": expected a finite number");
      return std::nullopt;
    }
    const double v = *parsed;
    if (lo_strict ? !(v > lo) : !(v >= lo)) {
      std::ostringstream os;
      os << rule << ": must be " << (lo_strict ? "> " : ">= ") << lo;
      add(path + "." + key, s, os.str());
      return std::nullopt;
    }
    return v;
  }

  std::optional<int> integer(const YAML::Node& map, const std::string& path, const std::string& key,
                             const std::string& rule) {
    const YAML::Node n = map[key];
    if (!n) {
      add(path + "." + key, "", rule + ": required key is missing");
      return std::nullopt;
    }
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    const auto v = parse_integer(s);
    if (!n.IsScalar() || n.Tag() == "!" || !v || *v < 1 || *v > 1000) {
      add(path + "." + key, written(n), rule + ": an integer in [1, 1000]");
      return std::nullopt;
    }
    return static_cast<int>(*v);
  }

 private:
  std::vector<ConfigIssue>& issues_;
};

// A plain (untagged) scalar node holding a number, as if the user had written it.
YAML::Node number(double x) { return YAML::Load(format_real(x)); }
YAML::Node number(long long x) { return YAML::Load(std::to_string(x)); }

const std::vector<std::string> kMarginKeys = {"margin_upstream_D", "margin_downstream_D", "margin_lateral_D", "cell_x_D",
                                              "cell_y_D"};
const std::vector<std::string> kExplicitDomainKeys = {"length_x_m", "length_y_m", "nx", "ny"};

}  // namespace

const std::vector<std::string>& domain_keys_of_both_forms() {
  static const std::vector<std::string> both = [] {
    std::vector<std::string> v = kExplicitDomainKeys;
    v.insert(v.end(), kMarginKeys.begin(), kMarginKeys.end());
    return v;
  }();
  return both;
}

std::string domain_keys_text() {
  return "in domain: " + join_names(kExplicitDomainKeys) + " for an explicit domain, or " + join_names(kMarginKeys) +
         " for a margin domain";
}

void resolve_layout(YAML::Node& root, std::vector<ConfigIssue>& issues) {
  if (!root.IsMap()) return;
  YAML::Node farm = root["farm"];
  YAML::Node domain = root["domain"];
  const YAML::Node turbine = root["turbine"];
  double diameter = 0;
  const bool have_d = turbine && turbine.IsMap() && turbine["diameter_m"] && turbine["diameter_m"].IsScalar() &&
                      YAML::convert<double>::decode(turbine["diameter_m"], diameter) && diameter > 0;

  // A grid farm.
  Reader r(issues);
  const bool margins = domain && domain.IsMap() &&
                       (domain["margin_upstream_D"] || domain["margin_downstream_D"] || domain["margin_lateral_D"] ||
                        domain["cell_x_D"] || domain["cell_y_D"]);
  // A margin domain's keys: a misspelt key is named with the nearest of either form (the case
  // reader checks an explicit domain's, with the same list).
  if (margins) {
    const auto& both = domain_keys_of_both_forms();
    for (auto it = domain.begin(); it != domain.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : "";
      if (k.empty() || std::find(both.begin(), both.end(), k) != both.end()) continue;
      const std::string hint = did_you_mean(k, both);
      r.add("domain." + k, written(it->second),
            "unknown key" + (hint.empty() ? "" : "; " + hint) + " (allowed " + domain_keys_text() + ")");
    }
  }
  if (farm && farm.IsMap() && farm["grid"]) {
    const YAML::Node g = farm["grid"];
    const std::string p = "farm.grid";
    if (farm["turbines"]) {
      r.add("farm.turbines", written(farm["turbines"]), "either farm.turbines (a list) or farm.grid, not both");
    } else if (!g.IsMap()) {
      r.add(p, written(g), "a mapping {rows, columns, spacing_x_D, spacing_y_D, stagger_y_D, origin_x_m, origin_y_m}");
    } else {
      r.check_keys(g, p, {"rows", "columns", "spacing_x_D", "spacing_y_D", "stagger_y_D", "origin_x_m", "origin_y_m"});
      const auto rows = r.integer(g, p, "rows", "turbine rows along x");
      const auto cols = r.integer(g, p, "columns", "turbines per row (along y)");
      const auto sx = r.real(g, p, "spacing_x_D", true, "row spacing in rotor diameters", 0, true);
      const auto sy = r.real(g, p, "spacing_y_D", true, "spacing within a row in rotor diameters", 0, true);
      const auto st = r.real(g, p, "stagger_y_D", false, "stagger of every second row in rotor diameters", -1e300, false);
      std::optional<double> ox, oy;
      if (margins) {
        for (const char* k : {"origin_x_m", "origin_y_m"})
          if (g[k]) r.add(p + "." + k, written(g[k]), "no origin with a margin domain (the margins place the farm)");
        ox = 0.0, oy = 0.0;
      } else {
        ox = r.real(g, p, "origin_x_m", true, "x of the first row [m]", -1e300, false);
        oy = r.real(g, p, "origin_y_m", true, "y of the first row's lowest turbine [m]", -1e300, false);
      }
      if (!have_d) r.add("turbine.diameter_m", "", "a rotor diameter > 0 (the grid's spacings are in diameters)");
      if (r.ok && rows && cols && sx && sy && ox && oy) {
        YAML::Node list(YAML::NodeType::Sequence);
        for (int row = 0; row < *rows; ++row) {
          const double shift = (row % 2 == 1) ? st.value_or(0.0) * diameter : 0.0;
          for (int c = *cols - 1; c >= 0; --c) {  // +y first: the paper's numbering
            YAML::Node t(YAML::NodeType::Map);
            t["x_m"] = number(*ox + row * *sx * diameter);
            t["y_m"] = number(*oy + c * *sy * diameter + shift);
            list.push_back(t);
          }
        }
        farm.remove("grid");
        farm["turbines"] = list;
      }
    }
  }

  // A margin domain.
  if (margins) {
    Reader m(issues);
    const std::string p = "domain";
    for (const char* k : {"length_x_m", "length_y_m", "nx", "ny"})
      if (domain[k]) m.add(p + "." + k, written(domain[k]), "not with margins: the margins and cell sizes derive it");
    const auto up = m.real(domain, p, "margin_upstream_D", true, "distance from the inflow to the first row [D]", 0, true);
    const auto down = m.real(domain, p, "margin_downstream_D", true, "distance from the last row to the outlet [D]", 0, true);
    const auto lat = m.real(domain, p, "margin_lateral_D", true, "distance from the farm to each lateral edge [D]", 0, true);
    const auto cx = m.real(domain, p, "cell_x_D", true, "cell length in x [D]", 0, true);
    const auto cy = m.real(domain, p, "cell_y_D", true, "cell width in y [D]", 0, true);
    if (!have_d) m.add("turbine.diameter_m", "", "a rotor diameter > 0 (the margins are in diameters)");
    YAML::Node list = farm && farm.IsMap() ? farm["turbines"] : YAML::Node();
    std::vector<std::pair<double, double>> xy;
    if (m.ok && list && list.IsSequence()) {
      for (const auto& t : list) {
        double x = 0, y = 0;
        if (!t.IsMap() || !t["x_m"] || !t["y_m"] || !YAML::convert<double>::decode(t["x_m"], x) ||
            !YAML::convert<double>::decode(t["y_m"], y)) {
          m.ok = false;  // the reader reports the turbine
          break;
        }
        xy.emplace_back(x, y);
      }
    }
    if (m.ok && up && down && lat && cx && cy && !xy.empty()) {
      double x0 = xy[0].first, x1 = x0, y0 = xy[0].second, y1 = y0;
      for (const auto& [x, y] : xy) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      const double lx = (*up + *down) * diameter + (x1 - x0);
      const double ly = 2 * *lat * diameter + (y1 - y0);
      const long long nx = static_cast<long long>(std::ceil(lx / (*cx * diameter) - 1e-9)) + 1;
      const long long ny = static_cast<long long>(std::ceil(ly / (*cy * diameter) - 1e-9)) + 1;
      for (std::size_t t = 0; t < xy.size(); ++t) {
        list[t]["x_m"] = number(xy[t].first - x0 + *up * diameter);
        list[t]["y_m"] = number(xy[t].second - y0 + *lat * diameter);
      }
      for (const char* k : {"margin_upstream_D", "margin_downstream_D", "margin_lateral_D", "cell_x_D", "cell_y_D"})
        domain.remove(k);
      domain["length_x_m"] = number(lx);
      domain["length_y_m"] = number(ly);
      domain["nx"] = number(std::min<long long>(nx, 100000000));
      domain["ny"] = number(std::min<long long>(ny, 100000000));
    } else if (m.ok && r.ok && xy.empty() && up) {
      m.add("farm", "", "a farm with at least one turbine (a margin domain is placed around it)");
    }
  }
}

}  // namespace wflab::io::detail
