#include "wflab/sweep/sweep_runner.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "wflab/control/registry.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/output.hpp"
#include "wflab/io/run_folder.hpp"
#include "wflab/io/scenario.hpp"
#include "wflab/model/grid.hpp"

namespace wflab::sweep {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;
  }
}

model::FlowState load_spinup(const ScenarioSpec& s, const fs::path& out) {
  const auto& m = s.plant.model;
  const model::Grid grid(m.length_x, m.length_y, m.nx, m.ny);
  return io::load_checkpoint(spinup_dir(s, out) / "state.ckp", grid.nx(), grid.ny(), grid.n(), io::physics_fingerprint(m),
                             "spin-up checkpoint");
}

// A number for the CSV: shortest text that reads back to the same double (bit for bit).
std::string num(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v.get<double>());  // shortest round-trip form
    return std::string(buf, r.ptr);
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string csv_field(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

std::string fmt(const json& v, int digits = 4) {
  if (!v.is_number()) return v.is_null() ? "—" : (v.is_string() ? v.get<std::string>() : v.dump());
  if (v.is_number_integer()) return v.dump();
  std::ostringstream os;
  os.precision(digits);
  os << v.get<double>();
  return os.str();
}

const std::vector<std::string> kMetricColumns = {"gain_pct", "energy_gain_pct", "energy_MWh", "greedy_energy_MWh",
                                                 "P_last_step_W", "max_abs_yaw_deg", "violations_ct", "violations_yaw",
                                                 "del_thrust_N", "del_moment_Nm", "greedy_del_thrust_N",
                                                 "greedy_del_moment_Nm", "yaw_travel_deg", "yaw_reversals", "yaw_duty",
                                                 "ct_travel", "est_rmse_u_ms_mean", "est_rmse_u_ms_last_quarter",
                                                 "update_s_median", "R_max", "wall_s"};
}  // namespace

const std::vector<std::string>& timing_columns() {
  static const std::vector<std::string> t = {"update_s_median", "R_max", "wall_s"};
  return t;
}

void prepare_output(const SweepPlan& plan, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw IoError(out.string(), "the output folder cannot be created (" + (ec ? ec.message() : std::string("not a folder")) + ")");
  const fs::path f = out / "sweep.json";
  if (fs::exists(f)) {
    const json old = read_json(f);
    const std::string old_fp = old.is_object() && old.contains("fingerprint") ? old["fingerprint"].get<std::string>() : "unreadable";
    if (old_fp != plan.fingerprint)
      throw ConfigError("--out", out.string(),
                        "a new folder, or one holding this very sweep: it holds the results of another sweep ('" +
                            (old.is_object() && old.contains("name") ? old["name"].get<std::string>() : std::string("?")) +
                            "', fingerprint " + old_fp + "; this one is " + plan.fingerprint + "); results are never mixed");
    return;
  }
  json scenarios = json::array();
  for (const auto& s : plan.scenarios)
    scenarios.push_back({{"id", s.id}, {"values", s.values}, {"fingerprint", s.fingerprint}, {"spinup", s.spinup_key}});
  io::write_json(f, {{"name", plan.name}, {"file", plan.file}, {"fingerprint", plan.fingerprint},
                     {"dimensions", plan.dimension_keys}, {"spinup_s", plan.spinup_s}, {"duration_s", plan.duration_s},
                     {"scenarios", scenarios}});
}

fs::path spinup_dir(const ScenarioSpec& s, const fs::path& out) { return out / "spinups" / s.spinup_key; }

bool spinup_ready(const ScenarioSpec& s, const fs::path& out) {
  if (s.spinup_steps == 0) return true;
  try {
    // Of this build: another one may reach another state (issue 26.8: builds are never mixed).
    if (harness::read_run_summary(spinup_dir(s, out) / "summary.json").wflab.git_commit != build_info().git_commit)
      return false;
    (void)load_spinup(s, out);
    return true;
  } catch (const ConfigError&) {
    return false;
  }
}

void run_spinup(const ScenarioSpec& s, const fs::path& out) {
  harness::RunRequest req;
  req.config = s.plant;
  req.case_file = s.case_file;
  req.controller_name = "greedy";
  req.compare_with_greedy = false;
  req.steps = s.spinup_steps;
  req.out_dir = spinup_dir(s, out);
  req.save_state = spinup_dir(s, out) / "state.ckp";
  req.run_meta = {{"sweep_spinup", s.spinup_key}};
  auto g = control::make_controller("greedy", control::Settings("greedy"));
  (void)harness::run_case(req, *g);
}

std::optional<std::string> row_build(const ScenarioSpec& s, const fs::path& out) {
  const json row = read_json(out / s.id / "row.json");
  if (!row.is_object() || row.value("fingerprint", "") != s.fingerprint) return std::nullopt;
  const auto it = row.find("git_commit");
  return it != row.end() && it->is_string() ? it->get<std::string>() : std::string("unknown");
}

std::optional<json> completed_row(const ScenarioSpec& s, const fs::path& out) {
  const fs::path dir = out / s.id;
  const json row = read_json(dir / "row.json");
  if (!row.is_object() || row.value("fingerprint", "") != s.fingerprint || !row.contains("status") ||
      !row.contains("schema_version") || row["schema_version"] != kSweepResultsVersion ||
      row.value("git_commit", "") != build_info().git_commit)
    return std::nullopt;
  if (row["status"] != "ok") return row;
  if (!io::run_folder_complete(dir)) return std::nullopt;
  try {
    (void)harness::read_run_summary(dir / "summary.json");  // a complete run summary of this version
  } catch (const ConfigError&) {
    return std::nullopt;  // missing, damaged or of an older wflab: run the scenario again
  }
  return row;
}

namespace {
// The keys every row has (docs/schemas/sweep-results.schema.json), status "ok" until it fails.
json row_of(const ScenarioSpec& s) {
  return {{"schema_version", kSweepResultsVersion}, {"id", s.id}, {"index", s.index}, {"fingerprint", s.fingerprint},
          {"git_commit", build_info().git_commit}, {"values", s.values}, {"controller", s.controller_label},
          {"status", "ok"}};
}
}  // namespace

json failed_row(const ScenarioSpec& s, const std::string& error) {
  json row = row_of(s);
  row["status"] = "failed";
  row["error"] = error;
  row["wall_s"] = 0.0;
  return row;
}

json run_scenario(const SweepPlan& plan, const ScenarioSpec& s, const fs::path& out) {
  const fs::path dir = out / s.id;
  std::error_code ec;
  fs::remove_all(dir, ec);  // a broken leftover: the folder holds this run only
  json row = row_of(s);
  const Stopwatch wall;
  try {
    harness::RunRequest req;
    req.config = s.plant;
    req.case_file = s.case_file;
    req.controller_name = s.controller;
    req.estimator = s.estimator_settings;
    req.steps = s.steps;
    if (s.spinup_steps > 0) req.start_state = load_spinup(s, out);
    const double t0 = req.start_state ? req.start_state->time_s : 0.0;
    if (!s.inflow_scenario.empty()) {
      io::Scenario sc;
      sc.inflow = s.scenario_inflow;
      req.config.model.inflow_schedule = sc.inflow_from(t0);
    }
    req.perturb = s.perturb;
    if (s.mismatch.active()) req.controller_model = s.mismatch.apply(req.config.model);
    req.out_dir = dir;
    req.controller_meta = {{"settings", s.settings}};
    req.run_meta = {{"sweep", plan.name}, {"sweep_fingerprint", plan.fingerprint}, {"scenario", s.id},
                    {"values", s.values}, {"inflow_scenario", s.inflow_scenario},
                    {"spinup", s.spinup_steps > 0 ? json((spinup_dir(s, out) / "state.ckp").string()) : json()}};
    control::Settings settings(s.controller);
    for (const auto& [k, v] : s.settings) settings.set(k, v);
    auto c = control::make_controller(s.controller, settings);
    const harness::RunResult res = harness::run_case(req, *c);
    const json summary = harness::to_json(res.summary);  // the row takes the summary's keys and values
    const json& m = summary.at("metrics");
    for (const char* k : {"gain_pct", "energy_gain_pct", "energy_MWh", "greedy_energy_MWh", "update_s_median", "R_max"})
      row[k] = m.at(k);
    row["P_last_step_W"] = summary.at("final").at("P_total_W");
    for (const char* k : {"max_abs_yaw_deg", "violations_ct", "violations_yaw"}) row[k] = summary.at("bounds").at(k);
    // loads: the farm totals (summary.json "loads"), and the greedy baseline's DELs
    for (const char* k : {"del_thrust_N", "del_moment_Nm", "yaw_travel_deg", "yaw_reversals", "yaw_duty", "ct_travel"})
      row[k] = summary.at("loads").at("farm").at(k);
    for (const char* k : {"greedy_del_thrust_N", "greedy_del_moment_Nm"}) row[k] = m.at(k);
    if (summary.contains("estimation")) {  // the estimate's error against the plant (docs/estimation.md)
      row["est_rmse_u_ms_mean"] = summary.at("estimation").at("rmse_u_ms_mean");
      row["est_rmse_u_ms_last_quarter"] = summary.at("estimation").at("rmse_u_ms_last_quarter");
    }
  } catch (const NumericalError& e) {
    row["status"] = "failed";
    row["error"] = e.what();
  } catch (const ConfigError& e) {
    row["status"] = "failed";
    row["error"] = e.what();
  }
  row["wall_s"] = wall.seconds();
  fs::create_directories(dir, ec);
  io::write_json(dir / "row.json", row);
  return row;
}

void write_results(const SweepPlan& plan, const std::vector<json>& rows, const fs::path& out, Durability durability) {
  std::vector<std::string> dims;  // the controller has its own column (its label)
  for (const auto& k : plan.dimension_keys)
    if (k != "controller") dims.push_back(k);
  // CSV: one row per scenario, numbers in round-trip form.
  std::ostringstream csv;
  csv << "id";
  for (const auto& k : dims) csv << "," << csv_field(k);
  csv << ",controller,status";
  for (const auto& k : kMetricColumns) csv << "," << k;
  csv << ",error\n";
  json doc_rows = json::array();
  int failed = 0;
  for (const auto& r : rows) {
    csv << r["id"].get<std::string>();
    for (const auto& k : dims) csv << "," << csv_field(r["values"].contains(k) ? num(r["values"][k]) : "");
    csv << "," << csv_field(r["controller"].get<std::string>()) << "," << r["status"].get<std::string>();
    for (const auto& k : kMetricColumns) csv << "," << (r.contains(k) ? num(r[k]) : "");
    csv << "," << csv_field(r.value("error", "")) << "\n";
    failed += r["status"] != "ok";
    doc_rows.push_back(r);
  }
  write_file_atomically(out / "results.csv", csv.str(), durability);

  const BuildInfo b = build_info();
  io::write_json(out / "results.json", {{"schema_version", kSweepResultsVersion},
                                        {"sweep", {{"name", plan.name}, {"description", plan.description}, {"file", plan.file},
                                                   {"fingerprint", plan.fingerprint}, {"dimensions", plan.dimension_keys},
                                                   {"spinup_s", plan.spinup_s}, {"duration_s", plan.duration_s}}},
                                        {"wflab", {{"version", b.version}, {"git_commit", b.git_commit}, {"build_type", b.build_type}}},
                                        {"machine", {{"cpu", cpu_model()}, {"logical_cores", logical_cores()}}},
                                        {"scenarios", rows.size()}, {"failed", failed}, {"rows", doc_rows}},
                durability);

  std::ostringstream md;
  md << "# Sweep `" << plan.name << "`" << (plan.description.empty() ? "" : ": " + plan.description) << "\n\n"
     << rows.size() << " scenarios (" << failed << " failed) from `" << plan.file << "`, "
     << (plan.duration_s > 0 ? "each " + fmt(plan.duration_s, 8) + " s" : std::string("of their own lengths"))
     << " after a greedy spin-up of " << plan.spinup_s << " s; wflab " << b.version << " (" << b.git_commit << "), "
     << cpu_model() << ".\n\n| scenario |";
  for (const auto& k : dims) md << " " << k << " |";
  md << " controller | status | gain [%] | energy vs greedy [%] | max yaw [deg] | farm DEL moment [MN m] | greedy's [MN m] "
        "| yaw travel [deg] | update median [s] | R_max |\n|---|";
  for (std::size_t i = 0; i < dims.size(); ++i) md << "---|";
  md << "---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    md << "| " << r["id"].get<std::string>() << " |";
    for (const auto& k : dims) md << " " << (r["values"].contains(k) ? fmt(r["values"][k]) : "") << " |";
    md << " " << r["controller"].get<std::string>() << " | ";
    if (r["status"] != "ok") {
      std::string e = r.value("error", "");
      for (char& c : e) if (c == '|' || c == '\n') c = ' ';
      md << "failed: " << e << " | | | | | | | | |\n";
      continue;
    }
    // The DELs in MN m (the greedy baseline's is ~0 for a steady flow, so no ratio).
    const auto mega = [&](const char* key) {
      return r.contains(key) && r[key].is_number() ? json(r[key].get<double>() / 1e6) : json();
    };
    md << "ok | " << fmt(r["gain_pct"]) << " | " << fmt(r["energy_gain_pct"]) << " | " << fmt(r["max_abs_yaw_deg"], 3) << " | "
       << fmt(mega("del_moment_Nm")) << " | " << fmt(mega("greedy_del_moment_Nm"), 3) << " | "
       << fmt(r.contains("yaw_travel_deg") ? r["yaw_travel_deg"] : json(), 4) << " | "
       << fmt(r["update_s_median"], 3) << " | " << fmt(r["R_max"], 3) << " |\n";
  }
  md << "\ngain: final-window mean power against greedy from the same state (controllers.md §5); energy: Σ P dt over "
        "the whole run against greedy's; farm DEL moment: the sum over the turbines of the DEL of thrust x hub height "
        "(rainflow, m = 4, N_eq = the run's seconds), and the greedy baseline's (docs/outputs.md, loads).\n";
  write_file_atomically(out / "results.md", md.str(), durability);
}

}  // namespace wflab::sweep
