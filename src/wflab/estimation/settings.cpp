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

#include "wflab/estimation/faults.hpp"

namespace wflab::estimation {

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::dropout: return "dropout";
    case FaultKind::stuck: return "stuck";
    case FaultKind::trip: return "trip";
  }
  return "?";
}

const char* to_string(FaultSensors s) {
  switch (s) {
    case FaultSensors::all: return "all";
    case FaultSensors::power: return "power";
    case FaultSensors::rotor_u: return "rotor_u";
  }
  return "?";
}

}  // namespace wflab::estimation
