#pragma once
/// @file Flow estimators owned by the harness (STYLE §1). `perfect` hands the controller a copy
/// of the plant state, as in the paper; the name is written into every result.
#include <string>
#include <vector>

#include "wflab/model/flow_state.hpp"

namespace wflab::harness {

class Estimator {
 public:
  /// @throws ConfigError for an unknown estimator name (lists the known ones).
  explicit Estimator(const std::string& name);
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// The estimate X̂_k given the plant state X_k (a copy: the controller cannot reach the plant).
  const model::FlowState& estimate(const model::FlowState& plant_state);
  [[nodiscard]] static std::vector<std::string> names();

 private:
  std::string name_;
  model::FlowState estimate_;
};

}  // namespace wflab::harness
