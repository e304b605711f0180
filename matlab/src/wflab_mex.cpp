// wflab_mex: the MEX gateway of wflab for MATLAB and GNU Octave (docs/matlab.md). One library with
// two names: wflab_mex(command, ...), which the wflab_*.m functions beside it call, and
// wflab_step(sim, ct, yaw_deg) itself (a symbolic link to the same file, so the same loaded
// library and handle table; mexFunctionName() tells them apart): the step is called once per
// time step, and a .m wrapper would cost Octave about 15 µs a call (docs/matlab.md, Speed).
//
// Thin, as the Python binding (STYLE §12): cases are parsed and checked by io/ (the CLI's rules
// and messages), a run is harness::run_case, checkpoints are io/checkpoint, the steady solve is
// optim::SteadyObjective. The gateway converts arrays and errors, and owns the objects behind
// handles (handles.hpp).
//
// Errors: every C++ exception is caught here and becomes a MATLAB error with an identifier:
// wflab:config (ConfigError: bad input, the CLI's message), wflab:numerical (NumericalError),
// wflab:io (IoError), wflab:handle (a stale or wrong handle), wflab:internal (anything else).
// Raising the error does not return (MATLAB unwinds without running C++ destructors), so it happens
// only after every C++ object of the call has been destroyed.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "handles.hpp"
#include "mex.h"
#include "mx_convert.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/harness/estimator.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/estimator_config.hpp"
#include "wflab/io/fault_config.hpp"
#include "wflab/io/input_schedule.hpp"

namespace wflab::mex {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// The arguments of one call: arg(k) is nullptr past the end (every getter refuses it by name).
struct Args {
  int nrhs;
  const mxArray** prhs;
  int nlhs;
  mxArray** plhs;
  [[nodiscard]] const mxArray* arg(int k) const { return k < nrhs ? prhs[k] : nullptr; }
};

// A case from a file name (a case file, as `wflab run --case`) or a struct in the layout of a case
// file (wflab_case's output, or one written by hand): through the very parser of case files.
io::CaseConfig case_from(const mxArray* a, const std::string& key) {
  if (a != nullptr && mxIsChar(a)) {
    const std::string path = get_string(a, key);
    try {
      return io::load_case_file(path);
    } catch (const ConfigError& e) {
      // The CLI's message (apps/wflab load_case): every issue names the file.
      std::vector<ConfigIssue> issues = e.issues();
      for (auto& i : issues)
        if (i.key.find(path) == std::string::npos) i.key = path + ": " + i.key;
      throw ConfigError(std::move(issues));
    }
  }
  if (a != nullptr && mxIsStruct(a) && mxGetNumberOfElements(a) == 1)
    return io::parse_case_yaml(to_json(a, "").dump(1), "struct");
  throw ConfigError(key, describe(a), "a case file name or a case struct (from wflab_case)");
}

Simulator& simulator(const mxArray* h, const char* what) { return get_object<Simulator>(h, what); }

// The commands of one step from (ct, yaw_deg) arguments, checked against the plant's input
// ranges (C'_T in [0, 10], |yaw| < 90 deg) by io/ with the CLI's messages.
void read_commands(Simulator& s, const mxArray* ct, const mxArray* yaw_deg, model::TurbineCommands& q) {
  const std::size_t n = s.model->num_turbines();
  per_turbine(ct, n, "ct", 1.0, q.ct_prime);
  per_turbine(yaw_deg, n, "yaw_deg", 1.0, s.yaw_deg);
  io::check_input_ranges("ct", q.ct_prime, "yaw_deg", s.yaw_deg);
  q.yaw.resize(n);
  for (std::size_t t = 0; t < n; ++t) q.yaw[t] = s.yaw_deg[t] * kDegToRad;
}

mxArray* new_handle(std::unique_ptr<Object> o) { return id_array(add_object(std::move(o))); }

void cmd_case(const Args& a) { a.plhs[0] = from_json(io::case_to_json(case_from(a.arg(1), "case"))); }

void cmd_fingerprint(const Args& a) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(io::physics_fingerprint(case_from(a.arg(1), "case").model)));
  a.plhs[0] = mxCreateString(hex);
}

void cmd_simulator(const Args& a) { a.plhs[0] = new_handle(std::make_unique<Simulator>(case_from(a.arg(1), "case"))); }

void cmd_step(const Args& a) {
  Simulator& s = simulator(a.arg(1), "wflab_step");
  model::TurbineCommands q;
  const mxArray* ct = a.arg(2);
  const mxArray* yaw_deg = a.arg(3);
  if (ct == nullptr) {  // wflab_step(sim): greedy, C'_T 2 and yaw 0
    q.ct_prime.assign(s.model->num_turbines(), 2.0);
    q.yaw.assign(s.model->num_turbines(), 0.0);
  } else if (yaw_deg == nullptr) {
    per_turbine(ct, s.model->num_turbines(), "ct", 1.0, q.ct_prime);
    s.yaw_deg.assign(s.model->num_turbines(), 0.0);
    io::check_input_ranges("ct", q.ct_prime, "yaw_deg", s.yaw_deg);
    q.yaw.assign(s.model->num_turbines(), 0.0);
  } else {
    read_commands(s, ct, yaw_deg, q);
  }
  const model::TurbineOutputs out = s.model->step(s.state, q);  // NumericalError: state unchanged
  s.commands = std::move(q);
  a.plhs[0] = column(out.power);
  if (a.nlhs > 1) a.plhs[1] = column(out.rotor_u);
}

// `steps` steps with constant inputs in one C++ loop, without recording (fast-forward, as Python's
// Simulator.advance). On a NumericalError the state is the one from before the call.
void cmd_advance(const Args& a) {
  Simulator& s = simulator(a.arg(1), "wflab_advance");
  const double steps = get_scalar(a.arg(2), "steps");
  if (!(steps >= 1 && steps == static_cast<double>(static_cast<long>(steps))))
    throw ConfigError("steps", describe(a.arg(2)), "a whole number of steps >= 1");
  model::TurbineCommands q;
  read_commands(s, a.arg(3), a.arg(4), q);
  model::FlowState work = s.state;
  model::TurbineOutputs out;
  for (long k = 0; k < static_cast<long>(steps); ++k) out = s.model->step(work, q);
  s.state = std::move(work);
  s.commands = std::move(q);
  a.plhs[0] = column(out.power);
  if (a.nlhs > 1) a.plhs[1] = column(out.rotor_u);
}

void cmd_fields(const Args& a) {
  const Simulator& s = simulator(a.arg(1), "wflab_fields");
  const auto& g = s.model->grid();
  std::vector<double> x(static_cast<std::size_t>(g.nx())), y(static_cast<std::size_t>(g.ny()));
  for (int i = 1; i <= g.nx(); ++i) x[static_cast<std::size_t>(i - 1)] = g.x(i);
  for (int j = 1; j <= g.ny(); ++j) y[static_cast<std::size_t>(j - 1)] = g.y(j);
  std::vector<double> yaw_deg(s.commands.yaw);
  for (double& v : yaw_deg) v /= kDegToRad;
  const char* names[] = {"u", "v", "p", "x_m", "y_m", "time_s", "step", "ct", "yaw_deg"};
  mxArray* f = mxCreateStructMatrix(1, 1, 9, names);
  mxSetField(f, 0, "u", field_matrix(s.state.u, s.state.nx, s.state.ny));
  mxSetField(f, 0, "v", field_matrix(s.state.v, s.state.nx, s.state.ny));
  mxSetField(f, 0, "p", field_matrix(s.state.p, s.state.nx, s.state.ny));
  mxSetField(f, 0, "x_m", column(x));
  mxSetField(f, 0, "y_m", column(y));
  mxSetField(f, 0, "time_s", scalar(s.state.time_s));
  mxSetField(f, 0, "step", scalar(static_cast<double>(s.state.step)));
  mxSetField(f, 0, "ct", column(s.commands.ct_prime));
  mxSetField(f, 0, "yaw_deg", column(yaw_deg));
  a.plhs[0] = f;
}

void cmd_save_state(const Args& a) {
  const Simulator& s = simulator(a.arg(1), "wflab_save_state");
  io::save_checkpoint(get_string(a.arg(2), "path"), s.state, io::physics_fingerprint(s.config.model));
}

void cmd_load_state(const Args& a) {
  auto s = std::make_unique<Simulator>(case_from(a.arg(1), "case"));
  const auto& g = s->model->grid();
  s->state = io::load_checkpoint(get_string(a.arg(2), "path"), g.nx(), g.ny(), g.n(),
                                 io::physics_fingerprint(s->config.model), "path");
  a.plhs[0] = new_handle(std::move(s));
}

// A controller setting's text, the form `--set key=value` takes (numbers in shortest round-trip
// form, vectors as comma lists).
std::string setting_text(const mxArray* v, const std::string& key) {
  const nlohmann::json j = to_json(v, key);
  auto text = [&](const nlohmann::json& e) -> std::string {
    if (e.is_string()) return e.get<std::string>();
    if (e.is_boolean()) return e.get<bool>() ? "true" : "false";
    if (e.is_number()) return e.dump();
    throw ConfigError("settings." + key, describe(v), "a number, logical, text or vector of numbers");
  };
  if (!j.is_array()) return text(j);
  std::string s;
  for (const auto& e : j) {
    if (!s.empty()) s += ',';
    s += text(e);
  }
  return s;
}

void add_settings(control::Settings& s, const mxArray* st, const std::string& prefix) {
  for (int f = 0; f < mxGetNumberOfFields(st); ++f) {
    const std::string key = prefix + mxGetFieldNameByNumber(st, f);
    const mxArray* v = mxGetFieldByNumber(st, 0, f);
    if (v != nullptr && mxIsStruct(v) && mxGetNumberOfElements(v) == 1)
      add_settings(s, v, key + ".");
    else
      s.set(key, setting_text(v, key));
  }
}

bool get_flag(const mxArray* v, const std::string& key) {
  if (v == nullptr || !(mxIsLogical(v) || mxIsDouble(v)) || mxGetNumberOfElements(v) != 1)
    throw ConfigError(key, describe(v), "true or false");
  const double d = mxGetScalar(v);
  if (d != 0.0 && d != 1.0) throw ConfigError(key, describe(v), "true or false");
  return d == 1.0;
}

// wflab_run(case, name, value, ...): a registered controller through harness::run_case, as
// `wflab run --controller` and wflab.run_closed_loop do.
void cmd_run(const Args& a) {
  const std::vector<std::string> options = {"controller", "duration",   "state",          "settings",       "estimator",
                                            "estimator_config", "faults", "out", "save_state", "compare_greedy",
                                            "snapshot_every"};
  harness::RunRequest req;
  req.config = case_from(a.arg(1), "case");
  req.controller_name = "greedy";
  std::optional<double> duration;
  const mxArray* settings = nullptr;
  const mxArray* state = nullptr;
  const mxArray* estimator_config = nullptr;
  const mxArray* faults = nullptr;
  if ((a.nrhs - 2) % 2 != 0)
    throw ConfigError("wflab_run", describe(a.arg(a.nrhs - 1)), "name, value pairs after the case");
  for (int k = 2; k + 1 < a.nrhs; k += 2) {
    const std::string name = get_string(a.arg(k), "wflab_run option name");
    const mxArray* v = a.arg(k + 1);
    if (name == "controller") req.controller_name = get_string(v, name);
    else if (name == "duration") duration = get_scalar(v, name);
    else if (name == "state") state = v;
    else if (name == "settings") settings = v;
    else if (name == "estimator") req.estimator.name = get_string(v, name);
    else if (name == "estimator_config") estimator_config = v;
    else if (name == "faults") faults = v;
    else if (name == "out") req.out_dir = std::filesystem::path(get_string(v, name));
    else if (name == "save_state") req.save_state = std::filesystem::path(get_string(v, name));
    else if (name == "compare_greedy") req.compare_with_greedy = get_flag(v, name);
    else if (name == "snapshot_every") {
      const double n = get_scalar(v, name);
      if (!(n >= 0 && n == static_cast<double>(static_cast<long>(n))))
        throw ConfigError(name, describe(v), "a number of steps N >= 0 (0 = none)");
      req.snapshot_every = static_cast<long>(n);
    } else {
      const std::string hint = did_you_mean(name, options);
      throw ConfigError("wflab_run option", name, "one of " + join_names(options) + (hint.empty() ? "" : "; " + hint));
    }
  }
  if (!duration) throw ConfigError("duration", "", "the run length in seconds: wflab_run(c, 'duration', s, ...)");
  req.steps = harness::steps_for(*duration, req.config.model.dt, "duration");
  control::Settings s(req.controller_name);
  if (settings != nullptr) {
    if (!mxIsStruct(settings) || mxGetNumberOfElements(settings) != 1)
      throw ConfigError("settings", describe(settings), "a struct of the controller's settings");
    add_settings(s, settings, "");
  }
  auto controller = control::make_controller(req.controller_name, s, "controller");
  harness::Estimator check_estimator(req.estimator);  // an unknown name fails before anything runs (default settings)
  if (estimator_config != nullptr) {  // as `--estimator-config`: a YAML file, or its content as a struct
    if (mxIsChar(estimator_config))
      req.estimator = io::load_estimator_settings(get_string(estimator_config, "estimator_config"), req.estimator.name);
    else if (mxIsStruct(estimator_config) && mxGetNumberOfElements(estimator_config) == 1)
      req.estimator = io::estimator_settings_from_json(nlohmann::ordered_json(to_json(estimator_config, "estimator_config")),
                                                       req.estimator.name, "estimator_config");
    else
      throw ConfigError("estimator_config", describe(estimator_config),
                        "a struct of the estimator's settings (the shape of an --estimator-config file) or a YAML file name");
  }
  if (faults != nullptr) {  // as `--faults`: a YAML file, or its faults: list as a struct array
    if (mxIsChar(faults)) {
      req.perturb.faults = io::load_faults_file(get_string(faults, "faults"));
    } else if (mxIsStruct(faults)) {
      nlohmann::ordered_json list(to_json(faults, "faults"));
      if (list.is_object()) list = nlohmann::ordered_json::array({list});  // one fault: a 1x1 struct
      std::vector<ConfigIssue> issues;
      req.perturb.faults = io::read_faults(list, "faults", "faults", issues);
      if (!issues.empty()) throw ConfigError(std::move(issues));
    } else {
      throw ConfigError("faults", describe(faults), "a struct array of faults (type, turbine, from_s, to_s, ...) or a YAML file name");
    }
  }
  if (state != nullptr && mxIsChar(state)) {
    const std::string path = get_string(state, "state");
    const model::Grid g(req.config.model.length_x, req.config.model.length_y, req.config.model.nx, req.config.model.ny);
    req.start_state = io::load_checkpoint(path, g.nx(), g.ny(), g.n(), io::physics_fingerprint(req.config.model), "state");
    req.run_meta["load_state"] = path;
  } else if (state != nullptr && !(mxIsDouble(state) && mxGetNumberOfElements(state) == 0)) {
    const Simulator& from = simulator(state, "wflab_run state");
    if (io::physics_fingerprint(from.config.model) != io::physics_fingerprint(req.config.model))
      throw ConfigError("state", "a simulator of case '" + from.config.name + "'", "a state of this case's physics");
    req.start_state = from.state;
  }
  req.run_meta["duration_s"] = *duration;
  req.controller_meta["from"] = "matlab";
  harness::RunResult res = harness::run_case(req, *controller);
  a.plhs[0] = timeseries_struct(res.timeseries);
  if (a.nlhs > 1) a.plhs[1] = from_json(harness::to_json(res.summary));
  if (a.nlhs > 2) {
    auto sim = std::make_unique<Simulator>(req.config);
    sim->state = std::move(res.final_state);
    sim->commands = res.record.last_commands;
    a.plhs[2] = new_handle(std::move(sim));
  }
}

void cmd_steady(const Args& a) { a.plhs[0] = new_handle(std::make_unique<Steady>(case_from(a.arg(1), "case"))); }

void cmd_steady_solve(const Args& a) {
  Steady& st = get_object<Steady>(a.arg(1), "wflab_steady_solve");
  const std::size_t n = st.objective.num_turbines();
  model::TurbineCommands q;
  std::vector<double> yaw_deg;
  per_turbine(a.arg(2), n, "ct", 1.0, q.ct_prime);
  per_turbine(a.arg(3), n, "yaw_deg", 1.0, yaw_deg);
  io::check_input_ranges("ct", q.ct_prime, "yaw_deg", yaw_deg);
  q.yaw.resize(n);
  for (std::size_t t = 0; t < n; ++t) q.yaw[t] = yaw_deg[t] * kDegToRad;
  const optim::Evaluation e = st.objective.evaluate(q, a.nlhs > 1);
  a.plhs[0] = column(e.power_w);
  if (a.nlhs > 1) {
    // Objective::power minimises f = -P: dP = -∇f; yaw entries per radian -> per degree.
    std::vector<double> dct(n), dyaw(n);
    for (std::size_t t = 0; t < n; ++t) {
      dct[t] = -e.gradient[static_cast<Eigen::Index>(t)];
      dyaw[t] = -e.gradient[static_cast<Eigen::Index>(n + t)] * kDegToRad;
    }
    const char* names[] = {"ct", "yaw_deg"};
    mxArray* g = mxCreateStructMatrix(1, 1, 2, names);
    mxSetField(g, 0, "ct", column(dct));
    mxSetField(g, 0, "yaw_deg", column(dyaw));
    a.plhs[1] = g;
  }
  if (a.nlhs > 2) {
    const char* names[] = {"farm_power_w", "converged", "residual", "newton_iterations", "time_steps", "solve_s", "gradient_s"};
    mxArray* info = mxCreateStructMatrix(1, 1, 7, names);
    mxSetField(info, 0, "farm_power_w", scalar(e.farm_power_w));
    mxSetField(info, 0, "converged", mxCreateLogicalScalar(e.report.converged));
    mxSetField(info, 0, "residual", scalar(e.report.residual));
    mxSetField(info, 0, "newton_iterations", scalar(e.report.newton_iterations));
    mxSetField(info, 0, "time_steps", scalar(static_cast<double>(e.report.time_steps)));
    mxSetField(info, 0, "solve_s", scalar(e.solve_seconds));
    mxSetField(info, 0, "gradient_s", scalar(e.gradient_seconds));
    a.plhs[2] = info;
  }
  if (a.nlhs > 3) {
    auto sim = std::make_unique<Simulator>(st.config);
    sim->state = e.state;
    sim->commands = q;
    a.plhs[3] = new_handle(std::move(sim));
  }
}

void cmd_controller_names(const Args& a) {
  const auto names = control::controller_names();
  mxArray* c = mxCreateCellMatrix(1, names.size());
  for (std::size_t k = 0; k < names.size(); ++k) mxSetCell(c, k, mxCreateString(names[k].c_str()));
  a.plhs[0] = c;
}

struct Command {
  const char* name;
  void (*run)(const Args&);
};

constexpr Command kCommands[] = {
    {"case", cmd_case},
    {"fingerprint", cmd_fingerprint},
    {"simulator", cmd_simulator},
    {"step", cmd_step},
    {"advance", cmd_advance},
    {"fields", cmd_fields},
    {"save_state", cmd_save_state},
    {"load_state", cmd_load_state},
    {"run", cmd_run},
    {"steady", cmd_steady},
    {"steady_solve", cmd_steady_solve},
    {"controller_names", cmd_controller_names},
    {"free", [](const Args& a) { a.plhs[0] = mxCreateLogicalScalar(free_object(a.arg(1))); }},
    {"live", [](const Args& a) { a.plhs[0] = scalar(static_cast<double>(live_objects())); }},
};

void dispatch(const Args& a) {
  const std::string name = get_string(a.arg(0), "wflab_mex command");
  for (const auto& c : kCommands)
    if (name == c.name) return c.run(a);
  std::vector<std::string> names;
  for (const auto& c : kCommands) names.emplace_back(c.name);
  throw ConfigError("wflab_mex command", name, "one of " + join_names(names));
}

// The error of the last failed call, kept in static storage: nothing of it is on the stack that
// mexErrMsgIdAndTxt abandons.
std::string g_error_id;
std::string g_error_message;

bool capture(const char* id, const std::string& message) noexcept {
  try {
    g_error_id = id;
    g_error_message = message;
  } catch (...) {
    g_error_id.clear();
    g_error_message.clear();
  }
  return true;
}

bool call(bool step_entry, int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) noexcept {
  try {
    if (step_entry) {
      // wflab_step(sim, ct, yaw_deg): the arguments of wflab_mex('step', sim, ct, yaw_deg).
      if (nrhs > 3) throw ConfigError("wflab_step", std::to_string(nrhs) + " arguments", "wflab_step(sim, ct, yaw_deg)");
      const mxArray* shifted[4] = {nullptr, nrhs > 0 ? prhs[0] : nullptr, nrhs > 1 ? prhs[1] : nullptr,
                                   nrhs > 2 ? prhs[2] : nullptr};
      cmd_step(Args{nrhs + 1, shifted, nlhs, plhs});
    } else {
      dispatch(Args{nrhs, prhs, nlhs, plhs});
    }
    return false;
  } catch (const HandleError& e) {
    return capture("wflab:handle", e.what());
  } catch (const ConfigError& e) {
    return capture("wflab:config", e.what());
  } catch (const NumericalError& e) {
    return capture("wflab:numerical", e.what());
  } catch (const IoError& e) {
    return capture("wflab:io", std::string("I/O failure: ") + e.what());
  } catch (const std::exception& e) {
    return capture("wflab:internal", std::string("internal error: ") + e.what());
  } catch (...) {
    return capture("wflab:internal", "internal error: an unknown exception");
  }
}

// Clearing either name (`clear wflab_mex`, `clear wflab_step`, `clear all`) frees every object. Each
// name registers its own exit function, once per time it is loaded.
bool g_gateway_exit_registered = false;
bool g_step_exit_registered = false;
void gateway_at_exit() {
  g_gateway_exit_registered = false;
  free_all_objects();
}
void step_at_exit() {
  g_step_exit_registered = false;
  free_all_objects();
}

}  // namespace

}  // namespace wflab::mex

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  using namespace wflab::mex;
  const char* name = mexFunctionName();
  const bool step_entry = name != nullptr && std::strcmp(name, "wflab_step") == 0;
  bool& registered = step_entry ? g_step_exit_registered : g_gateway_exit_registered;
  if (!registered) {
    mexAtExit(step_entry ? step_at_exit : gateway_at_exit);
    registered = true;
  }
  if (call(step_entry, nlhs, plhs, nrhs, prhs)) {
    if (g_error_id.empty()) mexErrMsgIdAndTxt("wflab:internal", "internal error: out of memory reporting an error");
    // error(id, '%s', message) itself: mexErrMsgIdAndTxt would put "wflab_mex: " before the CLI's message.
    mxArray* args[3] = {mxCreateString(g_error_id.c_str()), mxCreateString("%s"), mxCreateString(g_error_message.c_str())};
    mexCallMATLAB(0, nullptr, 3, args, "error");
    mexErrMsgIdAndTxt(g_error_id.c_str(), "%s", g_error_message.c_str());  // not reached: error() does not return
  }
}
