#include "wflab/harness/run_summary.hpp"

#include <cmath>
#include <fstream>

#include "wflab/core/error.hpp"
#include "wflab/core/number.hpp"
#include "wflab/io/json_reader.hpp"
#include "wflab/io/output.hpp"

namespace wflab::harness {

namespace {
using nlohmann::json;

// A real for the file: non-finite values are written as null (io::write_json does the same).
json real(double v) { return std::isfinite(v) ? json(v) : json(); }

json reals(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(real(x));
  return a;
}

using Reader = io::JsonReader;

json metrics_json(const RunSummary::Metrics& m) {
  json j = to_json(m.against_greedy);
  j["energy_MWh"] = real(m.energy_mwh);
  j["greedy_energy_MWh"] = real(m.greedy_energy_mwh);
  j["energy_gain_pct"] = real(m.energy_gain_pct);
  j["final_window_steps"] = m.final_window_steps;
  j["settle_average_steps"] = m.settle_average_steps;
  j["greedy_del_thrust_N"] = real(m.greedy_del_thrust_n);
  j["greedy_del_moment_Nm"] = real(m.greedy_del_moment_nm);
  return j;
}

RunSummary::Metrics metrics_from(const Reader& r) {
  RunSummary::Metrics m;
  m.against_greedy = run_metrics_from(r);
  m.energy_mwh = r.number("energy_MWh");
  m.greedy_energy_mwh = r.number("greedy_energy_MWh");
  m.energy_gain_pct = r.number("energy_gain_pct");
  m.final_window_steps = r.integer("final_window_steps");
  m.settle_average_steps = r.integer("settle_average_steps");
  if (r.has("greedy_del_thrust_N")) m.greedy_del_thrust_n = r.number("greedy_del_thrust_N");
  if (r.has("greedy_del_moment_Nm")) m.greedy_del_moment_nm = r.number("greedy_del_moment_Nm");
  return m;
}
}  // namespace

nlohmann::json to_json(const LoadsSummary& l) {
  const auto& t = l.turbines;
  const auto& f = l.farm;
  return {{"wohler_exponent", real(l.wohler_exponent)},
          {"equivalent_cycles", real(l.equivalent_cycles)},
          {"yaw_dead_band_deg", real(l.yaw_dead_band_deg)},
          {"turbines",
           {{"del_thrust_N", reals(t.del_thrust_n)},
            {"del_moment_Nm", reals(t.del_moment_nm)},
            {"yaw_travel_deg", reals(t.yaw_travel_deg)},
            {"yaw_reversals", t.yaw_reversals},
            {"yaw_duty", reals(t.yaw_duty)},
            {"ct_travel", reals(t.ct_travel)},
            {"steps_at_ct_min", t.steps_at_ct_min},
            {"steps_at_ct_max", t.steps_at_ct_max},
            {"steps_at_yaw_min", t.steps_at_yaw_min},
            {"steps_at_yaw_max", t.steps_at_yaw_max}}},
          {"farm",
           {{"del_thrust_N", real(f.del_thrust_n)},
            {"del_moment_Nm", real(f.del_moment_nm)},
            {"yaw_travel_deg", real(f.yaw_travel_deg)},
            {"yaw_reversals", f.yaw_reversals},
            {"yaw_duty", real(f.yaw_duty)},
            {"ct_travel", real(f.ct_travel)},
            {"steps_at_ct_min", f.steps_at_ct_min},
            {"steps_at_ct_max", f.steps_at_ct_max},
            {"steps_at_yaw_min", f.steps_at_yaw_min},
            {"steps_at_yaw_max", f.steps_at_yaw_max}}}};
}

LoadsSummary loads_from(const io::JsonReader& r) {
  LoadsSummary l;
  l.wohler_exponent = r.number("wohler_exponent");
  l.equivalent_cycles = r.number("equivalent_cycles");
  l.yaw_dead_band_deg = r.number("yaw_dead_band_deg");
  const Reader t = r.object("turbines");
  l.turbines = {t.numbers("del_thrust_N"),     t.numbers("del_moment_Nm"),    t.numbers("yaw_travel_deg"),
                t.integers("yaw_reversals"),   t.numbers("yaw_duty"),         t.numbers("ct_travel"),
                t.integers("steps_at_ct_min"), t.integers("steps_at_ct_max"), t.integers("steps_at_yaw_min"),
                t.integers("steps_at_yaw_max")};
  const Reader f = r.object("farm");
  l.farm = {f.number("del_thrust_N"),      f.number("del_moment_Nm"),    f.number("yaw_travel_deg"),
            f.number("yaw_duty"),          f.number("ct_travel"),        f.integer("yaw_reversals"),
            f.integer("steps_at_ct_min"),  f.integer("steps_at_ct_max"), f.integer("steps_at_yaw_min"),
            f.integer("steps_at_yaw_max")};
  return l;
}

nlohmann::json to_json(const RunMetrics& m) {
  json j = m.to_json();
  for (auto& [k, v] : j.items())
    if (v.is_number_float()) v = real(v.get<double>());
  for (auto& b : j["settling"])
    for (const char* k : {"settle_s", "cumulative_update_s_to_settle"}) b[k] = real(b[k].get<double>());
  for (auto& [k, v] : j["gain_pct_other_windows"].items()) v = real(v.get<double>());
  return j;
}

RunMetrics run_metrics_from(const io::JsonReader& r) {
  RunMetrics g;
  g.p_final_w = r.number("P_final_W");
  g.p_greedy_w = r.number("P_greedy_W");
  g.gain_pct = r.number("gain_pct");
  g.gain_last_step_pct = r.number("gain_last_step_pct");
  g.update_s_median = r.number("update_s_median");
  g.update_s_mean = r.number("update_s_mean");
  g.update_s_max = r.number("update_s_max");
  g.r_max = r.number("R_max");
  g.r_final = r.number("R_final");
  const Reader other = r.object("gain_pct_other_windows");
  for (const auto& [k, v] : r.at("gain_pct_other_windows").items()) {
    const std::string_view prefix = "window_", suffix = "_steps";
    const auto steps = k.starts_with(prefix) && k.ends_with(suffix) && k.size() > prefix.size() + suffix.size()
                           ? parse_integer(std::string_view(k).substr(prefix.size(), k.size() - prefix.size() - suffix.size()))
                           : std::nullopt;
    if (!steps) other.fail(k, v, "a key window_<N>_steps");
    g.gain_other_windows_pct.emplace_back(*steps, other.number(k.c_str()));
  }
  const json& bands = r.at("settling");
  if (!bands.is_array()) r.fail("settling", bands, "a list of bands");
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const Reader band = r.element("settling", i);
    g.settling.push_back({band.string("band"), band.integer("k_s"), band.number("settle_s"),
                          band.number("cumulative_update_s_to_settle"), band.boolean("settled")});
  }
  return g;
}

nlohmann::json to_json(const RunSummary& s) {
  json run = s.run.provenance.is_object() ? s.run.provenance : json::object();
  run["start_time_s"] = real(s.run.start_time_s);
  run["end_time_s"] = real(s.run.end_time_s);
  run["steps"] = s.run.steps;
  run["duration_s"] = real(s.run.duration_s);
  json ctrl = s.controller.provenance.is_object() ? s.controller.provenance : json::object();
  ctrl["name"] = s.controller.name;
  ctrl["config"] = s.controller.config;
  ctrl["estimator"] = s.controller.estimator;
  ctrl["threads"] = s.controller.threads;
  ctrl["bounds"] = {{"ct_min", real(s.controller.bounds.ct_min)}, {"ct_max", real(s.controller.bounds.ct_max)},
                    {"yaw_min_deg", real(s.controller.bounds.yaw_min_deg)},
                    {"yaw_max_deg", real(s.controller.bounds.yaw_max_deg)}};
  json cm = "plant";
  if (const auto& m = s.robustness.controller_model) {
    cm = {{"force_scale", real(m->force_scale)}, {"power_scale", real(m->power_scale)}, {"lm_slope", real(m->lm_slope)},
          {"u_inf_ms", real(m->u_inf_ms)},       {"v_inf_ms", real(m->v_inf_ms)},       {"nx", m->nx},
          {"ny", m->ny},                         {"estimate_resampled", m->estimate_resampled},
          {"equal_to_plant", m->equal_to_plant}};
  }
  json doc = {
      {"schema_version", s.schema_version},
      {"wflab", {{"version", s.wflab.version}, {"git_commit", s.wflab.git_commit}, {"build_type", s.wflab.build_type},
                 {"compiler", s.wflab.compiler}}},
      {"machine", {{"cpu", s.machine.cpu}, {"logical_cores", s.machine.logical_cores}}},
      {"case_file", s.case_file},
      {"case", s.case_doc},
      {"run", run},
      {"controller", ctrl},
      {"robustness", {{"power_noise_rel_sigma", real(s.robustness.power_noise_rel_sigma)},
                      {"noise_seed", s.robustness.noise_seed},
                      {"yaw_rate_deg_s", real(s.robustness.yaw_rate_deg_s)},
                      {"ct_rate_per_step", real(s.robustness.ct_rate_per_step)},
                      {"controller_model", cm}}},
      {"solver_backend", s.solver_backend},
      {"timing", {{"wall_s", real(s.timing.wall_s)}, {"median_step_s", real(s.timing.median_step_s)},
                  {"mean_step_s", real(s.timing.mean_step_s)}, {"max_step_s", real(s.timing.max_step_s)},
                  {"update_s_median", real(s.timing.update_s_median)}}},
      {"bounds", {{"violations_ct", s.bounds.violations_ct}, {"violations_yaw", s.bounds.violations_yaw},
                  {"steps_at_bound_ct", s.bounds.steps_at_bound_ct}, {"steps_at_bound_yaw", s.bounds.steps_at_bound_yaw},
                  {"max_abs_yaw_deg", real(s.bounds.max_abs_yaw_deg)}}},
      {"final", {{"t_s", real(s.final_step.t_s)}, {"P_total_W", real(s.final_step.p_total_w)}, {"P_W", reals(s.final_step.p_w)},
                 {"U_ms", reals(s.final_step.u_ms)},
                 {"commands", {{"ct_prime", reals(s.final_step.ct_prime)}, {"yaw_deg", reals(s.final_step.yaw_deg)}}}}},
  };
  if (s.metrics) doc["metrics"] = metrics_json(*s.metrics);
  if (const auto& e = s.estimation) {
    doc["estimation"] = {{"name", e->name},
                         {"wind_preview", e->wind_preview},
                         {"settings", e->settings},
                         {"sensors", e->sensors},
                         {"rmse_u_ms_mean", real(e->rmse_u_ms_mean)},
                         {"rmse_v_ms_mean", real(e->rmse_v_ms_mean)},
                         {"rmse_u_ms_last_quarter", real(e->rmse_u_ms_last_quarter)},
                         {"rmse_v_ms_last_quarter", real(e->rmse_v_ms_last_quarter)},
                         {"inflow_u_ms_final", real(e->inflow_u_ms_final)},
                         {"inflow_v_ms_final", real(e->inflow_v_ms_final)},
                         {"estimator_s_median", real(e->estimator_s_median)}};
    doc["timing"]["estimator_s_median"] = real(e->estimator_s_median);
  }
  if (s.faults) doc["faults"] = *s.faults;
  if (s.loads) doc["loads"] = to_json(*s.loads);
  return doc;
}

RunSummary run_summary_from_json(const nlohmann::json& doc, const std::string& source) {
  const Reader top(doc, source, "");
  RunSummary s;
  if (!top.has("schema_version"))
    top.fail("schema_version", json(), "schema_version " + std::to_string(kRunSummaryVersion) +
                                           " (a file without it was written by a wflab older than the typed "
                                           "run records; rerun the run)");
  const json& v = top.at("schema_version");
  if (!v.is_number_integer() || v.get<long>() != kRunSummaryVersion)
    top.fail("schema_version", v, std::to_string(kRunSummaryVersion) +
                                      " (this wflab reads run summaries of version " + std::to_string(kRunSummaryVersion) +
                                      " only; rerun the run with this wflab)");
  s.schema_version = kRunSummaryVersion;
  const Reader b = top.object("wflab");
  s.wflab = {b.string("version"), b.string("git_commit"), b.string("build_type"), b.string("compiler")};
  const Reader m = top.object("machine");
  s.machine = {m.string("cpu"), m.integer("logical_cores")};
  s.case_file = top.string("case_file");
  s.case_doc = top.object("case").others({});
  const Reader run = top.object("run");
  s.run.start_time_s = run.number("start_time_s");
  s.run.end_time_s = run.number("end_time_s");
  s.run.steps = run.integer("steps");
  s.run.duration_s = run.number("duration_s");
  s.run.provenance = run.others({"start_time_s", "end_time_s", "steps", "duration_s"});
  const Reader c = top.object("controller");
  s.controller.name = c.string("name");
  s.controller.config = c.object("config").others({});
  s.controller.estimator = c.string("estimator");
  s.controller.threads = c.integer("threads");
  const Reader cb = c.object("bounds");
  s.controller.bounds = {cb.number("ct_min"), cb.number("ct_max"), cb.number("yaw_min_deg"), cb.number("yaw_max_deg")};
  s.controller.provenance = c.others({"name", "config", "estimator", "threads", "bounds"});
  const Reader rb = top.object("robustness");
  s.robustness.power_noise_rel_sigma = rb.number("power_noise_rel_sigma");
  s.robustness.noise_seed = rb.unsigned_integer("noise_seed");
  s.robustness.yaw_rate_deg_s = rb.number("yaw_rate_deg_s");
  s.robustness.ct_rate_per_step = rb.number("ct_rate_per_step");
  const json& cm = rb.at("controller_model");
  if (cm.is_string() && cm.get<std::string>() == "plant") {
    s.robustness.controller_model.reset();
  } else if (cm.is_object()) {
    const Reader r = rb.object("controller_model");
    s.robustness.controller_model = RunSummary::ControllerModel{
        r.number("force_scale"), r.number("power_scale"), r.number("lm_slope"), r.number("u_inf_ms"), r.number("v_inf_ms"),
        r.integer("nx"),         r.integer("ny"),         r.boolean("estimate_resampled"), r.boolean("equal_to_plant")};
  } else {
    rb.fail("controller_model", cm, "\"plant\" or the controller model's parameters");
  }
  s.solver_backend = top.string("solver_backend");
  const Reader t = top.object("timing");
  s.timing = {t.number("wall_s"), t.number("median_step_s"), t.number("mean_step_s"), t.number("max_step_s"),
              t.number("update_s_median")};
  const Reader bd = top.object("bounds");
  s.bounds = {bd.integer("violations_ct"), bd.integer("violations_yaw"), bd.integers("steps_at_bound_ct"),
              bd.integers("steps_at_bound_yaw"), bd.number("max_abs_yaw_deg")};
  const Reader f = top.object("final");
  const Reader fc = f.object("commands");
  s.final_step = {f.number("t_s"), f.number("P_total_W"), f.numbers("P_W"), f.numbers("U_ms"), fc.numbers("ct_prime"),
                  fc.numbers("yaw_deg")};
  if (top.has("metrics")) s.metrics = metrics_from(top.object("metrics"));
  if (top.has("estimation")) {
    const Reader e = top.object("estimation");
    s.estimation = RunSummary::Estimation{e.string("name"),
                                          e.string("wind_preview"),
                                          e.object("settings").others({}),
                                          e.at("sensors"),
                                          e.number("rmse_u_ms_mean"),
                                          e.number("rmse_v_ms_mean"),
                                          e.number("rmse_u_ms_last_quarter"),
                                          e.number("rmse_v_ms_last_quarter"),
                                          e.number("inflow_u_ms_final"),
                                          e.number("inflow_v_ms_final"),
                                          e.number("estimator_s_median")};
  }
  if (top.has("faults")) s.faults = top.at("faults");
  if (top.has("loads")) s.loads = loads_from(top.object("loads"));
  return s;
}

RunSummary read_run_summary(const std::filesystem::path& path) {
  const std::filesystem::path file = std::filesystem::is_directory(path) ? path / "summary.json" : path;
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), "", "a readable summary.json (missing or unreadable)");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw ConfigError(file.string(), "", std::string("a summary.json; it is not valid JSON (") + e.what() + ")");
  }
  return run_summary_from_json(doc, file.string());
}

void write_run_summary(const std::filesystem::path& path, const RunSummary& summary) {
  io::write_json(path, to_json(summary));
}

}  // namespace wflab::harness
