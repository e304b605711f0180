#pragma once
/// @file The case-file schema as a table (internal to io/): one row per scalar parameter, naming
/// its YAML section and key, the struct member it fills, whether it is required, its allowed
/// range and a description. The YAML reader, the YAML and JSON writers and the validation all
/// walk this one table, so a key cannot be readable but not written, or written but unchecked.
/// The turbine list (farm.turbines) is not a scalar and is handled by each of them directly.
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::io::detail {

/// Which CaseConfig member a row fills.
using FieldMember =
    std::variant<double model::ModelParams::*, int model::ModelParams::*,
                 bool model::ModelParams::*, double solver::SolverOptions::*,
                 int solver::SolverOptions::*, solver::LinearSolverKind solver::SolverOptions::*,
                 solver::KrylovPreconditioner solver::SolverOptions::*,
                 solver::SchurSolver solver::SolverOptions::*>;

/// `name`: one of an enum's names (solver.linear_solver, solver.krylov_preconditioner, ...).
enum class FieldKind { real, integer, boolean, name };

/// The enums a case names, each with its names in enum order (solver_options.hpp).
template <typename E>
concept NamedEnum = std::is_same_v<E, solver::LinearSolverKind> || std::is_same_v<E, solver::KrylovPreconditioner> ||
                    std::is_same_v<E, solver::SchurSolver>;

inline const std::vector<std::string>& enum_names(solver::LinearSolverKind) { return solver::linear_solver_names(); }
inline const std::vector<std::string>& enum_names(solver::KrylovPreconditioner) {
  return solver::krylov_preconditioner_names();
}
inline const std::vector<std::string>& enum_names(solver::SchurSolver) { return solver::schur_solver_names(); }

/// The value named `name`, or nullopt.
template <NamedEnum E>
std::optional<E> enum_from_name(std::string_view name) {
  const auto& names = enum_names(E{});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

/// How a bound applies: none, strict (> or <) or inclusive (>= or <=).
enum class Bound { none, strict, inclusive };

struct FieldSpec {
  std::string_view section;  ///< "domain"
  std::string_view key;      ///< "nx"
  FieldMember member;
  bool required = false;
  std::string_view what;  ///< description with symbol and unit, for messages
  Bound lo_bound = Bound::none;
  double lo = 0.0;
  Bound hi_bound = Bound::none;
  double hi = 0.0;
  std::string_view why;  ///< why the bound exists, "" if obvious

  [[nodiscard]] FieldKind kind() const;
  /// The allowed names of a `name` row (empty for the others).
  [[nodiscard]] const std::vector<std::string>& names() const;
  [[nodiscard]] std::string path() const;  ///< "domain.nx"
};

/// One YAML section (a mapping under the root) in the order the writers emit them.
struct SectionSpec {
  std::string_view name;
  std::string_view what;
};

/// Every scalar parameter, grouped by section in file order.
[[nodiscard]] const std::vector<FieldSpec>& case_fields();

/// The sections holding case_fields(), in file order (farm is not among them).
[[nodiscard]] const std::vector<SectionSpec>& case_sections();

/// The keys of one section, in file order.
[[nodiscard]] std::vector<std::string> section_keys(std::string_view section);

/// True if the section has at least one required key.
[[nodiscard]] bool section_required(std::string_view section);

/// Keys of the top-level mapping, in file order.
[[nodiscard]] const std::vector<std::string>& root_keys();

/// Keys of one turbine entry of farm.turbines.
[[nodiscard]] const std::vector<std::string>& turbine_keys();

/// Shortest decimal text that reads back to exactly x, with ".0" added to integral values so
/// a reader sees a real number ("8.0", "2518.8", "1e-06").
[[nodiscard]] std::string format_real(double x);

/// The same without the ".0" of integral values ("5", "2518.8", "1e-06"): values in messages.
[[nodiscard]] std::string format_number(double x);

/// "must be > 0", "must be in (0, 1)", ... for the row's bounds ("" if unbounded).
[[nodiscard]] std::string bound_text(const FieldSpec& f);

/// True if x satisfies the row's bounds.
[[nodiscard]] bool within_bounds(const FieldSpec& f, double x);

}  // namespace wflab::io::detail
