// wflab.Simulator: the plant (model::WindFarmModel) with one flow state, stepped from Python.
#include "simulator.hpp"

#include <pybind11/stl.h>

#include <cstring>
#include <numbers>
#include <sstream>

#include "bindings.hpp"
#include "convert.hpp"
#include "wflab/control/fixed.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/input_schedule.hpp"

namespace wflab::py {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

// An open-loop schedule from `inputs`: None (hold the last inputs), a (ct, yaw_deg) pair, a dict
// {"t_s", "ct", "yaw_deg"} of rows, or the path of a schedule CSV (the CLI's --inputs).
control::InputSchedule schedule_from(py::handle inputs, const Simulator& s, std::string& description) {
  const std::size_t n = s.model->num_turbines();
  const double t0 = s.state.time_s;
  if (inputs.is_none()) {
    description = "python: the last inputs held";
    control::InputSchedule sch;
    sch.times_s = {-std::numeric_limits<double>::infinity()};
    sch.commands = {s.commands};
    return sch;
  }
  if (py::isinstance<py::str>(inputs)) {
    description = inputs.cast<std::string>();
    return io::read_input_schedule(description, n, t0);
  }
  if (py::isinstance<py::dict>(inputs)) {
    py::dict d = inputs.cast<py::dict>();
    for (const char* k : {"t_s", "ct", "yaw_deg"})
      if (!d.contains(k)) throw ConfigError(std::string("inputs.") + k, "missing", "a dict with t_s, ct and yaw_deg rows");
    std::vector<double> t;
    per_turbine(d["t_s"], py::len(d["t_s"]), "inputs.t_s", 1.0, t);
    std::vector<std::vector<double>> ct(t.size()), yaw(t.size());
    py::sequence cts = py::reinterpret_borrow<py::sequence>(py::module_::import("numpy").attr("atleast_2d")(d["ct"]));
    py::sequence yaws = py::reinterpret_borrow<py::sequence>(py::module_::import("numpy").attr("atleast_2d")(d["yaw_deg"]));
    if (py::len(cts) != t.size() || py::len(yaws) != t.size())
      throw ConfigError("inputs", std::to_string(t.size()) + " times, " + std::to_string(py::len(cts)) + " ct rows, " +
                                      std::to_string(py::len(yaws)) + " yaw_deg rows",
                        "one ct row and one yaw_deg row per time");
    for (std::size_t r = 0; r < t.size(); ++r) {
      per_turbine(cts[r], n, "inputs.ct[" + std::to_string(r) + "]", 1.0, ct[r]);
      per_turbine(yaws[r], n, "inputs.yaw_deg[" + std::to_string(r) + "]", 1.0, yaw[r]);
    }
    description = "python: " + std::to_string(t.size()) + " rows";
    return io::schedule_from_rows("inputs", t, ct, yaw, n, t0);
  }
  if (py::isinstance<py::tuple>(inputs) && py::len(inputs) == 2) {
    py::tuple p = inputs.cast<py::tuple>();
    std::vector<std::vector<double>> ct(1), yaw(1);
    per_turbine(p[0], n, "inputs[0] (ct)", 1.0, ct[0]);
    per_turbine(p[1], n, "inputs[1] (yaw_deg)", 1.0, yaw[0]);
    description = "python: constant";
    return io::schedule_from_rows("inputs", {t0}, ct, yaw, n, t0);
  }
  throw ConfigError("inputs", py::repr(inputs).cast<std::string>(),
                    "None, a (ct, yaw_deg) pair, a dict of t_s/ct/yaw_deg rows, or a schedule CSV path");
}


// The inputs of a call: the last inputs where `ct`/`yaw_deg` is None, checked against the plant's
// ranges before anything changes (a refused call changes nothing).
model::TurbineCommands inputs_of(const Simulator& s, py::handle ct, py::handle yaw_deg) {
  const std::size_t n = s.model->num_turbines();
  model::TurbineCommands q = s.commands;
  if (!ct.is_none()) per_turbine(ct, n, "ct", 1.0, q.ct_prime);
  if (!yaw_deg.is_none()) per_turbine(yaw_deg, n, "yaw_deg", kDegToRad, q.yaw);
  for (std::size_t t = 0; t < n; ++t) {
    if (!(q.ct_prime[t] >= 0.0 && q.ct_prime[t] <= 10.0) || !(std::abs(q.yaw[t]) < std::numbers::pi / 2)) {
      std::vector<double> yd(q.yaw);
      for (double& y : yd) y /= kDegToRad;
      io::check_input_ranges("ct", q.ct_prime, "yaw_deg", yd);
    }
  }
  return q;
}

// A copy of a field (rows x cols, C order) as a new read-only array: the state's buffers are
// swapped with the model's scratch by step() and replaced by advance()/run(), so no view of them
// is handed out (STYLE §12; 8 kB for the paper's 50 x 25 grid, well under a step's cost).
py::array_t<double> field_copy(const std::vector<double>& f, int nx, int ny) {
  py::array_t<double> a({static_cast<py::ssize_t>(nx), static_cast<py::ssize_t>(ny)});
  std::copy(f.begin(), f.end(), a.mutable_data());
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// `read` (a function of the simulator) called under the simulator's lock: a property.
template <class Read>
auto locked(Read read) {
  return [read](const Simulator& s) {
    const SimLock lock(s);
    return read(s);
  };
}

// A new Simulator of `config` at `state` with `commands`; the model is built without the GIL.
Simulator make_simulator(const io::CaseConfig& config, model::FlowState state, model::TurbineCommands commands) {
  py::gil_scoped_release release;
  Simulator c(config);
  c.state = std::move(state);
  c.commands = std::move(commands);
  return c;
}
}  // namespace

std::string simulator_repr(const Simulator& s) {
  std::ostringstream os;
  os << "<wflab.Simulator '" << s.config.name << "': " << s.config.model.nx << " x " << s.config.model.ny << " grid, "
     << s.model->num_turbines() << " turbines, t = " << s.state.time_s << " s, step " << s.state.step << ">";
  return os.str();
}

void bind_simulator(py::module_& m) {
  py::class_<Simulator>(m, "Simulator", R"(The plant: the WFSim flow model of a case and one flow state.

Starts from uniform flow (spec §5.1) at t = 0. step() advances one time step; run() many, through
the C++ harness, returning the columns of the CLI's timeseries.csv. Field arrays u, v, p have shape
(nx, ny): element [i-1, j-1] is the spec's u[i][j] (1-based), reported at the primary node
(x_m[i-1], y_m[j-1]); u and v are staggered (u on x-faces, v on y-faces: docs/outputs.md).

Inputs: step(), advance(), run() and outputs() hold the last inputs for any argument left None
(C'_T 2 and yaw 0 before the first step). Long calls (building the model, stepping, running)
release the GIL and stop with KeyboardInterrupt on Ctrl-C; calls from several threads on one
Simulator run one after the other.)")
      .def(py::init([](const io::CaseConfig& c) {
             py::gil_scoped_release release;
             return std::make_unique<Simulator>(c);
           }),
           py::arg("case"))
      .def(
          "step",
          [](Simulator& s, py::handle ct, py::handle yaw_deg) {
            const SimLock lock(s);
            model::TurbineCommands q = inputs_of(s, ct, yaw_deg);
            model::TurbineOutputs out;
            {
              py::gil_scoped_release release;
              out = s.model->step(s.state, q);  // unchanged state on a NumericalError
            }
            s.commands = std::move(q);
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("ct") = py::none(), py::arg("yaw_deg") = py::none(),
          R"(One time step with C'_T `ct` and yaw `yaw_deg` [deg] (a number for every turbine or one per
turbine; None: the last inputs). Returns (power_w, rotor_u_ms), new arrays: the turbine powers [W]
and rotor-mean u [m/s] of this step, computed from the state at its start (spec §4.3), as in
timeseries.csv. Raises wflab.ConfigError for inputs out of range (C'_T in [0, 10], |yaw| < 90),
wflab.NumericalError on a numerical failure; either way state and inputs are unchanged.)")
      .def(
          "advance",
          [](Simulator& s, long steps, py::handle ct, py::handle yaw_deg) {
            if (steps < 1) throw ConfigError("steps", std::to_string(steps), "a number of steps >= 1");
            const SimLock lock(s);
            model::TurbineCommands q = inputs_of(s, ct, yaw_deg);
            model::TurbineOutputs out;
            model::FlowState work = s.state;
            {
              py::gil_scoped_release release;
              InterruptCheck interrupted;
              for (long k = 0; k < steps; ++k) {
                out = s.model->step(work, q);
                interrupted();
              }
            }
            s.state = std::move(work);
            s.commands = std::move(q);
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("steps"), py::arg("ct") = py::none(), py::arg("yaw_deg") = py::none(),
          "`steps` time steps with constant inputs (None: the last inputs), in C++ without recording (fast-forward). "
          "Returns the (power_w, rotor_u_ms) of the last step. On a wflab.NumericalError or KeyboardInterrupt the "
          "state and inputs are those from before the call.")
      .def(
          "run",
          [](Simulator& s, double duration_s, py::handle inputs) {
            const long steps = harness::steps_for(duration_s, s.config.model.dt, "duration_s");
            if (s.model->num_turbines() == 0)
              throw ConfigError("case", s.config.name, "a case with at least one turbine for run() (step() works without)");
            const SimLock lock(s);
            std::string description;
            control::Fixed fixed(schedule_from(inputs, s, description), description);
            const control::ControlSetup setup = harness::make_setup(s.config, s.state.time_s, true);
            fixed.reset(setup);
            harness::Estimator est("perfect");
            io::TimeseriesRecorder rec(s.model->num_turbines(), harness::extra_columns(fixed));
            model::FlowState work = s.state;  // a failed run leaves the simulator where it was
            harness::ClosedLoopRecord cl;
            {
              py::gil_scoped_release release;
              InterruptCheck interrupted;
              const harness::ProgressCallback check = [&](long, long, const model::TurbineOutputs&) { interrupted(); };
              cl = harness::run_closed_loop(*s.model, work, fixed, est, setup, steps, rec, check);
            }
            s.state = std::move(work);
            s.commands = cl.last_commands;
            return timeseries_columns(rec);
          },
          py::arg("duration_s"), py::arg("inputs") = py::none(),
          R"(Runs `duration_s` seconds open loop through the C++ harness, exactly as `wflab run` does, and
returns the columns of timeseries.csv as a dict of numpy arrays (t_s, P_total_W, P_1_W.., U_1_ms..,
CT_1.., yaw_1_deg.., update_s). `inputs`: None (hold the last inputs; C'_T 2, yaw 0 before any),
a (ct, yaw_deg) pair, a dict {"t_s": [...], "ct": rows, "yaw_deg": rows} (each row holds from its
t_s on; the first at or before time_s), or the path of a schedule CSV (the CLI's --inputs).
On a wflab.NumericalError or KeyboardInterrupt the simulator keeps its state from before the call.)")
      .def_property_readonly("case", [](const Simulator& s) { return s.config; })
      .def_property_readonly("n_turbines", [](const Simulator& s) { return s.model->num_turbines(); })
      .def_property_readonly(
          "time_s",
          locked([](const Simulator& s) { return s.state.time_s; }),
          "Simulated time [s].")
      .def_property_readonly(
          "step_count",
          locked([](const Simulator& s) { return s.state.step; }),
          "Steps since the uniform start (the checkpoint's step).")
      .def_property_readonly(
          "u",
          locked([](const Simulator& s) { return field_copy(s.state.u, s.state.nx, s.state.ny); }),
          "u [m/s], shape (nx, ny): a new read-only array (a copy of the current state; it stays as it is when the "
          "simulator steps on).")
      .def_property_readonly(
          "v",
          locked([](const Simulator& s) { return field_copy(s.state.v, s.state.nx, s.state.ny); }),
          "v [m/s], shape (nx, ny): a new read-only array (a copy of the current state).")
      .def_property_readonly(
          "p",
          locked([](const Simulator& s) { return field_copy(s.state.p, s.state.nx, s.state.ny); }),
          "p [Pa], shape (nx, ny) (ghost-updated field, spec §5.4): a new read-only array (a copy of the current state).")
      .def_property_readonly(
          "x_m",
          [](const Simulator& s) {
            std::vector<double> x(static_cast<std::size_t>(s.model->grid().nx()));
            for (int i = 1; i <= s.model->grid().nx(); ++i) x[static_cast<std::size_t>(i - 1)] = s.model->grid().x(i);
            return copy_array(x);
          },
          "Primary node x coordinates [m], length nx (a new array).")
      .def_property_readonly(
          "y_m",
          [](const Simulator& s) {
            std::vector<double> y(static_cast<std::size_t>(s.model->grid().ny()));
            for (int j = 1; j <= s.model->grid().ny(); ++j) y[static_cast<std::size_t>(j - 1)] = s.model->grid().y(j);
            return copy_array(y);
          },
          "Primary node y coordinates [m], length ny (a new array).")
      .def_property_readonly(
          "ct",
          locked([](const Simulator& s) { return copy_array(s.commands.ct_prime); }),
          "C'_T of the last step (2 before the first): the inputs a call holds when given None.")
      .def_property_readonly(
          "yaw_deg", locked([](const Simulator& s) {
            std::vector<double> y(s.commands.yaw);
            for (double& v : y) v /= kDegToRad;
            return copy_array(y);
          }),
          "Yaw [deg] of the last step (0 before the first).")
      .def(
          "outputs",
          [](const Simulator& s, py::handle ct, py::handle yaw_deg) {
            const SimLock lock(s);
            const model::TurbineCommands q = inputs_of(s, ct, yaw_deg);
            const auto out = s.model->outputs(s.state, q);
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("ct") = py::none(), py::arg("yaw_deg") = py::none(),
          "(power_w, rotor_u_ms) of the current state with these inputs (None: the last inputs), without stepping.")
      .def(
          "copy",
          [](const Simulator& s) {
            model::FlowState state;
            model::TurbineCommands commands;
            {
              const SimLock lock(s);
              state = s.state;
              commands = s.commands;
            }
            return make_simulator(s.config, std::move(state), std::move(commands));
          },
          "An independent simulator with the same case, state and last inputs.")
      .def(
          "save_state",
          [](const Simulator& s, const std::string& path) {
            const SimLock lock(s);
            py::gil_scoped_release release;
            io::save_checkpoint(path, s.state, io::physics_fingerprint(s.config.model));
          },
          py::arg("path"), "Writes the state as a checkpoint (the CLI's --save-state format), atomically.")
      .def_static(
          "load_state",
          [](const io::CaseConfig& c, const std::string& path) {
            py::gil_scoped_release release;
            auto s = std::make_unique<Simulator>(c);
            const auto& g = s->model->grid();
            s->state = io::load_checkpoint(path, g.nx(), g.ny(), g.n(), io::physics_fingerprint(c.model), "path");
            return s;
          },
          py::arg("case"), py::arg("path"),
          "A simulator at the state of a checkpoint (from save_state or `wflab run --save-state`) of this case. "
          "Raises wflab.ConfigError if the file is not a checkpoint of this case.")
      .def("__repr__", locked(simulator_repr));
}

}  // namespace wflab::py
