#pragma once
/// @file The greedy baseline (controllers.md §4): every turbine at C'_T = 2, yaw 0, always.
#include "wflab/control/controller.hpp"
#include "wflab/control/settings.hpp"

namespace wflab::control {

struct GreedyConfig {
  double ct_prime = 2.0;  ///< [-] (a = 1/3 for an ideal disk)
};

class Greedy final : public Controller {
 public:
  explicit Greedy(Settings& settings);
  [[nodiscard]] std::string_view name() const override { return "greedy"; }
  void reset(const ControlSetup& setup) override;
  model::TurbineCommands update(const Measurements& m) override;
  [[nodiscard]] nlohmann::json config_json() const override;

 private:
  GreedyConfig config_;
  model::TurbineCommands commands_;
};

}  // namespace wflab::control
