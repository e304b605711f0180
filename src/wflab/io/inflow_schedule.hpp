#pragma once
/// @file Inflow schedules (spec/wfsim-model.md §10) from a case file's `inflow.schedule`, a CSV
/// file (`inflow.schedule_file`, the CLI's `--inflow`), checked against the rules below.
///
/// CSV: a header `t_s,u_ms,v_ms` or `t_s,speed_ms,direction_deg`, then one row per point;
/// speed and direction are converted to u = s cos θ, v = s sin θ (θ from the x axis, positive
/// towards +y). Times in simulated seconds (absolute, as for the input schedules), strictly
/// increasing; between points (u, v) is linear in time, before the first and after the last it
/// is held.
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/model/inflow.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::io {

/// The largest inflow direction |atan(v/u)| a schedule may hold [deg]: WFSim's lateral
/// boundaries are open (zero gradient), so only small directions are meaningful (spec §10).
inline constexpr double kMaxInflowDirectionDeg = 20.0;

/// A point from speed [m/s] and direction [deg].
[[nodiscard]] model::InflowPoint inflow_point_from_speed(double t_s, double speed_ms, double direction_deg);

/// Every problem of a schedule: times finite and strictly increasing, u > 0, every value finite,
/// |direction| <= kMaxInflowDirectionDeg. Keys are `key + "[r].t_s"` etc. (r from 0).
[[nodiscard]] std::vector<ConfigIssue> check_inflow_schedule(const model::InflowSchedule& s, const std::string& key);

/// With a schedule, the case's constant inflow (inflow.u_ms, inflow.v_ms) takes no effect: the
/// schedule sets the inflow at every time, before its first point its first value (held), and a
/// run from uniform flow starts at its value at t = 0. A warning that names both keys when
/// (u_ms, v_ms) differ from that value (relative 1e-9 of the speed), "" when they agree or there is
/// no schedule. `schedule_key` names where the schedule came from ("inflow.schedule", "--inflow").
[[nodiscard]] std::string inflow_overridden_by_schedule(const model::ModelParams& m,
                                                        const std::string& schedule_key = "inflow.schedule");

/// Reads a schedule CSV (see the file comment) and checks it.
/// @throws ConfigError naming `key`, the file, the line and the column of every problem.
[[nodiscard]] model::InflowSchedule read_inflow_csv(const std::string& path, const std::string& key);

}  // namespace wflab::io
