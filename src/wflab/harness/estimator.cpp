#include "wflab/harness/estimator.hpp"

#include <algorithm>

#include "wflab/core/error.hpp"
#include "wflab/core/suggest.hpp"

namespace wflab::harness {

std::vector<std::string> Estimator::names() { return {"perfect"}; }

Estimator::Estimator(const std::string& name) : name_(name) {
  const auto n = names();
  if (std::find(n.begin(), n.end(), name) == n.end()) {
    const std::string hint = did_you_mean(name, n);
    throw ConfigError("estimator", name, "one of " + join_names(n) + (hint.empty() ? "" : "; " + hint));
  }
}

const model::FlowState& Estimator::estimate(const model::FlowState& plant_state) {
  estimate_ = plant_state;  // reuses the buffers: no allocation after the first call
  return estimate_;
}

}  // namespace wflab::harness
