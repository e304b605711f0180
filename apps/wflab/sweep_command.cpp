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
  const sweep::SweepPlan& p = plan;
  // --debug-kill-at ID (an id or its "sN" prefix): the process about to run it dies as the OOM killer's victim would.
  const auto kill_at = [&o](const std::string& id) {
    for (const auto& k : o.debug_kill_at)
      if (id == k || id.rfind(k + "_", 0) == 0) return true;
    return false;
  };
  const SweepWork work = [&p, &out, &kill_at](const SweepTask& t) -> std::string {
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
  if (use_mpi && mpi.world.rank > 0) {
    mpi_worker_loop(mpi.world, work);
    return 0;
  }

  const std::size_t n = plan.scenarios.size();
  std::vector<json> rows(n);
  std::vector<SweepTask> spin_tasks, scen_tasks;
  bool stopped = false;
  const auto stop_workers = [&] {
    if (use_mpi && !stopped) mpi_stop_workers(mpi.world);
    stopped = true;
  };
  try {
    sweep::prepare_output(plan, out);
    std::size_t done_before = 0, failed_kept = 0, failed_retried = 0;
    std::map<std::string, std::size_t> other_builds;  // commit -> rows of it, run again
    for (const auto& s : plan.scenarios) {
      auto r = sweep::completed_row(s, out);
      if (!r) {
        const auto build = sweep::row_build(s, out);
        if (build && *build != build_info().git_commit) ++other_builds[*build];
        continue;
      }
      if ((*r)["status"] != "ok" && o.retry_failed) {
        ++failed_retried;
        continue;
      }
      failed_kept += (*r)["status"] != "ok";
      rows[s.index] = *r, ++done_before;
    }
    std::set<std::string> needed;
    for (const auto& s : plan.scenarios)
      if (rows[s.index].is_null() && s.spinup_steps > 0) needed.insert(s.spinup_key);
    for (std::size_t owner : plan.spinup_owners()) {
      const auto& s = plan.scenarios[owner];
      if (needed.count(s.spinup_key) && !sweep::spinup_ready(s, out)) spin_tasks.push_back({0, static_cast<long>(owner)});
    }
    for (const auto& s : plan.scenarios)
      if (rows[s.index].is_null()) scen_tasks.push_back({1, static_cast<long>(s.index)});
    const int workers = use_mpi ? mpi.world.size - 1 : o.jobs;
    if (!o.quiet)
      std::fprintf(stderr, "wflab sweep %s: %zu scenarios, %zu already done, %zu to run (%zu spin-ups) on %d %s -> %s\n",
                   plan.name.c_str(), n, done_before, scen_tasks.size(), spin_tasks.size(), workers,
                   use_mpi ? "MPI ranks" : (workers == 1 ? "process" : "worker processes"), out.c_str());
    if (!o.quiet && failed_kept > 0)
      std::fprintf(stderr, "wflab sweep %s: %zu of the done scenarios failed before and are kept as failed rows "
                   "(--retry-failed runs them again)\n", plan.name.c_str(), failed_kept);
    if (!o.quiet)
      for (const auto& [commit, count] : other_builds)
        std::fprintf(stderr, "wflab sweep %s: %zu scenarios made by another build (%s; this is %s) run again: "
                     "a sweep's rows come from one build\n", plan.name.c_str(), count, commit.c_str(),
                     build_info().git_commit.c_str());
    if (!o.quiet && failed_retried > 0)
      std::fprintf(stderr, "wflab sweep %s: %zu failed scenarios run again (--retry-failed)\n", plan.name.c_str(), failed_retried);

    SweepDispatchStats stats;
    std::map<std::string, std::string> spin_errors;
    std::size_t finished = 0, failed = 0, spins_done = 0, scenarios_done = 0;  // the counts shown: spin-ups apart
    const std::size_t total_tasks = spin_tasks.size() + scen_tasks.size();
    const Stopwatch since;
    // The estimate of the time left: the steps still to run, each at the wall time per step
    // measured so far for its controller (runs differ 100x in cost), shared by the workers.
    std::set<std::size_t> pending;
    for (const auto& t : scen_tasks) pending.insert(static_cast<std::size_t>(t.index));
    std::map<std::string, std::pair<double, double>> cost;  // controller -> (wall s, steps)
    const auto time_left = [&](double elapsed) {
      double all_s = 0, all_steps = 0, left = 0;
      for (const auto& [c, v] : cost) all_s += v.first, all_steps += v.second;
      if (all_steps == 0) return elapsed / static_cast<double>(finished) * static_cast<double>(total_tasks - finished);
      for (std::size_t i : pending) {
        const auto& s = plan.scenarios[i];
        const auto it = cost.find(s.controller);
        const double per_step = it != cost.end() ? it->second.first / it->second.second : all_s / all_steps;
        left += per_step * static_cast<double>(s.steps);
      }
      return left / static_cast<double>(workers);
    };
    const SweepDone on_done = [&](const SweepTask& t, const std::string& text) {
      const auto& s = plan.scenarios[static_cast<std::size_t>(t.index)];
      if (t.kind == 1) pending.erase(s.index);
      json r = json::parse(text, nullptr, false);
      if (r.is_discarded()) r = json({{"fatal", "an unreadable result"}});
      ++finished;
      const std::string count = t.kind == 0 ? "spin-up " + std::to_string(++spins_done) + "/" + std::to_string(spin_tasks.size())
                                            : std::to_string(++scenarios_done) + "/" + std::to_string(scen_tasks.size());
      std::string what;
      if (t.kind == 0) {
        if (r.contains("error") || r.contains("fatal")) {
          spin_errors[s.spinup_key] = r.contains("error") ? r["error"].get<std::string>() : r["fatal"].get<std::string>();
          what = s.spinup_key.substr(0, 8) + " failed: " + spin_errors[s.spinup_key];
        } else {
          what = s.spinup_key.substr(0, 8) + " done";
        }
      } else {
        if (r.contains("fatal")) {  // not written to the folder: a rerun redoes it
          r = sweep::failed_row(s, r["fatal"].get<std::string>());
        }
        rows[s.index] = r;
        failed += r["status"] != "ok";
        if (r["status"] == "ok") {
          auto& c = cost[s.controller];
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
        what = s.id + " " + buf + (r["status"] == "ok" ? "" : ": " + r["error"].get<std::string>());
      }
      if (!o.quiet) {
        const double el = since.seconds();
        const double eta = time_left(el);
        std::fprintf(stderr, "[%s] %s; %zu failed, elapsed %s, about %s left\n", count.c_str(), what.c_str(), failed,
                     duration_text(el).c_str(), duration_text(eta).c_str());
      }
    };
    auto run_phase = [&](const std::vector<SweepTask>& tasks) {
      if (use_mpi) run_tasks_mpi(mpi.world, tasks, on_done, stats);
      else if (o.jobs > 1) run_tasks_forked(tasks, o.jobs, work, on_done, stats);
      else run_tasks_serial(tasks, work, on_done, stats);
    };
    run_phase(spin_tasks);
    // Scenarios whose spin-up failed are failed rows without running (not written: a rerun retries).
    std::vector<SweepTask> runnable;
    for (const auto& t : scen_tasks) {
      const auto& s = plan.scenarios[static_cast<std::size_t>(t.index)];
      const auto e = spin_errors.find(s.spinup_key);
      if (s.spinup_steps > 0 && e != spin_errors.end()) {
        rows[s.index] = sweep::failed_row(s, "the spin-up failed: " + e->second);
        ++failed;
      } else {
        runnable.push_back(t);
      }
    }
    run_phase(runnable);
    stop_workers();

    sweep::write_results(plan, rows, out);
    if (!o.no_figures) make_figures(out, o.quiet);
    std::size_t failed_rows = 0;
    for (const auto& r : rows) failed_rows += r["status"] != "ok";
    if (!o.quiet) {
      std::fprintf(stderr, "wflab sweep %s: %zu scenarios (%zu failed) in %s; coordinator %.2f ms per result -> %s\n",
                   plan.name.c_str(), n, failed_rows, duration_text(wall.seconds()).c_str(),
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
