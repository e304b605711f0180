// wflab.Simulator: the plant (model::WindFarmModel) with one flow state, stepped from Python.
#include "simulator.hpp"

#include <pybind11/stl.h>

#include <cstring>
#include <numbers>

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
}  // namespace

void bind_simulator(py::module_& m) {
  py::class_<Simulator>(m, "Simulator", R"(The plant: the WFSim flow model of a case and one flow state.

Starts from uniform flow (spec §5.1) at t = 0. step() advances one time step; run() many, through
the C++ harness, returning the columns of the CLI's timeseries.csv. Field arrays u, v, p have shape
(nx, ny): element [i-1, j-1] is the spec's u[i][j] (1-based), reported at the primary node
(x_m[i-1], y_m[j-1]); u and v are staggered (u on x-faces, v on y-faces: docs/outputs.md).)")
      .def(py::init<const io::CaseConfig&>(), py::arg("case"))
      .def(
          "step",
          [](Simulator& s, py::handle ct, py::handle yaw_deg) {
            const std::size_t n = s.model->num_turbines();
            per_turbine(ct, n, "ct", 1.0, s.commands.ct_prime);
            per_turbine(yaw_deg, n, "yaw_deg", kDegToRad, s.commands.yaw);
            for (std::size_t t = 0; t < n; ++t) {
              if (!(s.commands.ct_prime[t] >= 0.0 && s.commands.ct_prime[t] <= 10.0) ||
                  !(std::abs(s.commands.yaw[t]) < std::numbers::pi / 2)) {
                std::vector<double> yd(s.commands.yaw);
                for (double& y : yd) y /= kDegToRad;
                io::check_input_ranges("ct", s.commands.ct_prime, "yaw_deg", yd);
              }
            }
            model::TurbineOutputs out;
            {
              py::gil_scoped_release release;
              out = s.model->step(s.state, s.commands);
            }
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("ct") = 2.0, py::arg("yaw_deg") = 0.0,
          R"(One time step with C'_T `ct` and yaw `yaw_deg` [deg] (a number for every turbine or one per
turbine). Returns (power_w, rotor_u_ms), new arrays: the turbine powers [W] and rotor-mean u [m/s]
of this step, computed from the state at its start (spec §4.3), as in timeseries.csv.
Raises wflab.ConfigError for inputs out of range (C'_T in [0, 10], |yaw| < 90), wflab.NumericalError
(state unchanged) on a numerical failure.)")
      .def(
          "advance",
          [](Simulator& s, long steps, py::handle ct, py::handle yaw_deg) {
            if (steps < 1) throw ConfigError("steps", std::to_string(steps), "a number of steps >= 1");
            const std::size_t n = s.model->num_turbines();
            model::TurbineCommands q;
            per_turbine(ct, n, "ct", 1.0, q.ct_prime);
            per_turbine(yaw_deg, n, "yaw_deg", kDegToRad, q.yaw);
            std::vector<double> yd(q.yaw);
            for (double& y : yd) y /= kDegToRad;
            io::check_input_ranges("ct", q.ct_prime, "yaw_deg", yd);
            model::TurbineOutputs out;
            model::FlowState work = s.state;
            {
              py::gil_scoped_release release;
              for (long k = 0; k < steps; ++k) out = s.model->step(work, q);
            }
            s.state = std::move(work);
            s.commands = std::move(q);
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("steps"), py::arg("ct") = 2.0, py::arg("yaw_deg") = 0.0,
          "`steps` time steps with constant inputs, in C++ without recording (fast-forward). Returns the (power_w, "
          "rotor_u_ms) of the last step. On a wflab.NumericalError the state is the one from before the call.")
      .def(
          "run",
          [](Simulator& s, double duration_s, py::handle inputs) {
            const long steps = harness::steps_for(duration_s, s.config.model.dt, "duration_s");
            if (s.model->num_turbines() == 0)
              throw ConfigError("case", s.config.name, "a case with at least one turbine for run() (step() works without)");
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
              cl = harness::run_closed_loop(*s.model, work, fixed, est, setup, steps, rec);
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
On a wflab.NumericalError the simulator keeps its state from before the call.)")
      .def_property_readonly("case", [](const Simulator& s) { return s.config; })
      .def_property_readonly("n_turbines", [](const Simulator& s) { return s.model->num_turbines(); })
      .def_property_readonly("time_s", [](const Simulator& s) { return s.state.time_s; }, "Simulated time [s].")
      .def_property_readonly("step_count", [](const Simulator& s) { return s.state.step; },
                             "Steps since the uniform start (the checkpoint's step).")
      .def_property_readonly(
          "u", [](py::object self) {
            auto& s = self.cast<Simulator&>();
            return view_2d(s.state.u.data(), s.state.nx, s.state.ny, self);
          },
          "u [m/s], shape (nx, ny): a read-only view of the current state, valid until the next step (copy to keep).")
      .def_property_readonly(
          "v", [](py::object self) {
            auto& s = self.cast<Simulator&>();
            return view_2d(s.state.v.data(), s.state.nx, s.state.ny, self);
          },
          "v [m/s], shape (nx, ny): a read-only view, valid until the next step.")
      .def_property_readonly(
          "p", [](py::object self) {
            auto& s = self.cast<Simulator&>();
            return view_2d(s.state.p.data(), s.state.nx, s.state.ny, self);
          },
          "p [Pa], shape (nx, ny) (ghost-updated field, spec §5.4): a read-only view, valid until the next step.")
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
      .def_property_readonly("ct", [](const Simulator& s) { return copy_array(s.commands.ct_prime); },
                             "C'_T of the last step (2 before the first).")
      .def_property_readonly(
          "yaw_deg",
          [](const Simulator& s) {
            std::vector<double> y(s.commands.yaw);
            for (double& v : y) v /= kDegToRad;
            return copy_array(y);
          },
          "Yaw [deg] of the last step (0 before the first).")
      .def(
          "outputs",
          [](const Simulator& s, py::handle ct, py::handle yaw_deg) {
            model::TurbineCommands q;
            per_turbine(ct, s.model->num_turbines(), "ct", 1.0, q.ct_prime);
            per_turbine(yaw_deg, s.model->num_turbines(), "yaw_deg", kDegToRad, q.yaw);
            const auto out = s.model->outputs(s.state, q);
            return py::make_tuple(copy_array(out.power), copy_array(out.rotor_u));
          },
          py::arg("ct") = 2.0, py::arg("yaw_deg") = 0.0,
          "(power_w, rotor_u_ms) of the current state with these inputs, without stepping.")
      .def(
          "copy",
          [](const Simulator& s) {
            Simulator c(s.config);
            c.state = s.state;
            c.commands = s.commands;
            return c;
          },
          "An independent simulator with the same case, state and last inputs.")
      .def(
          "save_state",
          [](const Simulator& s, const std::string& path) {
            io::save_checkpoint(path, s.state, io::physics_fingerprint(s.config.model));
          },
          py::arg("path"), "Writes the state as a checkpoint (the CLI's --save-state format), atomically.")
      .def_static(
          "load_state",
          [](const io::CaseConfig& c, const std::string& path) {
            Simulator s(c);
            const auto& g = s.model->grid();
            s.state = io::load_checkpoint(path, g.nx(), g.ny(), g.n(), io::physics_fingerprint(c.model), "path");
            return s;
          },
          py::arg("case"), py::arg("path"),
          "A simulator at the state of a checkpoint (from save_state or `wflab run --save-state`) of this case. "
          "Raises wflab.ConfigError if the file is not a checkpoint of this case.");
}

}  // namespace wflab::py
