#pragma once
/// Test support: a model's greedy steady state, and a closed-loop run with the perfect estimator
/// whose timeseries (the controller's columns included) is kept for the test to read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::test_support {

/// The state after `steps` steps of greedy inputs (C'_T = 2, yaw = 0) from the model's initial state.
inline model::FlowState greedy_state(model::WindFarmModel& plant, int steps = 300) {
  auto state = plant.initial_state();
  const auto greedy = model::TurbineCommands::uniform(plant.params().turbines.size(), 2.0, 0.0);
  for (int k = 0; k < steps; ++k) plant.step(state, greedy);
  return state;
}

/// What harness::run_closed_loop returned and what it recorded.
struct RecordedLoop {
  harness::ClosedLoopRecord result;
  io::TimeseriesRecorder rec;
  /// Row k's value in column `name` (a test failure, and NaN, if there is no such column).
  [[nodiscard]] double at(std::size_t k, const std::string& name) const {
    const auto names = rec.column_names();
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return it == names.end() ? NAN : rec.row(k)[static_cast<std::size_t>(it - names.begin())];
  }
};

/// `steps` control periods of `controller` (already reset with `setup`) from `state` (advanced
/// in place) with the perfect estimator, recorded with the controller's columns.
inline RecordedLoop run_recorded(model::WindFarmModel& plant, model::FlowState& state, control::Controller& controller,
                                 const control::ControlSetup& setup, long steps) {
  RecordedLoop r{{}, io::TimeseriesRecorder(setup.n_turbines, harness::extra_columns(controller))};
  harness::Estimator est("perfect");
  r.result = harness::run_closed_loop(plant, state, controller, est, setup, steps, r.rec);
  return r;
}

}  // namespace wflab::test_support
