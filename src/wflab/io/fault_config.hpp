#pragma once
/// @file Faults (estimation/faults.hpp) from a `faults:` list: in a scenario file
/// (io/scenario.hpp), a `--faults FILE` of its own, or a Python list of dicts. Each entry:
///
///     faults:
///       - {type: trip, turbine: 5, from_s: 600, to_s: 1200}           # the plant's C'_T of T5 is 0
///       - {type: dropout, turbine: 3, from_s: 100, to_s: 400}         # T3's sensors report nothing
///       - {type: dropout, turbine: 3, sensor: rotor_u, from_s: 0, to_s: 50}
///       - {type: stuck, turbine: 2, sensor: power, from_s: 200, to_s: 500}  # keeps its onset value
///       - {type: dropout, probe: 1, from_s: 0, to_s: 300}             # the first probe of measurements
///
/// Times count from the start of the run [s]: active while from_s <= t - t_start < to_s.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/estimation/faults.hpp"

namespace wflab::io {

/// The faults of the list `list` (found at key `where` of `source`); every problem is appended to
/// `issues` (unknown keys with "did you mean", a missing type or time, to_s <= from_s, a turbine
/// and a probe both or neither).
[[nodiscard]] std::vector<estimation::Fault> read_faults(const nlohmann::ordered_json& list, const std::string& source,
                                                         const std::string& where, std::vector<ConfigIssue>& issues);

/// The `faults:` list of a YAML file (only that key, or a scenario file: its other keys are left
/// to the scenario reader). @throws ConfigError naming `--faults` if the file is missing or does not
/// parse, or with every problem of its list.
[[nodiscard]] std::vector<estimation::Fault> load_faults_file(const std::string& path, bool scenario_file = false);

/// The checks that need the run: turbines 1..n_turbines, probes 1..n_probes (the estimator's
/// measurements; none with `perfect`), times a whole number of steps dt_s. Empty if all is well.
[[nodiscard]] std::vector<ConfigIssue> check_faults(const std::vector<estimation::Fault>& faults, std::size_t n_turbines,
                                                    std::size_t n_probes, double dt_s, const std::string& source);

}  // namespace wflab::io
