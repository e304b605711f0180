#include "wflab/control/registry.hpp"

#include <functional>
#include <utility>

#include "wflab/control/ampc_rti.hpp"
#include "wflab/control/esc.hpp"
#include "wflab/control/fixed.hpp"
#include "wflab/control/greedy.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::control {

namespace {
using Factory = std::function<std::unique_ptr<Controller>(Settings&)>;

template <class T>
Factory factory() {
  return [](Settings& s) { return std::make_unique<T>(s); };
}

// The registry: one line per controller.
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> r = {
      {"greedy", factory<Greedy>()},
      {"fixed", factory<Fixed>()},
      {"sfo", factory<Sfo>()},
      {"ampc_rti", factory<AmpcRti>()},
      {"esc", factory<Esc>()},
  };
  return r;
}
}  // namespace

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const auto& [n, f] : registry()) names.push_back(n);
  return names;
}

std::unique_ptr<Controller> make_controller(const std::string& name, Settings settings, const std::string& key) {
  for (const auto& [n, f] : registry()) {
    if (n != name) continue;
    auto c = f(settings);
    settings.finish();
    return c;
  }
  const auto names = controller_names();
  const std::string hint = did_you_mean(name, names);
  throw ConfigError(key, name,
                    "one of the registered controllers: " + join_names(names) + (hint.empty() ? "" : "; " + hint));
}

void project_onto_bounds(model::TurbineCommands& q, const Bounds& b) {
  for (double& c : q.ct_prime) c = std::clamp(c, b.ct_min, b.ct_max);
  for (double& y : q.yaw) y = std::clamp(y, b.yaw_min, b.yaw_max);
}

}  // namespace wflab::control
