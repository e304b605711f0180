#pragma once
/// @file Result files of a run (STYLE §2 io/output): the turbine time series, flow-field snapshots
/// and JSON documents. Every file is written atomically (core/atomic_file.hpp).
///
/// Numbers are written in the shortest form that reads back to the identical double
/// (std::to_chars), so a CSV can be compared bit-for-bit after parsing; non-finite values appear
/// as "nan", "inf", "-inf".
#include <cstddef>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "wflab/core/atomic_file.hpp"

namespace wflab::model {
class Grid;
struct FlowState;
struct TurbineCommands;
struct TurbineOutputs;
}  // namespace wflab::model

namespace wflab::io {

/// Collects one row per recorded step in memory and writes them as one CSV file at the end.
///
/// Columns, for N turbines (turbines numbered 1..N in layout order):
///
///     t_s, P_total_W, P_1_W..P_N_W, U_1_ms..U_N_ms, CT_1..CT_N, yaw_1_deg..yaw_N_deg,
///     F_1_N..F_N_N, M_1_Nm..M_N_Nm, extra...
///
/// P = turbine power [W], U = rotor-averaged u [m/s] (TurbineOutputs::rotor_u), CT = the applied
/// disk-based C'_T [-] (TurbineCommands::ct_prime), yaw = the applied yaw, converted from rad to
/// degrees for the file (STYLE §5), F = rotor thrust force [N] (TurbineOutputs::thrust), M = the
/// tower-base moment proxy F · hub height [N m] (TurbineOutputs::tower_moment). P_total_W is
/// TurbineOutputs::total_power(). The extra columns
/// are signals a controller adds (names fixed at construction, values given to every record()).
class TimeseriesRecorder {
 public:
  /// @param n_turbines N, the number of turbines of every recorded row
  /// @param extra_columns names of additional columns, appended after the yaw columns
  /// @pre n_turbines > 0; extra names are non-empty and contain no ',', '"' or line breaks
  ///      (checked, abort otherwise: the names come from code, not from users).
  explicit TimeseriesRecorder(std::size_t n_turbines, std::vector<std::string> extra_columns = {});

  /// Appends one row: the outputs at time `t_s` [s] and the commands applied over that step.
  /// @pre out.power, out.rotor_u, out.thrust, out.tower_moment, cmd.ct_prime, cmd.yaw have N entries and `extra` has one value
  ///      per extra column (checked, abort otherwise).
  void record(double t_s, const model::TurbineOutputs& out, const model::TurbineCommands& cmd,
              std::span<const double> extra = {});

  /// Writes the header line and every recorded row to `path` (atomically). Times are written in
  /// fixed notation so that integer times read "6000", not "6e+03".
  /// @throws IoError if the file cannot be written.
  void write_csv(const std::filesystem::path& path) const;

  /// The column names of the header, in order.
  [[nodiscard]] std::vector<std::string> column_names() const;
  /// Number of columns: 2 + 6 N + number of extra columns.
  [[nodiscard]] std::size_t n_columns() const noexcept {
    return 2 + 6 * n_turbines_ + extra_columns_.size();
  }
  [[nodiscard]] std::size_t n_turbines() const noexcept { return n_turbines_; }
  /// The column of turbine t's (0-based) C'_T, yaw [deg], thrust [N] and moment proxy [N m] in row().
  [[nodiscard]] std::size_t ct_column(std::size_t t) const noexcept { return 2 + 2 * n_turbines_ + t; }
  [[nodiscard]] std::size_t yaw_column(std::size_t t) const noexcept { return 2 + 3 * n_turbines_ + t; }
  [[nodiscard]] std::size_t thrust_column(std::size_t t) const noexcept { return 2 + 4 * n_turbines_ + t; }
  [[nodiscard]] std::size_t moment_column(std::size_t t) const noexcept { return 2 + 5 * n_turbines_ + t; }
  /// Number of recorded rows.
  [[nodiscard]] std::size_t n_rows() const noexcept { return values_.size() / n_columns(); }
  /// The values of row `k` (0-based) in column order, yaw already in degrees.
  /// @pre k < n_rows() (checked, abort otherwise).
  [[nodiscard]] std::span<const double> row(std::size_t k) const;

 private:
  std::size_t n_turbines_;
  std::vector<std::string> extra_columns_;
  std::vector<double> values_;  // row-major, n_columns() per row
};

/// Writes a snapshot of the flow field as CSV with header `i,j,x_m,y_m,u_ms,v_ms` and one row per
/// array entry, i = 1..Nx outer, j = 1..Ny inner (1-based, as in spec/wfsim-model.md §1).
///
/// x_m = grid.x(i) and y_m = grid.y(j) are the *primary* node coordinates. The velocities are
/// staggered (spec §1.2): u[i][J] sits on the x-face between pressure cells p[i-1][J] and p[i][J],
/// v[I][j] on the y-face between p[I][j-1] and p[I][j]. The file reports the array entries u[i][j]
/// and v[i][j] as they are, without interpolation, at the primary node (i, j); that is good for
/// plotting but is off by up to half a cell for anything quantitative. Ghost and boundary entries
/// are included (the whole Nx x Ny arrays), as is the inflow column.
///
/// @pre state.nx == grid.nx(), state.ny == grid.ny() and u, v have nx*ny entries (checked, abort
///      otherwise).
/// @throws IoError if the file cannot be written.
void write_fields_csv(const std::filesystem::path& path, const model::Grid& grid,
                      const model::FlowState& state);

/// Writes `doc` as pretty-printed JSON (2-space indent, trailing newline), atomically.
/// Invalid UTF-8 in strings is replaced by U+FFFD rather than failing the whole file; NaN and Inf
/// numbers are written as null (JSON has no representation for them).
/// `durability`: see write_file_atomically.
/// @throws IoError if the file cannot be written.
void write_json(const std::filesystem::path& path, const nlohmann::json& doc, Durability durability = Durability::power_loss);

}  // namespace wflab::io
