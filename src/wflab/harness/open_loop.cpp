#include "wflab/harness/open_loop.hpp"

#include <algorithm>

#include "wflab/core/timer.hpp"

namespace wflab::harness {

double RunTiming::median_step_s() const {
  if (step_s.empty()) return 0.0;
  std::vector<double> v = step_s;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  const double lo = *std::max_element(v.begin(), mid);
  return 0.5 * (lo + hi);
}

model::TurbineOutputs run_open_loop(model::WindFarmModel& model, model::FlowState& state,
                                    const io::InputSchedule& inputs, long steps,
                                    io::TimeseriesRecorder& recorder, RunTiming& timing,
                                    const ProgressCallback& progress) {
  timing.step_s.reserve(timing.step_s.size() + static_cast<std::size_t>(steps));
  model::TurbineOutputs out;
  const Stopwatch total;
  for (long k = 1; k <= steps; ++k) {
    const model::TurbineCommands& cmd = inputs.at(state.time_s);
    const Stopwatch sw;
    out = model.step(state, cmd);
    timing.step_s.push_back(sw.seconds());
    recorder.record(state.time_s, out, cmd, {});
    if (progress) progress(k, steps, out);
  }
  timing.total_s += total.seconds();
  return out;
}

}  // namespace wflab::harness
