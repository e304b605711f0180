// `wflab sweep SWEEP.yaml --out DIR [--jobs N]` and `mpirun -np N wflab sweep ...`: a list of
// ordinary runs (src/wflab/sweep/), scheduled here: the spin-ups first (one per distinct plant),
// then the scenarios, each handed to a free worker one at a time; rows merged in scenario order.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sweep_workers.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"
#include "wflab/sweep/sweep_plan.hpp"
#include "wflab/sweep/sweep_runner.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct MpiGuard {
  MpiWorld world;
  ~MpiGuard() { mpi_finish(world); }
};

std::string duration_text(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

void make_figures(const fs::path& out, bool quiet) {
  const std::string cmd = std::string(WFLAB_PLOT_PYTHON) + " '" + WFLAB_SWEEP_PLOTS + "' '" + out.string() + "'" +
                          (quiet ? " >/dev/null 2>&1" : " >&2");
  if (std::system(cmd.c_str()) != 0 && !quiet)
    std::fprintf(stderr, "wflab sweep: the figures could not be made (%s); the results are complete\n", cmd.c_str());
}

/// What a worker does with a task: a spin-up ({"ok": true} or {"error": ...} for a numerical
/// failure) or a scenario (its row). --debug-kill-at ID (an id or its "sN" prefix): the process
/// about to run that scenario dies as the OOM killer's victim would.
SweepWork work_of(const sweep::SweepPlan& p, const fs::path& out, const std::vector<std::string>& debug_kill_at) {
  return [&p, out, debug_kill_at](const SweepTask& t) -> std::string {
    const auto kill_at = [&debug_kill_at](const std::string& id) {
      for (const auto& k : debug_kill_at)
        if (id == k || id.rfind(k + "_", 0) == 0) return true;
      return false;
    };
    const auto& s = p.scenarios[static_cast<std::size_t>(t.index)];
    if (t.kind == 1 && kill_at(s.id)) ::raise(SIGKILL);
    if (t.kind == 0) {
      try {
        sweep::run_spinup(s, out);
        return json({{"ok", true}}).dump();
      } catch (const NumericalError& e) {
        return json({{"error", e.what()}}).dump();
      }
    }
    return sweep::run_scenario(p, s, out).dump();
  };
}

/// The rows an earlier run of this sweep left in OUT that stay, and what the first lines say of
/// the others.
struct Resumed {
  std::size_t done = 0;            ///< rows kept
  std::size_t failed_kept = 0;     ///< of them, failed rows (kept without --retry-failed)
  std::size_t failed_retried = 0;  ///< failed rows run again (--retry-failed)
  std::map<std::string, std::size_t> other_builds;  ///< commit -> rows made by it, run again
};

/// Fills `rows` with the complete rows in OUT made by this build (failed ones unless retry_failed).
Resumed resume_rows(const sweep::SweepPlan& plan, const fs::path& out, bool retry_failed, std::vector<json>& rows) {
  Resumed r;
  for (const auto& s : plan.scenarios) {
    auto row = sweep::completed_row(s, out);
    if (!row) {
      const auto build = sweep::row_build(s, out);
      if (build && *build != build_info().git_commit) ++r.other_builds[*build];
      continue;
    }
    if ((*row)["status"] != "ok" && retry_failed) {
      ++r.failed_retried;
      continue;
    }
    r.failed_kept += (*row)["status"] != "ok";
    rows[s.index] = *row, ++r.done;
  }
  return r;
}

/// What is left to run: the spin-ups (one per spin-up key) that a scenario without a row needs and
/// that OUT does not hold ready, then every scenario without a row.
struct Tasks {
  std::vector<SweepTask> spinups, scenarios;
};

Tasks tasks_left(const sweep::SweepPlan& plan, const fs::path& out, const std::vector<json>& rows) {
  Tasks t;
  std::set<std::string> needed;
  for (const auto& s : plan.scenarios)
    if (rows[s.index].is_null() && s.spinup_steps > 0) needed.insert(s.spinup_key);
  for (std::size_t owner : plan.spinup_owners()) {
    const auto& s = plan.scenarios[owner];
    if (needed.count(s.spinup_key) && !sweep::spinup_ready(s, out)) t.spinups.push_back({0, static_cast<long>(owner)});
  }
  for (const auto& s : plan.scenarios)
    if (rows[s.index].is_null()) t.scenarios.push_back({1, static_cast<long>(s.index)});
  return t;
}

/// The first lines on stderr: what there is to do, on what, and which rows of an earlier run stay.
void print_start(const sweep::SweepPlan& plan, const fs::path& out, const Resumed& r, const Tasks& t, int workers,
                 bool use_mpi) {
  std::fprintf(stderr, "wflab sweep %s: %zu scenarios, %zu already done, %zu to run (%zu spin-ups) on %d %s -> %s\n",
               plan.name.c_str(), plan.scenarios.size(), r.done, t.scenarios.size(), t.spinups.size(), workers,
               use_mpi ? "MPI ranks" : (workers == 1 ? "process" : "worker processes"), out.c_str());
  if (r.failed_kept > 0)
    std::fprintf(stderr, "wflab sweep %s: %zu of the done scenarios failed before and are kept as failed rows "
                 "(--retry-failed runs them again)\n", plan.name.c_str(), r.failed_kept);
  for (const auto& [commit, count] : r.other_builds)
    std::fprintf(stderr, "wflab sweep %s: %zu scenarios made by another build (%s; this is %s) run again: "
                 "a sweep's rows come from one build\n", plan.name.c_str(), count, commit.c_str(),
                 build_info().git_commit.c_str());
  if (r.failed_retried > 0)
    std::fprintf(stderr, "wflab sweep %s: %zu failed scenarios run again (--retry-failed)\n", plan.name.c_str(), r.failed_retried);
}

/// The coordinator's side of the results as they come (in completion order): the rows filled in,
/// the spin-ups' errors, and a progress line per result with an estimate of the time left.
class Progress {
 public:
  Progress(const sweep::SweepPlan& plan, const Tasks& tasks, int workers, std::vector<json>& rows, bool quiet)
      : plan_(plan), rows_(rows), workers_(workers), quiet_(quiet), spin_total_(tasks.spinups.size()),
        scen_total_(tasks.scenarios.size()), total_tasks_(tasks.spinups.size() + tasks.scenarios.size()) {
    for (const auto& t : tasks.scenarios) pending_.insert(static_cast<std::size_t>(t.index));
  }

  /// The result of task t (a worker's JSON text, {"fatal": ...} if the worker died).
  void done(const SweepTask& t, const std::string& text) {
    const auto& s = plan_.scenarios[static_cast<std::size_t>(t.index)];
    if (t.kind == 1) pending_.erase(s.index);
    json r = json::parse(text, nullptr, false);
    if (r.is_discarded()) r = json({{"fatal", "an unreadable result"}});
    ++finished_;
    const std::string count = t.kind == 0 ? "spin-up " + std::to_string(++spins_done_) + "/" + std::to_string(spin_total_)
                                          : std::to_string(++scenarios_done_) + "/" + std::to_string(scen_total_);
    const std::string what = t.kind == 0 ? spinup_done(s, r) : scenario_done(s, r);
    if (!quiet_) {
      const double el = since_.seconds();
      const double eta = time_left(el);
      std::fprintf(stderr, "[%s] %s; %zu failed, elapsed %s, about %s left\n", count.c_str(), what.c_str(), failed_,
                   duration_text(el).c_str(), duration_text(eta).c_str());
    }
  }

  /// Scenarios whose spin-up failed are failed rows without running (not written: a rerun
  /// retries); the others are returned, to run.
  std::vector<SweepTask> runnable(const std::vector<SweepTask>& scenarios) {
    std::vector<SweepTask> out;
    for (const auto& t : scenarios) {
      const auto& s = plan_.scenarios[static_cast<std::size_t>(t.index)];
      const auto e = spin_errors_.find(s.spinup_key);
      if (s.spinup_steps > 0 && e != spin_errors_.end()) {
        rows_[s.index] = sweep::failed_row(s, "the spin-up failed: " + e->second);
        ++failed_;
      } else {
        out.push_back(t);
      }
    }
    return out;
  }

 private:
  std::string spinup_done(const sweep::ScenarioSpec& s, const json& r) {
    if (r.contains("error") || r.contains("fatal")) {
      spin_errors_[s.spinup_key] = r.contains("error") ? r["error"].get<std::string>() : r["fatal"].get<std::string>();
      return s.spinup_key.substr(0, 8) + " failed: " + spin_errors_[s.spinup_key];
    }
    return s.spinup_key.substr(0, 8) + " done";
  }

  std::string scenario_done(const sweep::ScenarioSpec& s, json r) {
    if (r.contains("fatal")) {  // not written to the folder: a rerun redoes it
      r = sweep::failed_row(s, r["fatal"].get<std::string>());
    }
    rows_[s.index] = r;
    failed_ += r["status"] != "ok";
    if (r["status"] == "ok") {
      auto& c = cost_[s.controller];
      c.first += r["wall_s"].get<double>();
      c.second += static_cast<double>(s.steps);
    }
    char buf[96];
    if (r["status"] == "ok" && r.value("gain_pct", json()).is_number())
      std::snprintf(buf, sizeof buf, "ok, gain %.3f %% (%.1f s)", r["gain_pct"].get<double>(), r["wall_s"].get<double>());
    else if (r["status"] == "ok")  // a non-finite metric is written as null
      std::snprintf(buf, sizeof buf, "ok, gain not finite (%.1f s)", r["wall_s"].get<double>());
    else
      std::snprintf(buf, sizeof buf, "FAILED");
    return s.id + " " + buf + (r["status"] == "ok" ? "" : ": " + r["error"].get<std::string>());
  }

  /// The estimate of the time left: the steps still to run, each at the wall time per step
  /// measured so far for its controller (runs differ 100x in cost), shared by the workers.
  double time_left(double elapsed) const {
    double all_s = 0, all_steps = 0, left = 0;
    for (const auto& [c, v] : cost_) all_s += v.first, all_steps += v.second;
    if (all_steps == 0) return elapsed / static_cast<double>(finished_) * static_cast<double>(total_tasks_ - finished_);
    for (std::size_t i : pending_) {
      const auto& s = plan_.scenarios[i];
      const auto it = cost_.find(s.controller);
      const double per_step = it != cost_.end() ? it->second.first / it->second.second : all_s / all_steps;
      left += per_step * static_cast<double>(s.steps);
    }
    return left / static_cast<double>(workers_);
  }

  const sweep::SweepPlan& plan_;
  std::vector<json>& rows_;
  const int workers_;
  const bool quiet_;
  const std::size_t spin_total_, scen_total_, total_tasks_;
  std::map<std::string, std::string> spin_errors_;
  std::size_t finished_ = 0, failed_ = 0, spins_done_ = 0, scenarios_done_ = 0;  // the counts shown: spin-ups apart
  const Stopwatch since_;
  std::set<std::size_t> pending_;                          // scenarios not yet done
  std::map<std::string, std::pair<double, double>> cost_;  // controller -> (wall s, steps)
};

/// OUT/results.{json,csv,md} while the sweep runs: written before the first task and again as
/// rows come in, each file atomically (temporary file, rename; no fsync: the final write makes
/// them durable, each row.json is), so that a sweep killed at any moment (SIGKILL: the OOM
/// killer, mpirun's second signal) leaves a complete,
/// valid results file with a row for every scenario: the rows done so far, every other one a
/// failed row "not run: ..." (not written to its folder: a rerun runs it). A rewrite waits until
/// kSpacing times the last one's own wall time has passed since it, so rewriting costs at most
/// about 1/kSpacing of the sweep's time whatever its number of rows (docs/sweeps.md).
class ResultsSoFar {
 public:
  ResultsSoFar(const sweep::SweepPlan& plan, const fs::path& out, const std::vector<json>& rows)
      : plan_(plan), out_(out), rows_(rows) {}

  /// Rewrites the files now.
  void write() {
    const Stopwatch sw;
    std::vector<json> rows = rows_;
    for (const auto& s : plan_.scenarios)
      if (rows[s.index].is_null())
        rows[s.index] = sweep::failed_row(s, "not run: the sweep had not finished this scenario when this file was "
                                             "written (it is still running, or it was stopped)");
    sweep::write_results(plan_, rows, out_, Durability::process_kill);  // the final write fsyncs
    last_cost_s_ = sw.seconds();
    since_.restart();
  }
  /// Rewrites the files unless the last rewrite was less than kSpacing times its own cost ago.
  void update() {
    if (since_.seconds() >= kSpacing * last_cost_s_) write();
  }

 private:
  static constexpr double kSpacing = 50;  // rewriting costs at most about 2 % of the sweep's wall time
  const sweep::SweepPlan& plan_;
  const fs::path out_;
  const std::vector<json>& rows_;
  double last_cost_s_ = 0;
  Stopwatch since_;
};
}  // namespace

int sweep_command(const SweepOptions& o) {
  const Stopwatch wall;
  // Everything is resolved and checked before anything runs (on every rank: the same file).
  const sweep::SweepPlan plan = sweep::load_sweep_file(o.sweep_file);
  if (o.jobs < 1) throw ConfigError("--jobs", std::to_string(o.jobs), "a number of worker processes >= 1");
  MpiGuard mpi{mpi_start()};
  const bool use_mpi = mpi.world.active && mpi.world.size > 1;
  if (use_mpi && o.jobs > 1)
    throw ConfigError("--jobs", std::to_string(o.jobs), "1 under mpirun (the ranks are the workers)");
  const fs::path out(o.out_dir);
  const SweepWork work = work_of(plan, out, o.debug_kill_at);
  if (use_mpi && mpi.world.rank > 0) {
    mpi_worker_loop(mpi.world, work);
    return 0;
  }

  std::vector<json> rows(plan.scenarios.size());
  bool stopped = false;
  const auto stop_workers = [&] {
    if (use_mpi && !stopped) mpi_stop_workers(mpi.world);
    stopped = true;
  };
  try {
    sweep::prepare_output(plan, out);
    const Resumed resumed = resume_rows(plan, out, o.retry_failed, rows);
    const Tasks tasks = tasks_left(plan, out, rows);
    const int workers = use_mpi ? mpi.world.size - 1 : o.jobs;
    if (!o.quiet) print_start(plan, out, resumed, tasks, workers, use_mpi);

    SweepDispatchStats stats;
    Progress progress(plan, tasks, workers, rows, o.quiet);
    ResultsSoFar so_far(plan, out, rows);
    so_far.write();  // from here on a results file says what happened to every scenario
    const SweepDone on_done = [&progress, &so_far](const SweepTask& t, const std::string& text) {
      progress.done(t, text);
      if (t.kind == 1) so_far.update();
    };
    auto run_phase = [&](const std::vector<SweepTask>& phase) {
      if (use_mpi) run_tasks_mpi(mpi.world, phase, on_done, stats);
      else if (o.jobs > 1) run_tasks_forked(phase, o.jobs, work, on_done, stats);
      else run_tasks_serial(phase, work, on_done, stats);
    };
    run_phase(tasks.spinups);
    const std::vector<SweepTask> runnable = progress.runnable(tasks.scenarios);
    if (runnable.size() < tasks.scenarios.size()) so_far.write();  // the rows of failed spin-ups
    run_phase(runnable);
    stop_workers();

    sweep::write_results(plan, rows, out);
    if (!o.no_figures) make_figures(out, o.quiet);
    std::size_t failed_rows = 0;
    for (const auto& r : rows) failed_rows += r["status"] != "ok";
    if (!o.quiet) {
      std::fprintf(stderr, "wflab sweep %s: %zu scenarios (%zu failed) in %s; coordinator %.2f ms per result -> %s\n",
                   plan.name.c_str(), plan.scenarios.size(), failed_rows, duration_text(wall.seconds()).c_str(),
                   stats.results ? 1e3 * stats.coordinator_s / static_cast<double>(stats.results) : 0.0,
                   (out / "results.md").c_str());
    }
    return failed_rows > 0 ? 3 : 0;
  } catch (...) {
    stop_workers();  // never leave the worker ranks waiting
    throw;
  }
}

}  // namespace wflab::cli
