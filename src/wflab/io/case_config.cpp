#include "wflab/io/case_config.hpp"

#include <yaml-cpp/yaml.h>

#include "wflab/io/checkpoint.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "wflab/io/case_layout.hpp"
#include "wflab/io/case_schema.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/inflow_schedule.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/io/yaml_tree.hpp"
#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

namespace wflab::io {

using detail::FieldKind;
using detail::FieldSpec;
using detail::format_real;
using solver::LinearSolverKind;

namespace {

// Grid and layout index with int and the system has about 3*nx*ny unknowns; far beyond any
// 2-D wind-farm case, and it keeps the validation's own Grid small.
constexpr long long kMaxCells = 10'000'000;

// Derived quantities (dx, allowed ranges) in messages: 6 significant digits are plenty.
std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

std::string turbine_path(std::size_t t) { return "farm.turbines[" + std::to_string(t) + "]"; }
// The key path and the name check-config, the outputs and the plots use (T1 is farm.turbines[0]).
std::string turbine_name(std::size_t t) { return turbine_path(t) + " (T" + std::to_string(t + 1) + ")"; }

std::string with_reason(const FieldSpec& f, const std::string& rule) {
  std::string s(f.what);
  s += ' ';
  s += rule;
  if (!f.why.empty()) {
    s += " (";
    s += f.why;
    s += ')';
  }
  return s;
}

// The numeric value of a real or integer row; nullopt for booleans and enums.
struct NumericValue {
  const CaseConfig& c;
  std::optional<double> operator()(double model::ModelParams::*p) const { return c.model.*p; }
  std::optional<double> operator()(int model::ModelParams::*p) const { return c.model.*p; }
  std::optional<double> operator()(bool model::ModelParams::*) const { return std::nullopt; }
  std::optional<double> operator()(double solver::SolverOptions::*p) const { return c.solver.*p; }
  std::optional<double> operator()(int solver::SolverOptions::*p) const { return c.solver.*p; }
  template <detail::NamedEnum E>
  std::optional<double> operator()(E solver::SolverOptions::*) const {
    return std::nullopt;
  }
};

std::optional<double> numeric_value(const CaseConfig& c, const FieldSpec& f) {
  return std::visit(NumericValue{c}, f.member);
}

// The value of any row as the YAML writer spells it.
struct ValueText {
  const CaseConfig& c;
  std::string operator()(double model::ModelParams::*p) const { return format_real(c.model.*p); }
  std::string operator()(int model::ModelParams::*p) const { return std::to_string(c.model.*p); }
  std::string operator()(bool model::ModelParams::*p) const {
    return c.model.*p ? "true" : "false";
  }
  std::string operator()(double solver::SolverOptions::*p) const {
    return format_real(c.solver.*p);
  }
  std::string operator()(int solver::SolverOptions::*p) const {
    return std::to_string(c.solver.*p);
  }
  template <detail::NamedEnum E>
  std::string operator()(E solver::SolverOptions::*p) const {
    return std::string(to_string(c.solver.*p));
  }
};

std::string value_text(const CaseConfig& c, const FieldSpec& f) {
  return std::visit(ValueText{c}, f.member);
}

// The number held by an enum row (to name a value cast from an out-of-range integer).
struct EnumNumber {
  const CaseConfig& c;
  template <typename T, typename S>
  std::string operator()(T S::*p) const {
    if constexpr (detail::NamedEnum<T>)
      return std::to_string(static_cast<int>(c.solver.*p));
    else
      return "";
  }
};

std::string enum_number(const CaseConfig& c, const FieldSpec& f) {
  return std::visit(EnumNumber{c}, f.member);
}

// What the YAML reader learnt besides the values: each scalar's text as written (so messages
// quote the user's spelling), and the keys whose value could not be used (missing, wrong type,
// duplicate). The value checks skip those: the problem is reported already, and the default
// standing in for it must not be judged.
struct Provenance {
  std::map<std::string, std::string> written;
  std::set<std::string> unusable;
};

// ---------------------------------------------------------------------------------------------
// Rules on the typed values (check_case), shared by the YAML path.

class CaseChecker {
 public:
  CaseChecker(const CaseConfig& c, const Provenance* prov) : c_(c), prov_(prov) {}

  std::vector<ConfigIssue> run() {
    if (usable("name") && c_.name.empty()) add("name", "\"\"", "case name: must not be empty");
    check_fields();
    check_ramp();
    check_grid_size();
    check_turbines();
    for (auto& i : check_inflow_schedule(c_.model.inflow_schedule, "inflow.schedule")) issues_.push_back(std::move(i));
    return std::move(issues_);
  }

 private:
  const CaseConfig& c_;
  const Provenance* prov_;
  std::vector<ConfigIssue> issues_;
  std::set<std::string> good_;  // rows that passed their own checks

  [[nodiscard]] bool usable(const std::string& key) const {
    return prov_ == nullptr || prov_->unusable.count(key) == 0;
  }
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const {
    if (prov_ != nullptr) {
      const auto it = prov_->written.find(key);
      if (it != prov_->written.end()) return it->second;
    }
    return fallback;
  }
  [[nodiscard]] bool good(const std::string& key) const { return good_.count(key) != 0; }
  void add(std::string key, std::string value, std::string allowed) {
    issues_.push_back({std::move(key), std::move(value), std::move(allowed)});
  }

  void check_fields() {
    for (const auto& f : detail::case_fields()) {
      const std::string path = f.path();
      if (!usable(path)) continue;
      const auto v = numeric_value(c_, f);
      if (!v) {
        // A typed config can hold an enum value cast from an out-of-range integer.
        if (f.kind() == FieldKind::name && value_text(c_, f).empty()) {
          add(path, enum_number(c_, f), "one of " + join_names(f.names()));
          continue;
        }
        good_.insert(path);
        continue;
      }
      if (!std::isfinite(*v)) {
        add(path, text(path, value_text(c_, f)), std::string(f.what) + ": must be a finite number");
      } else if (!detail::within_bounds(f, *v)) {
        add(path, text(path, value_text(c_, f)), with_reason(f, detail::bound_text(f)));
      } else {
        good_.insert(path);
      }
    }
  }

  void check_ramp() {
    const std::string lo = "turbulence.d_lower_m";
    const std::string hi = "turbulence.d_upper_m";
    if (!good(lo) || !good(hi) || c_.model.d_lower < c_.model.d_upper) return;
    add(lo, text(lo, format_real(c_.model.d_lower)),
        "start of the mixing-length ramp must be below turbulence.d_upper_m = " +
            text(hi, format_real(c_.model.d_upper)) + " m");
    good_.erase(lo);
    good_.erase(hi);
  }

  void check_grid_size() {
    if (!good("domain.nx") || !good("domain.ny")) return;
    const long long cells = static_cast<long long>(c_.model.nx) * c_.model.ny;
    if (cells <= kMaxCells) return;
    add("domain",
        "nx = " + text("domain.nx", std::to_string(c_.model.nx)) +
            ", ny = " + text("domain.ny", std::to_string(c_.model.ny)),
        "grid too large: nx*ny = " + std::to_string(cells) + " grid points, at most " +
            std::to_string(kMaxCells) + " are supported");
    good_.erase("domain.nx");
    good_.erase("domain.ny");
  }

  void check_turbines() {
    const auto& m = c_.model;
    const auto& ts = m.turbines;
    if (!usable("farm.turbines")) return;
    const bool grid_ok = good("domain.length_x_m") && good("domain.length_y_m") &&
                         good("domain.nx") && good("domain.ny");
    std::optional<model::Grid> grid_if;
    if (grid_ok) grid_if.emplace(m.length_x, m.length_y, m.nx, m.ny);
    std::vector<bool> placed(ts.size(), false);
    for (std::size_t t = 0; t < ts.size(); ++t) {
      // Outside the domain: the range where the rotor's cells fit too, when the grid is known
      // (the range a second attempt would meet).
      std::optional<std::pair<double, double>> x_fit, y_fit;
      if (grid_if) {
        x_fit = column_range(*grid_if);
        const std::string dkey = ts[t].diameter ? turbine_path(t) + ".diameter_m" : "turbine.diameter_m";
        if (good(dkey) || (ts[t].diameter && usable(dkey))) y_fit = row_range(*grid_if, m.diameter_of(t));
      }
      const bool x_ok = check_coordinate(t, ".x_m", ts[t].x, "domain.length_x_m", m.length_x, "Lx", x_fit);
      const bool y_ok = check_coordinate(t, ".y_m", ts[t].y, "domain.length_y_m", m.length_y, "Ly", y_fit);
      placed[t] = x_ok && y_ok;
    }

    if (!grid_ok || !good("turbine.diameter_m") || ts.empty()) return;

    const model::Grid& grid = *grid_if;
    std::set<std::string> too_small;
    for (std::size_t t = 0; t < ts.size(); ++t) {
      const double d = m.diameter_of(t);
      const std::string key = ts[t].diameter ? turbine_path(t) + ".diameter_m" : "turbine.diameter_m";
      if (d < grid.dy() && too_small.insert(key).second) {
        const auto ny_needed = static_cast<long long>(std::ceil(m.length_y / d)) + 1;
        add(key, text(key, format_real(d)),
            "rotor diameter D = " + fmt(d) + " m covers less than one cell (dy = " + fmt(grid.dy()) +
                " m): refine ny to at least " + std::to_string(ny_needed) + " or use a larger diameter");
      }
    }

    std::vector<std::pair<std::size_t, model::RotorCells>> fitted;
    for (std::size_t t = 0; t < ts.size(); ++t) {
      if (!placed[t]) continue;
      const double d = m.diameter_of(t);
      const auto cells = model::locate_rotor(grid, ts[t], d);
      const bool col_ok = check_column(t, grid, cells);
      const bool rows_ok = check_rows(t, grid, cells, d);
      if (col_ok && rows_ok) fitted.emplace_back(t, cells);
    }
    check_overlaps(fitted);
  }

  // Where a rotor's u column fits the equations: i_t = argmin |X_i - x| with ties to the smaller
  // i: i_t >= 3 <=> x > 1.5 dx and i_t <= nx - 3 <=> x <= (nx - 3.5) dx.
  static std::pair<double, double> column_range(const model::Grid& grid) {
    return {1.5 * grid.dx(), (grid.nx() - 3.5) * grid.dx()};
  }
  // Where a rotor of diameter d fits the rows: J_lo >= 2 <=> y - D/2 > 0.5 dy; J_hi <= ny - 2 <=>
  // y + D/2 <= (ny - 2.5) dy (ties to the smaller index). Empty (lo >= hi) when none does.
  static std::pair<double, double> row_range(const model::Grid& grid, double d) {
    return {0.5 * grid.dy() + d / 2, (grid.ny() - 2.5) * grid.dy() - d / 2};
  }

  // Finite and inside [0, L]; reports and returns false otherwise (with `fit`, the range where
  // its cells also fit, see column_range/row_range).
  bool check_coordinate(std::size_t t, const char* suffix, double value,
                        const std::string& length_key, double length, const char* length_symbol,
                        const std::optional<std::pair<double, double>>& fit) {
    const std::string key = turbine_path(t) + suffix;
    if (!usable(key)) return false;
    const std::string written = text(key, format_real(value));
    const std::string axis = suffix[1] == 'x' ? "x" : "y";
    if (!std::isfinite(value)) {
      add(key, written, "turbine " + axis + " position [m]: must be a finite number");
      return false;
    }
    if (!good(length_key)) return false;
    if (value < 0.0 || value > length) {
      std::string where = "turbine " + axis + " position is outside the domain [0, " + fmt(length) + "] m (" +
                          length_symbol + " = " + length_key + ")";
      if (fit && fit->first < fit->second)
        where += "; with its cells inside the equations on this grid, " + axis + "_m must be in (" + fmt(fit->first) +
                 ", " + fmt(fit->second) + "] m";
      add(key, written, where);
      return false;
    }
    return true;
  }

  bool check_column(std::size_t t, const model::Grid& grid, const model::RotorCells& cells) {
    const int nx = grid.nx();
    if (cells.column >= 3 && cells.column + 2 <= nx - 1) return true;
    const std::string key = turbine_path(t) + ".x_m";
    const auto [lo, hi] = column_range(grid);
    add(key, text(key, format_real(c_.model.turbines[t].x)),
        "the rotor is too close to the " + std::string(cells.column < 3 ? "inflow edge (x = 0)" : "outlet edge (x = Lx)") +
            " for its cells: x_m must be in (" + fmt(lo) + ", " + fmt(hi) + "] m on this grid (dx = " + fmt(grid.dx()) +
            " m), so that the grid column its thrust acts on and the two after it, where its lateral force acts, "
            "are inside the equations (turbine column i_t = " + std::to_string(cells.column) + " must be in 3.." +
            std::to_string(nx - 3) + ")");
    return false;
  }

  bool check_rows(std::size_t t, const model::Grid& grid, const model::RotorCells& cells,
                  double d) {
    const int ny = grid.ny();
    if (cells.j_lo >= 2 && cells.j_hi + 1 <= ny - 1) return true;
    const std::string key = turbine_path(t) + ".y_m";
    const auto [lo, hi] = row_range(grid, d);
    std::string where = lo < hi ? "y_m must be in (" + fmt(lo) + ", " + fmt(hi) +
                                      "] m for D = " + fmt(d) +
                                      " m on this grid (dy = " + fmt(grid.dy()) + " m)"
                                : "no y fits: the rotor (D = " + fmt(d) +
                                      " m) is too large for this grid; increase length_y_m or ny";
    add(key, text(key, format_real(c_.model.turbines[t].y)),
        "the rotor's cells reach the " + std::string(cells.j_lo < 2 ? "lower edge (y = 0)" : "upper edge (y = Ly)") +
            ", where the lateral boundary conditions are: " + where +
            " (its cell rows J_lo..J_hi = " + std::to_string(cells.j_lo) + ".." + std::to_string(cells.j_hi) +
            " must satisfy J_lo >= 2 and J_hi + 1 <= ny-1 = " + std::to_string(ny - 1) + ")");
    return false;
  }

  static bool overlap(int a_lo, int a_hi, int b_lo, int b_hi) {
    return a_lo <= a_hi && b_lo <= b_hi && a_lo <= b_hi && b_lo <= a_hi;
  }
  static std::string range(int lo, int hi) {
    return std::to_string(lo) + ".." + std::to_string(hi);
  }

  void check_overlaps(const std::vector<std::pair<std::size_t, model::RotorCells>>& fitted) {
    for (std::size_t ib = 0; ib < fitted.size(); ++ib) {
      for (std::size_t ia = 0; ia < ib; ++ia) {
        const auto& [ta, a] = fitted[ia];
        const auto& [tb, b] = fitted[ib];
        std::string shared;
        if (a.column == b.column && overlap(a.j_lo, a.j_hi, b.j_lo, b.j_hi)) {
          shared = "both apply thrust to u column " + std::to_string(a.column) +
                   " with rotor rows " + range(a.j_lo, a.j_hi) + " and " + range(b.j_lo, b.j_hi);
        } else if (std::abs(a.column - b.column) <= 2 &&
                   overlap(a.j_lo + 1, a.j_hi, b.j_lo + 1, b.j_hi)) {
          shared = "their lateral forces share cells: v columns " + range(a.column, a.column + 2) +
                   " and " + range(b.column, b.column + 2) + ", rows " + range(a.j_lo + 1, a.j_hi) +
                   " and " + range(b.j_lo + 1, b.j_hi);
        }
        if (shared.empty()) continue;
        add(turbine_path(tb), position_text(tb),
            "shares forcing cells with " + turbine_name(ta) + " = " + position_text(ta) + ": " +
                shared +
                "; the later turbine would overwrite the earlier one's forcing: move them apart or "
                "refine "
                "the grid");
      }
    }
  }

  [[nodiscard]] std::string position_text(std::size_t t) const {
    const auto& p = c_.model.turbines[t];
    const std::string k = turbine_path(t);
    return "{x_m: " + text(k + ".x_m", format_real(p.x)) +
           ", y_m: " + text(k + ".y_m", format_real(p.y)) + "}";
  }
};

// ---------------------------------------------------------------------------------------------
// YAML -> CaseConfig

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

// Plain scalars and explicit !!int / !!float tags may be numbers; quoted or !!str ones may not.
bool may_be_number(const YAML::Node& n) {
  return n.Tag() == "?" || n.Tag() == "tag:yaml.org,2002:int" ||
         n.Tag() == "tag:yaml.org,2002:float";
}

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
  auto issues = CaseChecker(config, nullptr).run();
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

  CaseReader reader(source_name);
  CaseConfig config;
  std::vector<ConfigIssue> layout_issues;
  try {
    detail::resolve_layout(root, layout_issues);  // grid farms, margin domains -> explicit keys
    if (!layout_issues.empty()) throw ConfigError(std::move(layout_issues));  // the rest would be noise
    config = reader.read(root);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name, "", std::string("could not be read: ") + e.what());
  }
  auto& issues = reader.issues();
  auto more = CaseChecker(config, &reader.provenance()).run();
  issues.insert(issues.end(), std::make_move_iterator(more.begin()),
                std::make_move_iterator(more.end()));
  if (!issues.empty()) {
    sort_issues(issues);
    throw ConfigError(std::move(issues));
  }
  return config;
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
  CaseReader reader(path);
  Scenario s = reader.read_scenario(root);
  auto issues = reader.issues();
  for (auto& i : issues) i.key = path + ": " + i.key;
  if (root["faults"]) {
    const auto doc = yaml_to_json(text.str(), path);
    s.faults = read_faults(doc.at("faults"), path, "faults", issues);
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return s;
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
