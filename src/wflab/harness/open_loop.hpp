#pragma once
/// @file Runs the plant with open-loop inputs (constants or a schedule) and records every step.
#include <functional>
#include <vector>

#include "wflab/io/input_schedule.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::harness {

/// Timing of a run: wall-clock seconds of every plant step.
struct RunTiming {
  std::vector<double> step_s;
  double total_s = 0.0;
  [[nodiscard]] double median_step_s() const;
};

/// Called after every step with (k, steps, outputs of step k).
using ProgressCallback = std::function<void(long, long, const model::TurbineOutputs&)>;

/// Advances `state` by `steps` steps, the inputs of each step taken from `inputs` at the time the
/// step starts; records row k = 1..steps at t = (start time + k h) with the powers of step k
/// (spec §4.3: from the state at the start of the step).
/// @return the outputs of the last step.
/// @throws NumericalError from the model (state then holds the last good step).
model::TurbineOutputs run_open_loop(model::WindFarmModel& model, model::FlowState& state,
                                    const io::InputSchedule& inputs, long steps,
                                    io::TimeseriesRecorder& recorder, RunTiming& timing,
                                    const ProgressCallback& progress = {});

}  // namespace wflab::harness
