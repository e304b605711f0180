#pragma once
/// @file Case files: YAML -> CaseConfig, with strict validation (STYLE §5), and back to YAML.
///
/// Schema (units in the key names; see cases/paper_3x3.yaml for a complete file):
///
///     name: paper_3x3
///     domain: {length_x_m: 2518.8, length_y_m: 1558.4, nx: 50, ny: 25}
///     time: {dt_s: 1.0, start_uniform: true}
///     air: {density_kg_m3: 1.2}
///     inflow: {u_ms: 8.0, v_ms: 0.0, p_init_pa: 0.0}
///     turbine: {diameter_m: 126.4, force_scale: 1.9, power_scale: 0.99}
///     turbulence: {lm_slope: 0.05, d_lower_m: 140.0, d_upper_m: 1000.0}
///     solver: {linear_solver: gmres, max_it: 1, max_it_steady: 50, max_it_dyn: 1,
///              conv_eps: 1.0e-6, krylov_rel_tol: 1.0e-12, krylov_max_iter: 300, krylov_restart:
///              60}
///     farm:
///       turbines:
///         - {x_m: 404.8, y_m: 1158.4}
///
/// Required: domain.{length_x_m, length_y_m, nx, ny}, inflow.u_ms, turbine.diameter_m and
/// farm.turbines (an empty list [] is a legal no-turbine case). Every other key is optional and
/// defaults to the ModelParams / SolverOptions defaults. `name` defaults to the stem of the
/// source name ("cases/paper_3x3.yaml" -> "paper_3x3").
///
/// Nothing below io/ sees YAML: the result is plain typed structs.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::io {

/// One simulation case: the flow model and how each step is solved.
struct CaseConfig {
  std::string name;          ///< case name, written into run summaries
  model::ModelParams model;  ///< SI units, turbines in file order
  solver::SolverOptions solver;

  /// Exact, member-wise.
  friend bool operator==(const CaseConfig&, const CaseConfig&) = default;
};

/// Reads and validates a case file (UTF-8 YAML, one document).
/// @throws ConfigError naming the file if it does not exist, cannot be read or is not valid YAML
///   (with the parser's line and column), and otherwise every problem parse_case_yaml reports.
[[nodiscard]] CaseConfig load_case_file(const std::string& path);

/// Parses and validates case YAML held in memory. `source_name` names the text in messages and
/// gives the default case name.
///
/// Strict: unknown keys (with a "did you mean"), wrong types (a quoted string, a non-integer
/// where an integer is expected, a bool other than true/false, non-finite numbers), duplicate
/// and missing required keys, and every rule of check_case are all collected first and then
/// reported together, each as a ConfigIssue naming the key path ("farm.turbines[4].x_m"), the
/// value as written and what is allowed. Issues are listed by top-level key in schema order,
/// turbines by index.
/// @throws ConfigError with all problems found, or naming `source_name` if the text is not valid
///   YAML (with line and column) or holds more than one document.
[[nodiscard]] CaseConfig parse_case_yaml(const std::string& text, const std::string& source_name);

/// Every problem of an already typed configuration (empty if it is valid). The rules:
/// - ranges: lengths, dt, density, u_Inf, D, c_f, c_p, conv_eps > 0; nx, ny >= 6 and
///   nx*ny <= 10^7; lm_slope >= 0; 0 <= d_lower < d_upper; max_it, max_it_steady, max_it_dyn,
///   krylov_max_iter >= 1; krylov_rel_tol in (0, 1); krylov_restart >= 2; every real finite;
///   a non-empty name;
/// - every turbine inside the domain, x in [0, Lx] and y in [0, Ly];
/// - every turbine's cells fit the equations (spec/wfsim-model.md §1.3–1.5, cells from
///   model::locate_rotor): its u column satisfies 3 <= i_t and i_t + 2 <= Nx - 1 (the x force is
///   on u unknowns of column i_t, the lateral force on v columns i_t..i_t+2), its rotor rows
///   J_lo >= 2 and J_hi + 1 <= Ny - 1;
/// - the rotor covers at least one cell, D >= dy (only checked when there are turbines);
/// - no two turbines force the same cell: not the same u column with overlapping rows
///   J_lo..J_hi, and not lateral-force columns i_t..i_t+2 that overlap with overlapping
///   lateral-force rows J_lo+1..J_hi (the later turbine would overwrite the earlier one).
/// Key paths are those of the YAML schema; values are formatted from the struct.
[[nodiscard]] std::vector<ConfigIssue> check_case(const CaseConfig& config);

/// @throws ConfigError with every issue of check_case(config), if there are any.
void validate_case(const CaseConfig& config);

/// The configuration as a complete YAML document (every key written, defaults included, reals
/// in shortest round-trip form) that parse_case_yaml reads back to an equal CaseConfig.
[[nodiscard]] std::string case_to_yaml(const CaseConfig& config);

}  // namespace wflab::io

namespace wflab::io {

/// Fingerprint of the physics of a case (grid, constants, layout; not its name or solver
/// settings): a checkpoint made for one case is refused by another.
[[nodiscard]] std::uint64_t physics_fingerprint(const model::ModelParams& params);

}  // namespace wflab::io
