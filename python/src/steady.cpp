// wflab.SteadyFarm: the steady state of held inputs (model::SteadySolver, Newton on F_ss) and its
// exact gradient from the SFO sensitivity S = C K⁻¹ B + D (model::SteadySensitivity), in the
// style of FLORIS's FlorisModel (set, run, get_turbine_powers).
#include <pybind11/stl.h>

#include <numbers>
#include <optional>

#include "bindings.hpp"
#include "convert.hpp"
#include "simulator.hpp"
#include "wflab/io/input_schedule.hpp"
#include "wflab/model/sensitivity.hpp"
#include "wflab/model/steady_state.hpp"

namespace wflab::py {

namespace {
using namespace pybind11::literals;
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct SteadyFarm {
  explicit SteadyFarm(const io::CaseConfig& c)
      : sim(c), solver(*sim.model), sensitivity(*sim.model) {}
  Simulator sim;  // model, state (the last steady state: the next solve starts from it), inputs
  model::SteadySolver solver;
  model::SteadySensitivity sensitivity;
  std::optional<model::SteadyReport> report;  // of the last run(), for the current inputs
  bool linearized = false;  // sensitivity is linearized at the current state and inputs

  void linearize() {
    if (linearized) return;
    py::gil_scoped_release release;
    sensitivity.linearize(sim.state, sim.commands);
    linearized = true;
  }

  void require_solved() const {
    if (!report) throw std::logic_error("SteadyFarm: call run() after set() before asking for results");
  }
};
}  // namespace

void bind_steady(py::module_& m) {
  py::class_<SteadyFarm>(m, "SteadyFarm", R"(The steady state of a case for held inputs, with exact gradients.

    farm = wflab.SteadyFarm(case)
    farm.set(ct=2.0, yaw_deg=[25, 0, 0, ...])
    farm.run()                       # Newton on F_ss(X, q) = 0 (controllers.md eq. 0.2)
    farm.get_farm_power(); farm.get_turbine_powers(); farm.get_gradient()

Each run() starts from the previous steady state (uniform flow at first) and time-steps with the
inputs held where Newton does not yet reduce the residual.)")
      .def(py::init([](const io::CaseConfig& c) {
             py::gil_scoped_release release;  // the model's and the solvers' analyses
             return std::make_unique<SteadyFarm>(c);
           }),
           py::arg("case"))
      .def(
          "set",
          [](SteadyFarm& f, py::handle ct, py::handle yaw_deg) {
            const SimLock lock(f.sim);
            const std::size_t n = f.sim.model->num_turbines();
            model::TurbineCommands q = f.sim.commands;
            if (!ct.is_none()) per_turbine(ct, n, "ct", 1.0, q.ct_prime);
            if (!yaw_deg.is_none()) per_turbine(yaw_deg, n, "yaw_deg", kDegToRad, q.yaw);
            std::vector<double> yd(q.yaw);
            for (double& y : yd) y /= kDegToRad;
            io::check_input_ranges("ct", q.ct_prime, "yaw_deg", yd);
            f.sim.commands = std::move(q);
            f.report.reset();
            f.linearized = false;
          },
          py::arg("ct") = py::none(), py::arg("yaw_deg") = py::none(),
          "Sets C'_T and/or yaw [deg] (a number or one per turbine); the others keep their values (C'_T 2, yaw 0 at "
          "first). Results need a new run().")
      .def(
          "run",
          [](SteadyFarm& f, double rel_tol, long max_time_steps) {
            if (!(rel_tol > 0.0 && rel_tol < 1.0))
              throw ConfigError("rel_tol", std::to_string(rel_tol),
                                "a relative residual in (0, 1) (0 is never reached in floating point)");
            if (max_time_steps < 0)
              throw ConfigError("max_time_steps", std::to_string(max_time_steps), "a number of time steps >= 0");
            const SimLock lock(f.sim);
            model::SteadyOptions o;
            o.rel_tol = rel_tol;
            o.max_time_steps = max_time_steps;
            model::FlowState work = f.sim.state;
            model::SteadyReport rep;
            {
              py::gil_scoped_release release;
              InterruptCheck interrupted;
              o.interrupt = [&] { interrupted(); };
              rep = f.solver.solve(*f.sim.model, work, f.sim.commands, o);
            }
            if (!rep.converged)
              throw NumericalError(work.step, work.time_s, "steady solve (Newton on F_ss)",
                                   "not converged after " + std::to_string(rep.time_steps) + " time steps and " +
                                       std::to_string(rep.newton_iterations) + " Newton iterations (relative residual " +
                                       std::to_string(rep.residual) + ")");
            f.sim.state = std::move(work);
            f.report = rep;
            f.linearized = false;
            return py::dict("converged"_a = rep.converged, "residual"_a = rep.residual,
                            "newton_iterations"_a = rep.newton_iterations, "time_steps"_a = rep.time_steps);
          },
          py::arg("rel_tol") = 1e-12, py::arg("max_time_steps") = 40000,
          "Solves for the steady state of the set inputs. Returns {converged, residual (‖F_ss‖/‖rhs‖), "
          "newton_iterations, time_steps}. Raises wflab.NumericalError if it does not converge (the state is then the "
          "one from before the call), KeyboardInterrupt on Ctrl-C.")
      .def(
          "get_turbine_powers",
          [](const SteadyFarm& f) {
            const SimLock lock(f.sim);
            f.require_solved();
            return copy_array(f.sim.model->outputs(f.sim.state, f.sim.commands).power);
          },
          "Turbine powers [W] at the steady state (a new array).")
      .def(
          "get_farm_power",
          [](const SteadyFarm& f) {
            const SimLock lock(f.sim);
            f.require_solved();
            return f.sim.model->outputs(f.sim.state, f.sim.commands).total_power();
          },
          "Total power [W] at the steady state.")
      .def(
          "get_jacobian",
          [](SteadyFarm& f) {
            const SimLock lock(f.sim);
            f.require_solved();
            f.linearize();
            const Eigen::MatrixXd& s = f.sensitivity.forward();  // N x 2N, yaw per radian
            const auto n = static_cast<py::ssize_t>(s.rows());
            py::array_t<double> j({n, 2 * n});
            for (py::ssize_t r = 0; r < n; ++r)
              for (py::ssize_t c = 0; c < 2 * n; ++c) j.mutable_at(r, c) = s(r, c) * (c >= n ? kDegToRad : 1.0);
            return j;
          },
          "dP_i/dq_j at the steady state, shape (N, 2N): columns 0..N-1 per unit C'_T, N..2N-1 per degree of yaw "
          "(the exact implicit-function derivative S = C K⁻¹ B + D of SFO, controllers.md eq. 1.2).")
      .def(
          "get_gradient",
          [](SteadyFarm& f) {
            const SimLock lock(f.sim);
            f.require_solved();
            f.linearize();
            const Eigen::VectorXd w = Eigen::VectorXd::Ones(f.sensitivity.num_turbines());
            const Eigen::VectorXd& g = f.sensitivity.adjoint(w);  // Sᵀ1: 2N, yaw per radian
            const auto n = static_cast<std::size_t>(f.sensitivity.num_turbines());
            std::vector<double> ct(n), yaw(n);
            for (std::size_t t = 0; t < n; ++t) {
              ct[t] = g(static_cast<Eigen::Index>(t));
              yaw[t] = g(static_cast<Eigen::Index>(n + t)) * kDegToRad;
            }
            return py::dict("ct"_a = copy_array(ct), "yaw_deg"_a = copy_array(yaw));
          },
          "The gradient of the farm power at the steady state: {'ct': dP/dC'_T [W], 'yaw_deg': dP/dyaw [W/deg]}, one "
          "entry per turbine (one adjoint solve, Sᵀ1).")
      .def_property_readonly(
          "simulator", [](const SteadyFarm& f) {
            model::FlowState state;
            model::TurbineCommands commands;
            {
              const SimLock lock(f.sim);
              state = f.sim.state;
              commands = f.sim.commands;
            }
            py::gil_scoped_release release;
            auto c = std::make_unique<Simulator>(f.sim.config);
            c->state = std::move(state);
            c->commands = std::move(commands);
            return c;
          },
          "A Simulator at the current (steady) state, e.g. for its u, v fields or to step on from it.")
      .def_property_readonly("ct",
                             [](const SteadyFarm& f) {
                               const SimLock lock(f.sim);
                               return copy_array(f.sim.commands.ct_prime);
                             })
      .def_property_readonly("yaw_deg",
                             [](const SteadyFarm& f) {
                               const SimLock lock(f.sim);
                               std::vector<double> y(f.sim.commands.yaw);
                               for (double& v : y) v /= kDegToRad;
                               return copy_array(y);
                             })
      .def("__repr__", [](const SteadyFarm& f) {
        const SimLock lock(f.sim);
        std::string r = simulator_repr(f.sim);
        r.replace(0, std::string("<wflab.Simulator").size(), "<wflab.SteadyFarm");
        return r.substr(0, r.size() - 1) + (f.report ? ", solved>" : ", not solved>");
      });
}

}  // namespace wflab::py
