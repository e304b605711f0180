#include "wflab/io/controller_config.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "wflab/core/error.hpp"

namespace wflab::io {

namespace {
void flatten(const YAML::Node& node, const std::string& prefix, control::Settings& out, const std::string& file) {
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>(), out, file);
  } else if (node.IsSequence()) {
    std::string joined;
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar()) throw ConfigError(file + ": " + prefix, "a nested list", "a list of numbers or words");
      if (i) joined += ',';
      joined += node[i].as<std::string>();
    }
    out.set(prefix, joined);
  } else if (node.IsScalar()) {
    out.set(prefix, node.as<std::string>());
  } else {
    throw ConfigError(file + ": " + prefix, "(no value)", "a value");
  }
}
}  // namespace

control::Settings load_controller_settings(const std::string& path, const std::string& controller) {
  control::Settings s(controller);
  if (!std::filesystem::is_regular_file(path)) throw ConfigError("--controller-config", path, "an existing YAML file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--controller-config", path,
                      "valid YAML (" + e.msg + " at line " + std::to_string(e.mark.line + 1) + ", column " +
                          std::to_string(e.mark.column + 1) + ")");
  }
  if (root.IsNull()) return s;
  if (!root.IsMap()) throw ConfigError("--controller-config", path, "a YAML map of controller settings");
  const YAML::Node inner = root.size() == 1 && root[controller] && root[controller].IsMap() ? root[controller] : root;
  flatten(inner, "", s, path);
  return s;
}

void apply_overrides(control::Settings& settings, const std::vector<std::string>& overrides,
                     const std::string& controller) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set", o, "key=value");
    std::string key = o.substr(0, eq);
    if (key.rfind(controller + ".", 0) == 0) key = key.substr(controller.size() + 1);
    settings.set(key, o.substr(eq + 1));
  }
}

}  // namespace wflab::io
