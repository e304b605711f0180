#include "wflab/io/case_schema.hpp"

#include <charconv>
#include <cmath>

namespace wflab::io::detail {

using model::ModelParams;
using solver::SolverOptions;

namespace {
struct KindOf {
  FieldKind operator()(double ModelParams::*) const { return FieldKind::real; }
  FieldKind operator()(int ModelParams::*) const { return FieldKind::integer; }
  FieldKind operator()(bool ModelParams::*) const { return FieldKind::boolean; }
  FieldKind operator()(double SolverOptions::*) const { return FieldKind::real; }
  FieldKind operator()(int SolverOptions::*) const { return FieldKind::integer; }
  template <NamedEnum E>
  FieldKind operator()(E SolverOptions::*) const {
    return FieldKind::name;
  }
};

}  // namespace

FieldKind FieldSpec::kind() const {
  return std::visit(KindOf{}, member);
}

namespace {
const std::vector<std::string> kNoNames;
struct NamesOf {
  template <typename T, typename S>
  const std::vector<std::string>& operator()(T S::*) const {
    if constexpr (NamedEnum<T>)
      return enum_names(T{});
    else
      return kNoNames;
  }
};
}  // namespace

const std::vector<std::string>& FieldSpec::names() const {
  return std::visit(NamesOf{}, member);
}

std::string FieldSpec::path() const {
  std::string p(section);
  p += '.';
  p += key;
  return p;
}

namespace {
constexpr Bound kNone = Bound::none;
constexpr Bound kGt = Bound::strict;
constexpr Bound kGe = Bound::inclusive;

std::vector<FieldSpec> make_fields() {
  // clang-format off
  // section, key, member, required,
  //   description, lower bound, upper bound, why the bounds
  return {
    {"domain", "length_x_m", &ModelParams::length_x, true,
     "domain length Lx [m]", kGt, 0, kNone, 0, ""},
    {"domain", "length_y_m", &ModelParams::length_y, true,
     "domain width Ly [m]", kGt, 0, kNone, 0, ""},
    {"domain", "nx", &ModelParams::nx, true,
     "number of grid lines in x (Nx)", kGe, 6, kNone, 0, "grid too small"},
    {"domain", "ny", &ModelParams::ny, true,
     "number of grid lines in y (Ny)", kGe, 6, kNone, 0, "grid too small"},
    {"time", "dt_s", &ModelParams::dt, false,
     "sampling time h [s]", kGt, 0, kNone, 0, ""},
    {"time", "start_uniform", &ModelParams::start_uniform, false,
     "start from the uniform field (false: steady first step)", kNone, 0, kNone, 0, ""},
    {"air", "density_kg_m3", &ModelParams::rho, false,
     "air density rho [kg/m^3]", kGt, 0, kNone, 0, ""},
    {"inflow", "u_ms", &ModelParams::u_inf, true,
     "inflow velocity u_Inf [m/s]", kGt, 0, kNone, 0, "the inflow boundary is the west edge x = 0"},
    {"inflow", "v_ms", &ModelParams::v_inf, false,
     "inflow velocity v_Inf [m/s]", kNone, 0, kNone, 0, ""},
    {"inflow", "p_init_pa", &ModelParams::p_init, false,
     "initial pressure [Pa]", kNone, 0, kNone, 0, ""},
    {"turbine", "diameter_m", &ModelParams::rotor_diameter, true,
     "rotor diameter D [m]", kGt, 0, kNone, 0, ""},
    {"turbine", "force_scale", &ModelParams::force_scale, false,
     "thrust scaling c_f [-]", kGt, 0, kNone, 0, ""},
    {"turbine", "power_scale", &ModelParams::power_scale, false,
     "power scaling c_p [-]", kGt, 0, kNone, 0, ""},
    {"turbine", "hub_height_m", &ModelParams::hub_height, false,
     "hub height [m]: the tower-base moment proxy is thrust x hub height (not part of the 2-D flow)", kGt, 0, kNone, 0, ""},
    {"turbulence", "lm_slope", &ModelParams::lm_slope, false,
     "mixing-length ramp slope [-]", kGe, 0, kNone, 0, ""},
    {"turbulence", "d_lower_m", &ModelParams::d_lower, false,
     "start of the mixing-length ramp behind a rotor [m]", kGe, 0, kNone, 0, ""},
    {"turbulence", "d_upper_m", &ModelParams::d_upper, false,
     "end of the mixing-length ramp [m]", kGt, 0, kNone, 0, ""},
    {"solver", "linear_solver", &SolverOptions::linear_solver, false,
     "linear-solver backend", kNone, 0, kNone, 0, ""},
    {"solver", "max_it", &SolverOptions::max_it, false,
     "Picard iterations of the first step when start_uniform", kGe, 1, kNone, 0, ""},
    {"solver", "max_it_steady", &SolverOptions::max_it_steady, false,
     "Picard iterations of the first step when not start_uniform", kGe, 1, kNone, 0, ""},
    {"solver", "max_it_dyn", &SolverOptions::max_it_dyn, false,
     "Picard iterations of every later step", kGe, 1, kNone, 0, ""},
    {"solver", "conv_eps", &SolverOptions::conv_eps, false,
     "Picard convergence threshold", kGt, 0, kNone, 0, ""},
    {"solver", "krylov_rel_tol", &SolverOptions::krylov_rel_tol, false,
     "GMRES relative residual tolerance", kGt, 0, kGt, 1, ""},
    {"solver", "krylov_max_iter", &SolverOptions::krylov_max_iter, false,
     "GMRES iteration cap", kGe, 1, kNone, 0, ""},
    {"solver", "krylov_restart", &SolverOptions::krylov_restart, false,
     "GMRES Krylov basis size before a restart", kGe, 2, kNone, 0, ""},
    {"solver", "krylov_preconditioner", &SolverOptions::krylov_preconditioner, false,
     "GMRES block preconditioner (lsc_ilu0: ILU(0) of the momentum block and the least-squares-commutator Schur "
     "complement; simple: SIMPLE's diagonal)", kNone, 0, kNone, 0, ""},
    {"solver", "schur_solver", &SolverOptions::schur_solver, false,
     "how the GMRES preconditioner applies the pressure Schur complement's inverse (cholesky: its sparse "
     "Cholesky factor, in single precision; amg: two V-cycles of smoothed-aggregation multigrid, linear in the grid "
     "size but slower than cholesky up to 400 x 200 cells, docs/performance.md)", kNone, 0, kNone, 0, ""},
  };
  // clang-format on
}
}  // namespace

const std::vector<FieldSpec>& case_fields() {
  static const std::vector<FieldSpec> fields = make_fields();
  return fields;
}

const std::vector<SectionSpec>& case_sections() {
  static const std::vector<SectionSpec> sections = {
      {"domain", "domain and mesh"},    {"time", "time stepping"},
      {"air", "air properties"},        {"inflow", "inflow and initial state"},
      {"turbine", "turbine model"},     {"turbulence", "mixing-length turbulence model"},
      {"solver", "solution procedure"},
  };
  return sections;
}

std::vector<std::string> section_keys(std::string_view section) {
  std::vector<std::string> keys;
  for (const auto& f : case_fields()) {
    if (f.section == section) keys.emplace_back(f.key);
  }
  return keys;
}

bool section_required(std::string_view section) {
  for (const auto& f : case_fields()) {
    if (f.section == section && f.required) return true;
  }
  return false;
}

const std::vector<std::string>& root_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k{"name"};
    for (const auto& s : case_sections()) k.emplace_back(s.name);
    k.emplace_back("farm");
    return k;
  }();
  return keys;
}

const std::vector<std::string>& turbine_keys() {
  static const std::vector<std::string> keys{"x_m", "y_m", "diameter_m", "force_scale", "power_scale", "hub_height_m"};
  return keys;
}

std::string format_real(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (std::isfinite(x) && s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_number(double x) {
  std::string s = format_real(x);
  if (s.ends_with(".0")) s.resize(s.size() - 2);
  return s;
}

namespace {
std::string bound_value(const FieldSpec& f, double v) {
  if (f.kind() == FieldKind::integer) return std::to_string(static_cast<long long>(v));
  return format_number(v);  // bounds are round numbers: "> 0", "in (0, 1)"
}
}  // namespace

std::string bound_text(const FieldSpec& f) {
  const bool has_lo = f.lo_bound != Bound::none;
  const bool has_hi = f.hi_bound != Bound::none;
  if (has_lo && has_hi) {
    return "must be in " + std::string(f.lo_bound == Bound::strict ? "(" : "[") +
           bound_value(f, f.lo) + ", " + bound_value(f, f.hi) +
           (f.hi_bound == Bound::strict ? ")" : "]");
  }
  if (has_lo)
    return std::string("must be ") + (f.lo_bound == Bound::strict ? "> " : ">= ") +
           bound_value(f, f.lo);
  if (has_hi)
    return std::string("must be ") + (f.hi_bound == Bound::strict ? "< " : "<= ") +
           bound_value(f, f.hi);
  return {};
}

bool within_bounds(const FieldSpec& f, double x) {
  if (f.lo_bound == Bound::strict && !(x > f.lo)) return false;
  if (f.lo_bound == Bound::inclusive && !(x >= f.lo)) return false;
  if (f.hi_bound == Bound::strict && !(x < f.hi)) return false;
  if (f.hi_bound == Bound::inclusive && !(x <= f.hi)) return false;
  return true;
}

}  // namespace wflab::io::detail
