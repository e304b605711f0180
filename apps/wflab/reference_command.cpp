// `wflab reference cases|controllers`: the references docs/ is generated from (make docs).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/case_reference.hpp"

namespace wflab::cli {

int reference_command(const std::string& what) {
  if (what == "cases") {
    std::fputs(io::case_reference_markdown().c_str(), stdout);
    return 0;
  }
  if (what == "controllers") {  // every registered controller's resolved default configuration
    nlohmann::json j = nlohmann::json::object();
    for (const auto& name : control::controller_names()) {
      control::Settings s(name);
      j[name] = control::make_controller(name, s)->config_json();
    }
    std::fputs((j.dump(2) + "\n").c_str(), stdout);
    return 0;
  }
  throw ConfigError("wflab reference", what, "cases or controllers");
}

}  // namespace wflab::cli
