#include "wflab/estimation/settings.hpp"

namespace wflab::estimation {

const std::vector<std::string>& estimator_names() {
  static const std::vector<std::string> n{"perfect", "open_loop", "enkf"};
  return n;
}

const std::vector<std::string>& wind_preview_names() {
  static const std::vector<std::string> n{"perfect", "persistence"};
  return n;
}

std::string to_string(WindPreview p) { return wind_preview_names()[static_cast<std::size_t>(p)]; }

}  // namespace wflab::estimation
