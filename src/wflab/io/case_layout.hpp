#pragma once
/// @file Farm and domain descriptions a user can write in minutes (internal to io/): before a
/// case file is read, they are resolved into the explicit keys the schema has, so everything
/// after (the strict reader, the checks, the writers) sees a plain case.
///
///     farm:
///       grid: {rows: 3, columns: 3, spacing_x_D: 5, spacing_y_D: 3,   # rows along x (one
///              stagger_y_D: 0, origin_x_m: 400, origin_y_m: 400}       # per streamwise position)
///     domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_lateral_D: 3,
///              cell_x_D: 0.4, cell_y_D: 0.5}
///
/// Grid farms are numbered row by row from upstream, within a row from +y to −y (the paper's
/// order: T1–T3 is the first row, T1 the one at the largest y); every second row (the 2nd, 4th,
/// …) is shifted by stagger_y_D in y. origin_x_m/origin_y_m place the first row's turbine with
/// the smallest y; with a margin domain they are not given. A margin domain puts the farm's
/// bounding box at margin_upstream_D·D from the inflow and margin_lateral_D·D from the lower edge
/// (a listed farm is moved there too), and makes Lx, Ly the box plus the margins, with
/// nx = ceil(Lx / (cell_x_D·D)) + 1 grid lines (so the cells are at most the size asked for).
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "wflab/core/error.hpp"

namespace wflab::io::detail {

/// Rewrites a grid farm into farm.turbines and a margin domain into domain.length_x_m, length_y_m,
/// nx, ny (in place). Problems with the descriptions are appended to `issues` (key paths of the
/// description, e.g. "farm.grid.rows"); then the node is left as it was for that part.
void resolve_layout(YAML::Node& root, std::vector<ConfigIssue>& issues);

/// The keys of both forms of the domain (explicit: length_x_m, length_y_m, nx, ny; margins:
/// margin_upstream_D, margin_downstream_D, margin_lateral_D, cell_x_D, cell_y_D): a misspelt domain
/// key gets its "did you mean" from these.
[[nodiscard]] const std::vector<std::string>& domain_keys_of_both_forms();

/// "in domain: ... for an explicit domain, or ... for a margin domain": the allowed keys of both forms.
[[nodiscard]] std::string domain_keys_text();

}  // namespace wflab::io::detail
