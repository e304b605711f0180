#include "wflab/control/input_schedule.hpp"

#include <algorithm>

namespace wflab::control {

const model::TurbineCommands& InputSchedule::at(double t_s) const {
  const auto it = std::upper_bound(times_s.begin(), times_s.end(), t_s);
  const auto r = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - times_s.begin() - 1));
  return commands[r];
}

}  // namespace wflab::control
