#pragma once
// The state the Python Simulator holds: a case, its plant model and one flow state; and the two
// rules of STYLE §12 for long C++ work called from Python: one object is used by one thread at a
// time (SimLock), and Ctrl-C is noticed within a fraction of a second (InterruptCheck).
#include <pybind11/pybind11.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "wflab/io/case_config.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::py {

struct Simulator {
  /// Builds the plant model (solver analysis, factorizations): call without the GIL.
  explicit Simulator(const io::CaseConfig& c)
      : config(c), model(std::make_unique<model::WindFarmModel>(c.model, c.solver)), state(model->initial_state()) {
    commands = model::TurbineCommands::uniform(model->num_turbines(), 2.0, 0.0);
  }
  io::CaseConfig config;
  std::unique_ptr<model::WindFarmModel> model;
  model::FlowState state;
  model::TurbineCommands commands;  ///< the inputs of the last step (C'_T 2, yaw 0 before the first)
  /// Serialises every use of model, state and commands from Python threads (SimLock).
  std::unique_ptr<std::mutex> mutex = std::make_unique<std::mutex>();
  /// The thread holding `mutex` (set and read under the GIL).
  std::thread::id owner;
};

/// "<wflab.Simulator 'name': nx x ny grid, N turbines, t = .. s, step ..>" (hold its SimLock).
std::string simulator_repr(const Simulator& s);

/// Holds a Simulator's mutex for one call. Construct with the GIL held: if another thread has the
/// simulator (it released the GIL for its work and may need it back to check for Ctrl-C), this
/// waits for it without the GIL, so the two calls run one after the other and never deadlock.
/// A call made again from inside the simulator's own call on the same thread (a Python signal
/// handler run by a Ctrl-C check) raises RuntimeError rather than wait for itself.
class SimLock {
 public:
  explicit SimLock(const Simulator& s) : s_(const_cast<Simulator&>(s)), lock_(*s.mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      if (s_.owner == std::this_thread::get_id())
        throw std::runtime_error("wflab.Simulator used from inside one of its own calls on the same thread");
      pybind11::gil_scoped_release release;
      lock_.lock();
    }
    s_.owner = std::this_thread::get_id();
  }
  ~SimLock() { s_.owner = std::thread::id(); }
  SimLock(const SimLock&) = delete;
  SimLock& operator=(const SimLock&) = delete;

 private:
  Simulator& s_;
  std::unique_lock<std::mutex> lock_;
};

/// Checks for Ctrl-C (PyErr_CheckSignals, with the GIL) from C++ work that runs without the GIL,
/// at most every 50 ms of wall time, so a long call stops within a fraction of a second of the
/// signal plus one step. Throws pybind11::error_already_set (KeyboardInterrupt) if a handler raised.
class InterruptCheck {
 public:
  void operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(50)) return;
    last_ = now;
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace wflab::py
