#pragma once
/// @file YAML documents as JSON trees, for readers above io/ that take free-form YAML (sweep
/// files, docs/sweeps.md) without seeing yaml-cpp (docs/architecture.md: YAML stops in io/).
/// Objects keep the file's key order (nlohmann::ordered_json): a sweep's dimensions vary in the
/// order they are written.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "wflab/io/case_config.hpp"

namespace wflab::io {

/// A YAML document's tree as JSON. A quoted scalar stays a string; an unquoted one becomes
/// true/false, an integer or a real where its whole text is one (as std::from_chars reads it),
/// else a string; `~`/empty is null.
/// @throws ConfigError (key `source`) if the text is not valid YAML, naming the line.
[[nodiscard]] nlohmann::ordered_json yaml_to_json(const std::string& text, const std::string& source);

/// yaml_to_json of a file. @throws ConfigError (key `path`) if it cannot be read or parsed.
[[nodiscard]] nlohmann::ordered_json load_yaml_as_json(const std::string& path);

/// A value of such a tree as it reads in a message or a setting: a string as it is, anything else
/// as compact JSON (8, 0.01, [1,2], {"a":1}).
[[nodiscard]] std::string json_text(const nlohmann::ordered_json& value);

/// The case file at `path` with some fields set first, each by its dotted YAML path
/// ("inflow.u_ms", "farm.grid.rows"; sections created if missing), through the strict case reader.
/// @throws ConfigError: `case` = path if the file cannot be read or is not YAML; otherwise every
///   problem parse_case_yaml reports.
[[nodiscard]] CaseConfig load_case_with_fields(const std::string& path,
                                               const std::vector<std::pair<std::string, nlohmann::ordered_json>>& fields);

}  // namespace wflab::io
