// wflab.run_closed_loop's core: a registered controller or a Python object in the loop, through
// harness::run_case (the code `wflab run` uses: same bounds, timing, metrics, summary, folder).
//
// A Python controller is one more control::Controller (STYLE §12): PyController calls the
// object's reset(setup) and update(measurements) holding the GIL only for the call; the run
// itself releases it.
#include <pybind11/stl.h>

#include <algorithm>
#include <numbers>
#include <sstream>

#include "bindings.hpp"
#include "convert.hpp"
#include "simulator.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/number.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/estimator_config.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/checkpoint.hpp"

namespace wflab::py {

namespace {
using namespace pybind11::literals;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// A Python value as the text of a controller setting (the form `--set key=value` takes).
std::string setting_text(py::handle v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (PyLong_Check(v.ptr())) return py::str(v).cast<std::string>();
  if (PyFloat_Check(v.ptr()) || (py::hasattr(v, "dtype") && py::hasattr(v, "item")))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();  // shortest text that reads back to the same double
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
    std::string s;
    for (auto e : v) s += (s.empty() ? "" : ",") + setting_text(e, key);
    return s;
  }
  throw ConfigError("controller." + key, py::repr(v).cast<std::string>(), "a number, bool, string or list of numbers");
}

void add_settings(control::Settings& s, py::handle d, const std::string& prefix) {
  for (auto item : d.cast<py::dict>()) {
    const std::string key = prefix + item.first.cast<std::string>();
    if (py::isinstance<py::dict>(item.second))
      add_settings(s, item.second, key + ".");
    else
      s.set(key, setting_text(item.second, key));
  }
}

// The controller is a Python object with reset(setup) and update(measurements) -> (ct, yaw_deg).
class PyController final : public control::Controller {
 public:
  explicit PyController(py::object obj) : obj_(std::move(obj)) {
    py::object cls = obj_.attr("__class__");
    name_ = "python:" + cls.attr("__qualname__").cast<std::string>();
    needs_flow_ = py::hasattr(obj_, "needs_flow_estimate") && obj_.attr("needs_flow_estimate").cast<bool>();
    if (!py::hasattr(obj_, "update"))
      throw ConfigError("controller", py::repr(obj_).cast<std::string>(),
                        "a registered controller name or an object with reset(setup) and update(measurements)");
    update_ = obj_.attr("update");
  }
  ~PyController() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
    update_ = py::object();
    measurements_ = py::object();
  }

  [[nodiscard]] std::string_view name() const override { return name_; }
  [[nodiscard]] bool needs_flow_estimate() const override { return needs_flow_; }

  void reset(const control::ControlSetup& setup) override {
    py::gil_scoped_acquire gil;
    n_ = setup.n_turbines;
    py::object ns = py::module_::import("types").attr("SimpleNamespace");
    py::object none = py::none();
    measurements_ = ns("k"_a = 0, "t_s"_a = 0.0, "power_w"_a = none, "ct"_a = none, "yaw_deg"_a = none,
                       "total_power_w"_a = 0.0, "flow"_a = none);
    std::vector<double> ct0 = setup.initial_commands.ct_prime, yaw0;
    for (double y : setup.initial_commands.yaw) yaw0.push_back(y * kRadToDeg);
    py::object s = ns("n_turbines"_a = n_, "dt_s"_a = setup.dt_s, "start_time_s"_a = setup.start_time_s,
                      "ct_min"_a = setup.bounds.ct_min, "ct_max"_a = setup.bounds.ct_max,
                      "yaw_min_deg"_a = degrees_as_given(setup.bounds.yaw_min), "yaw_max_deg"_a = degrees_as_given(setup.bounds.yaw_max),
                      "initial_ct"_a = copy_array(ct0), "initial_yaw_deg"_a = copy_array(yaw0));
    if (py::hasattr(obj_, "reset")) obj_.attr("reset")(s);
  }

  model::TurbineCommands update(const control::Measurements& m) override {
    py::gil_scoped_acquire gil;
    // New read-only arrays every call, owning their memory (STYLE §12): a controller may keep
    // them (a history of measurements), also after the run, and they never change.
    py::array_t<double> power(static_cast<py::ssize_t>(n_)), ct(static_cast<py::ssize_t>(n_)),
        yaw_deg(static_cast<py::ssize_t>(n_));
    double total = 0;
    for (std::size_t t = 0; t < n_; ++t) {
      power.mutable_data()[t] = m.power_w[t];
      total += m.power_w[t];
      ct.mutable_data()[t] = m.applied->ct_prime[t];
      yaw_deg.mutable_data()[t] = m.applied->yaw[t] * kRadToDeg;
    }
    for (auto* a : {&power, &ct, &yaw_deg}) py::detail::array_proxy(a->ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    py::setattr(measurements_, "power_w", power);
    py::setattr(measurements_, "ct", ct);
    py::setattr(measurements_, "yaw_deg", yaw_deg);
    py::setattr(measurements_, "k", py::int_(m.k));
    py::setattr(measurements_, "t_s", py::float_(m.t_s));
    py::setattr(measurements_, "total_power_w", py::float_(total));
    if (needs_flow_) {
      const auto* f = m.flow_estimate;
      py::object ns = py::module_::import("types").attr("SimpleNamespace");
      // Copies: the estimate is the harness's buffer and changes every step.
      py::array_t<double> u({f->nx, f->ny}), v({f->nx, f->ny});
      std::copy(f->u.begin(), f->u.end(), u.mutable_data());
      std::copy(f->v.begin(), f->v.end(), v.mutable_data());
      py::setattr(measurements_, "flow", ns("u"_a = u, "v"_a = v, "time_s"_a = f->time_s));
    }
    py::object r = update_(measurements_);
    if (!py::isinstance<py::tuple>(r) && !py::isinstance<py::list>(r))
      throw ConfigError("controller " + name_ + ".update()", py::repr(r).cast<std::string>(), "a (ct, yaw_deg) pair");
    py::sequence seq = r.cast<py::sequence>();
    if (py::len(seq) != 2)
      throw ConfigError("controller " + name_ + ".update()", py::repr(r).cast<std::string>(), "a (ct, yaw_deg) pair");
    model::TurbineCommands q;
    per_turbine(seq[0], n_, name_ + ".update() ct", 1.0, q.ct_prime);
    per_turbine(seq[1], n_, name_ + ".update() yaw_deg", kDegToRad, q.yaw);
    return q;
  }

  [[nodiscard]] nlohmann::json config_json() const override {
    py::gil_scoped_acquire gil;
    nlohmann::json j = {{"python_class", name_.substr(7)}, {"repr", py::repr(obj_).cast<std::string>()}};
    if (py::hasattr(obj_, "config")) {
      try {
        j["config"] = to_json(obj_.attr("config"), "config");
      } catch (const ConfigError&) {
      }
    }
    return j;
  }

 private:
  py::object obj_, update_, measurements_;
  std::string name_;
  bool needs_flow_ = false;
  std::size_t n_ = 0;
};

py::tuple run(const io::CaseConfig& config, py::handle controller, py::handle settings, double duration_s,
              py::handle state, py::handle out, const std::string& estimator, py::handle estimator_config,
              long snapshot_every, bool compare_greedy, py::handle faults) {
  harness::RunRequest req;
  req.config = config;
  // The estimator's settings: the shape of an --estimator-config file, as a dict (None: defaults).
  req.estimator = io::estimator_settings_from_json(
      estimator_config.is_none() ? nlohmann::ordered_json() : nlohmann::ordered_json(to_json(estimator_config, "estimator_config")),
      estimator, "estimator_config");
  if (!faults.is_none()) {  // a list of dicts, as a --faults file's faults: list
    std::vector<ConfigIssue> issues;
    req.perturb.faults = io::read_faults(nlohmann::ordered_json(to_json(faults, "faults")), "faults", "faults", issues);
    if (!issues.empty()) throw ConfigError(std::move(issues));
  }
  req.compare_with_greedy = compare_greedy;
  req.steps = harness::steps_for(duration_s, config.model.dt, "duration_s");
  if (snapshot_every < 0)
    throw ConfigError("snapshot_every", std::to_string(snapshot_every), "a number of steps N >= 0 (0 = none)");
  std::unique_ptr<control::Controller> c;
  if (py::isinstance<py::str>(controller)) {
    req.controller_name = controller.cast<std::string>();
    control::Settings s(req.controller_name);
    if (!settings.is_none()) {
      if (!py::isinstance<py::dict>(settings))
        throw ConfigError("settings", py::repr(settings).cast<std::string>(), "a dict of the controller's settings");
      add_settings(s, settings, "");
    }
    c = control::make_controller(req.controller_name, s);
  } else {
    if (!settings.is_none())
      throw ConfigError("settings", py::repr(settings).cast<std::string>(),
                        "None for a Python controller (settings go to the object itself)");
    c = std::make_unique<PyController>(py::reinterpret_borrow<py::object>(controller));
    req.controller_name = std::string(c->name());
  }
  if (py::isinstance<Simulator>(state)) {
    const auto& s = state.cast<const Simulator&>();
    if (io::physics_fingerprint(s.config.model) != io::physics_fingerprint(config.model))
      throw ConfigError("state", "a Simulator of case '" + s.config.name + "'", "a state of this case's physics");
    const SimLock lock(s);
    req.start_state = s.state;
  } else if (py::isinstance<py::str>(state)) {
    const model::Grid g(config.model.length_x, config.model.length_y, config.model.nx, config.model.ny);
    req.start_state = io::load_checkpoint(state.cast<std::string>(), g.nx(), g.ny(), g.n(),
                                          io::physics_fingerprint(config.model), "state");
    req.run_meta["load_state"] = state.cast<std::string>();
  } else if (!state.is_none()) {
    throw ConfigError("state", py::repr(state).cast<std::string>(), "None (uniform flow), a Simulator or a checkpoint path");
  }
  if (!out.is_none()) req.out_dir = std::filesystem::path(py::str(out).cast<std::string>());
  req.snapshot_every = snapshot_every;
  req.run_meta["duration_s"] = duration_s;
  req.controller_meta["from"] = "python";

  // Ctrl-C reaches Python between steps of the run and of its greedy baseline (run_case calls
  // `progress` in both); a KeyboardInterrupt propagates and nothing is written.
  InterruptCheck interrupted;
  const harness::ProgressCallback check_signals = [&](long, long, const model::TurbineOutputs&) { interrupted(); };
  harness::RunResult res;
  std::unique_ptr<Simulator> final_sim;
  {
    py::gil_scoped_release release;
    res = harness::run_case(req, *c, check_signals);
    final_sim = std::make_unique<Simulator>(config);
  }
  final_sim->state = std::move(res.final_state);
  final_sim->commands = res.record.last_commands;
  return py::make_tuple(timeseries_columns(res.timeseries), from_json(harness::to_json(res.summary)),
                        py::cast(final_sim.release(), py::return_value_policy::take_ownership));
}
}  // namespace

void bind_closed_loop(py::module_& m) {
  m.def("_run_closed_loop", &run, py::arg("case"), py::arg("controller"), py::arg("settings"), py::arg("duration_s"),
        py::arg("state"), py::arg("out"), py::arg("estimator"), py::arg("estimator_config"), py::arg("snapshot_every"), py::arg("compare_greedy"),
        py::arg("faults"), "(columns, summary, final Simulator) of one closed-loop run; see wflab.run_closed_loop.");
}

}  // namespace wflab::py
