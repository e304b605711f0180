#include "wflab/harness/bench_record.hpp"

#include <cmath>

#include "wflab/core/error.hpp"
#include "wflab/io/json_reader.hpp"

namespace wflab::harness {

namespace {
using nlohmann::json;

json real(double v) { return std::isfinite(v) ? json(v) : json(); }

// The metric keys of a complete run's row (RunMetrics' keys, plus final_window_steps).
constexpr const char* kMetricKeys[] = {"gain_pct",      "gain_last_step_pct", "gain_pct_other_windows", "P_final_W",
                                       "P_greedy_W",    "update_s_median",    "update_s_mean",          "update_s_max",
                                       "settle_s",      "cumulative_update_s_to_settle", "settling",   "R_max",
                                       "R_final",       "final_window_steps"};
constexpr const char* kCommonKeys[] = {"label", "controller", "changes", "overrides", "paper_method", "duration_s",
                                       "status", "error", "dir", "wall_s", "study"};
constexpr const char* kCompleteKeys[] = {"steps", "threads", "estimator", "plant_step_s_median", "steps_at_bound_ct",
                                         "steps_at_bound_yaw", "violations_ct", "violations_yaw", "max_abs_yaw_deg",
                                         "P_last_step_W", "loads", "greedy_del_thrust_N", "greedy_del_moment_Nm"};
constexpr const char* kFailedKeys[] = {"error_kind", "failed_at_s", "files_left", "before_failure", "expected_failure"};
}  // namespace

BenchRecord BenchRecord::complete(std::string label, std::string controller, std::string changes,
                                  std::vector<std::string> overrides, std::optional<std::string> paper_method,
                                  double duration_s, std::string dir, double wall_s, const RunSummary& s) {
  BenchRecord r{std::move(label), std::move(controller), std::move(changes), std::move(overrides), std::move(paper_method),
                duration_s,       std::move(dir),        wall_s,           Complete{},          nullptr,
                json::object()};
  Complete c;
  c.steps = s.run.steps;
  c.threads = s.controller.threads;
  c.estimator = s.controller.estimator;
  c.plant_step_s_median = s.timing.median_step_s;
  c.steps_at_bound_ct = s.bounds.steps_at_bound_ct;
  c.steps_at_bound_yaw = s.bounds.steps_at_bound_yaw;
  c.violations_ct = s.bounds.violations_ct;
  c.violations_yaw = s.bounds.violations_yaw;
  c.max_abs_yaw_deg = s.bounds.max_abs_yaw_deg;
  c.p_last_step_w = s.final_step.p_total_w;
  c.loads = s.loads;
  if (s.metrics) {
    c.metrics = s.metrics->against_greedy;
    c.final_window_steps = s.metrics->final_window_steps;
    c.greedy_del_thrust_n = s.metrics->greedy_del_thrust_n;
    c.greedy_del_moment_nm = s.metrics->greedy_del_moment_nm;
  }
  r.outcome = std::move(c);
  return r;
}

nlohmann::json to_json(const BenchRecord& r) {
  json j = r.after_runs.is_object() ? r.after_runs : json::object();
  j["label"] = r.label;
  j["controller"] = r.controller;
  j["changes"] = r.changes;
  j["overrides"] = r.overrides;
  j["paper_method"] = r.paper_method ? json(*r.paper_method) : json();
  j["duration_s"] = real(r.duration_s);
  j["dir"] = r.dir;
  j["wall_s"] = real(r.wall_s);
  if (!r.study.is_null()) j["study"] = r.study;
  if (const auto* c = std::get_if<BenchRecord::Complete>(&r.outcome)) {
    j["status"] = "ok";
    j["error"] = nullptr;
    j["steps"] = c->steps;
    j["threads"] = c->threads;
    j["estimator"] = c->estimator;
    j["plant_step_s_median"] = real(c->plant_step_s_median);
    j["steps_at_bound_ct"] = c->steps_at_bound_ct;
    j["steps_at_bound_yaw"] = c->steps_at_bound_yaw;
    j["violations_ct"] = c->violations_ct;
    j["violations_yaw"] = c->violations_yaw;
    j["max_abs_yaw_deg"] = real(c->max_abs_yaw_deg);
    j["P_last_step_W"] = real(c->p_last_step_w);
    j["loads"] = c->loads ? to_json(*c->loads) : json();
    j["greedy_del_thrust_N"] = real(c->greedy_del_thrust_n);
    j["greedy_del_moment_Nm"] = real(c->greedy_del_moment_nm);
    const json m = c->metrics ? to_json(*c->metrics) : json::object();
    for (const char* k : kMetricKeys) j[k] = m.contains(k) ? m[k] : json();
    if (c->metrics) j["final_window_steps"] = c->final_window_steps;
  } else {
    const auto& f = std::get<BenchRecord::Failed>(r.outcome);
    j["status"] = "failed";
    j["error_kind"] = f.error_kind;
    j["error"] = f.error;
    j["failed_at_s"] = f.failed_at_s ? real(*f.failed_at_s) : json();
    j["files_left"] = f.files_left;
    j["before_failure"] = f.before_failure;
    j["expected_failure"] = f.expected;
  }
  return j;
}

BenchRecord bench_record_from_json(const nlohmann::json& row, const std::string& source, const std::string& path) {
  const io::JsonReader r(row, source, path);
  BenchRecord b;
  b.label = r.string("label");
  b.controller = r.string("controller");
  b.changes = r.string("changes");
  b.overrides = r.strings("overrides");
  if (!r.at("paper_method").is_null()) b.paper_method = r.string("paper_method");
  b.duration_s = r.number("duration_s");
  b.dir = r.string("dir");
  b.wall_s = r.number("wall_s");
  if (r.has("study")) b.study = r.at("study");
  const std::string status = r.string("status");
  if (status == "ok") {
    BenchRecord::Complete c;
    c.steps = r.integer("steps");
    c.threads = r.integer("threads");
    c.estimator = r.string("estimator");
    c.plant_step_s_median = r.number("plant_step_s_median");
    c.steps_at_bound_ct = r.integers("steps_at_bound_ct");
    c.steps_at_bound_yaw = r.integers("steps_at_bound_yaw");
    c.violations_ct = r.integer("violations_ct");
    c.violations_yaw = r.integer("violations_yaw");
    c.max_abs_yaw_deg = r.number("max_abs_yaw_deg");
    c.p_last_step_w = r.number("P_last_step_W");
    if (r.has("loads") && !r.at("loads").is_null()) c.loads = loads_from(r.object("loads"));
    if (r.has("greedy_del_thrust_N")) c.greedy_del_thrust_n = r.number("greedy_del_thrust_N");
    if (r.has("greedy_del_moment_Nm")) c.greedy_del_moment_nm = r.number("greedy_del_moment_Nm");
    if (!r.at("gain_pct_other_windows").is_null()) {
      c.metrics = run_metrics_from(r);
      c.final_window_steps = r.integer("final_window_steps");
    }
    b.outcome = std::move(c);
  } else if (status == "failed") {
    BenchRecord::Failed f;
    f.error_kind = r.string("error_kind");
    if (f.error_kind != "numerical" && f.error_kind != "io") r.fail("error_kind", r.at("error_kind"), "numerical or io");
    f.error = r.string("error");
    if (!r.at("failed_at_s").is_null()) f.failed_at_s = r.number("failed_at_s");
    f.files_left = r.strings("files_left");
    f.before_failure = r.at("before_failure");
    if (r.has("expected_failure")) f.expected = r.boolean("expected_failure");
    b.outcome = std::move(f);
  } else {
    r.fail("status", r.at("status"), "ok or failed");
  }
  json after = json::object();
  for (const auto& [k, v] : row.items()) {
    bool known = false;
    const auto in = [&](const auto& list) {
      for (const char* n : list) known = known || k == n;
    };
    in(kCommonKeys), in(kFailedKeys), in(kCompleteKeys), in(kMetricKeys);
    if (!known) after[k] = v;
  }
  b.after_runs = std::move(after);
  return b;
}

std::vector<BenchRecord> bench_records_from_results(const nlohmann::json& results, const std::string& source) {
  const io::JsonReader top(results, source);
  if (!top.has("schema_version"))
    top.fail("schema_version", json(), std::to_string(kBenchResultsVersion) +
                                           " (a results.json without it was written by a wflab older than the typed "
                                           "run records; rerun the bench)");
  const json& v = top.at("schema_version");
  if (!v.is_number_integer() || v.get<long>() != kBenchResultsVersion)
    top.fail("schema_version", v, std::to_string(kBenchResultsVersion) + " (this wflab reads bench results of version " +
                                      std::to_string(kBenchResultsVersion) + " only; rerun the bench with this wflab)");
  const json& runs = top.at("runs");
  if (!runs.is_array()) top.fail("runs", runs, "a list of run records");
  std::vector<BenchRecord> out;
  for (std::size_t i = 0; i < runs.size(); ++i)
    out.push_back(bench_record_from_json(runs[i], source, "runs[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace wflab::harness
