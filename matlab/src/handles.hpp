#pragma once
// The C++ objects behind MATLAB/Octave handles. The gateway owns each object in one table, keyed
// by a 64-bit id that is never reused: the high 32 bits are drawn when the MEX file is loaded, the
// low 32 bits count up. The wflab_handle class (matlab/wflab_handle.m) holds the id and frees the
// object when MATLAB/Octave deletes it (clear, going out of scope, delete()). An id that is not in
// the table (freed, from before the MEX file was cleared, or made up) is a HandleError, never a
// dangling pointer.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <unordered_map>

#include "mex.h"
#include "wflab/io/case_config.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/optim/steady_optimizer.hpp"

namespace wflab::mex {

/// A stale or wrong handle (reported as the error identifier wflab:handle).
class HandleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Anything a handle can own.
struct Object {
  virtual ~Object() = default;
  [[nodiscard]] virtual const char* kind() const = 0;
};

/// The plant of wflab_simulator: a case, its model and one flow state.
struct Simulator final : Object {
  explicit Simulator(const io::CaseConfig& c);
  [[nodiscard]] const char* kind() const override { return "simulator"; }
  io::CaseConfig config;
  std::unique_ptr<model::WindFarmModel> model;
  model::FlowState state;
  model::TurbineCommands commands;  ///< the inputs of the last step (C'_T 2, yaw 0 before the first)
  std::vector<double> yaw_deg;      ///< scratch: this step's yaw [deg], for the range check
};

/// The steady solve of wflab_steady: optim::SteadyObjective (Newton from the previous steady state).
struct Steady final : Object {
  explicit Steady(const io::CaseConfig& c);
  [[nodiscard]] const char* kind() const override { return "steady"; }
  io::CaseConfig config;
  optim::SteadyObjective objective;
};

/// Adds `o` to the table; returns its id.
std::uint64_t add_object(std::unique_ptr<Object> o);
/// The object of the handle `h` (a wflab_handle object, or its uint64 id) if it is a live `T`.
/// @throws HandleError naming `what` if h is not a handle, is stale, or is of another kind.
template <class T>
T& get_object(const mxArray* h, const char* what);
/// Frees the object of handle h; false (and nothing happens) if there is none. Never throws.
bool free_object(const mxArray* h) noexcept;
/// The number of live objects.
std::size_t live_objects() noexcept;
/// Frees every object (registered with mexAtExit: clearing the MEX file frees them all).
void free_all_objects() noexcept;
/// A new uint64 scalar holding id.
mxArray* id_array(std::uint64_t id);

Object& get_any(const mxArray* h, const char* what);

template <class T>
T& get_object(const mxArray* h, const char* what) {
  Object& o = get_any(h, what);
  T* t = dynamic_cast<T*>(&o);
  if (t == nullptr)
    throw HandleError(std::string(what) + ": a wflab " + o.kind() + " handle was given where a " +
                      (std::is_same_v<T, Simulator> ? "simulator" : "steady") + " handle is needed");
  return *t;
}

}  // namespace wflab::mex
