#include "wflab/io/case_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "wflab/core/number.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/io/inflow_schedule.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

namespace wflab::io::detail {

std::string turbine_path(std::size_t t) { return "farm.turbines[" + std::to_string(t) + "]"; }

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

}  // namespace

std::string value_text(const CaseConfig& c, const FieldSpec& f) {
  return std::visit(ValueText{c}, f.member);
}

std::vector<ConfigIssue> check_case_values(const CaseConfig& c, const Provenance* prov) { return CaseChecker(c, prov).run(); }

}  // namespace wflab::io::detail
