#pragma once
/// @file Estimator settings from `--estimator-config` YAML or a Python dict (STYLE §5: YAML stops
/// in io/). The file's shape (docs/estimation.md):
///
///     enkf:                      # the estimator's own section (or open_loop:, perfect:)
///       members: 50
///       initial_state: uniform   # uniform | plant | <checkpoint file>
///     measurements:
///       power: {sigma_w: 2.0e4}
///       rotor_u: {sigma_ms: 0.1}
///       probes: [{x_m: 300, y_m: 779, component: u, sigma_ms: 0.1}]
///     wind_preview: persistence
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/estimation/settings.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::io {

/// The settings of `estimator` from a document of that shape (`doc` null: the defaults).
/// Every unknown key, wrong type and out-of-range value is collected and thrown as one
/// ConfigError naming `source: key`, the value and what is allowed (with "did you mean").
/// @throws ConfigError also for an unknown estimator name.
[[nodiscard]] estimation::EstimatorSettings estimator_settings_from_json(const nlohmann::ordered_json& doc,
                                                                         const std::string& estimator,
                                                                         const std::string& source);

/// The same from a YAML file. @throws ConfigError naming `--estimator-config` if it is missing
/// or does not parse.
[[nodiscard]] estimation::EstimatorSettings load_estimator_settings(const std::string& path, const std::string& estimator);

/// The checks that need the case: probes inside the domain, sample periods a whole number of
/// time steps. Empty if all is well.
[[nodiscard]] std::vector<ConfigIssue> check_estimator_settings(const estimation::EstimatorSettings& settings,
                                                                const model::ModelParams& plant);

}  // namespace wflab::io
