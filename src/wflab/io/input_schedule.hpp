#pragma once
/// @file Open-loop turbine inputs from CLI text, a CSV schedule or rows in memory, checked, as the
/// typed control::InputSchedule the `fixed` controller applies.
#include <string>
#include <vector>

#include "wflab/control/input_schedule.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::io {

using control::InputSchedule;

/// Parses a list option such as "2" (every turbine) or "2,1.5,2" (one per turbine) into n values.
/// @throws ConfigError naming `key` if the text is not numbers, or has neither 1 nor n entries.
[[nodiscard]] std::vector<double> parse_per_turbine_list(const std::string& key, const std::string& text,
                                                         std::size_t n);

/// Constant inputs from --ct and --yaw (degrees) text, as a one-row schedule from t = -inf.
/// @throws ConfigError if a value is malformed or out of range (C'_T in [0, 10], |yaw| < 90 deg).
[[nodiscard]] InputSchedule constant_inputs(const std::string& ct_text, const std::string& yaw_deg_text,
                                            std::size_t n_turbines);

/// Reads a schedule CSV with header `t_s,CT_1..CT_N,yaw_1_deg..yaw_N_deg` (yaw in degrees);
/// each row holds from its t_s on; the first row must start at or before start_time_s.
/// @throws ConfigError naming the file, line and column for any malformed, missing or
/// out-of-range entry, a wrong header, or times that are not strictly increasing.
[[nodiscard]] InputSchedule read_input_schedule(const std::string& path, std::size_t n_turbines,
                                                double start_time_s);

/// A schedule from rows held in memory (the Python package's `inputs=`): row r holds from
/// times_s[r] on, ct[r] and yaw_deg[r] with one value per turbine (yaw in degrees). The same rules
/// as a schedule file: strictly increasing finite times, the first at or before start_time_s,
/// C'_T in [0, 10], -90 < yaw < 90. Issues name `key`, the row and the turbine.
/// @throws ConfigError with every problem found.
[[nodiscard]] InputSchedule schedule_from_rows(const std::string& key, const std::vector<double>& times_s,
                                               const std::vector<std::vector<double>>& ct,
                                               const std::vector<std::vector<double>>& yaw_deg,
                                               std::size_t n_turbines, double start_time_s);

/// Checks one set of commands (yaw in degrees) against the plant's input ranges, the rules of
/// constant_inputs. @throws ConfigError naming `ct_key`/`yaw_key`, the turbine and the value.
void check_input_ranges(const std::string& ct_key, const std::vector<double>& ct, const std::string& yaw_key,
                        const std::vector<double>& yaw_deg);

}  // namespace wflab::io
