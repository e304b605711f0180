// `wflab sweep` as a user meets it: the same results serial, on --jobs 2 and under mpirun; a
// scenario is an ordinary `wflab run`; a killed sweep resumes without redoing finished
// scenarios; a bad sweep file is exit 2 before anything runs, naming the key and the value.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using wflab::test_support::run_cli;
using wflab::test_support::run_process;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// results.csv without the wall-clock columns (update_s_median, R_max, wall_s).
std::string without_timings(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (keep.empty())
      for (const auto& name : f) keep.push_back(name != "update_s_median" && name != "R_max" && name != "wall_s");
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i < keep.size() && keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

class Sweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wflab_sweep_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("case.yaml", "name: small\n"
                       "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                       "inflow: {u_ms: 8.0}\n"
                       "turbine: {diameter_m: 100}\n"
                       "solver: {linear_solver: gmres}\n"
                       "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  // Six short scenarios: two speeds x {greedy, sfo with 1 % noise, esc with a yaw rate limit}.
  std::string six_scenarios(const std::string& name = "sweep.yaml", double duration_s = 60) const {
    return write(name, "name: six\nbase_case: case.yaml\nspinup_s: 100\nduration_s: " + std::to_string(duration_s) +
                           "\n"
                           "scenarios:\n"
                           "  - {inflow.u_ms: 8, controller: greedy}\n"
                           "  - {inflow.u_ms: 8, controller: sfo, noise.power_rel_sigma: 0.01, noise.seed: 3}\n"
                           "  - {inflow.u_ms: 8, controller: esc, limits.yaw_rate_deg_s: 0.3}\n"
                           "  - {inflow.u_ms: 9, controller: sfo, mismatch.force_scale_rel: 0.1}\n"
                           "  - {inflow.u_ms: 9, controller: sfo, limits.ct_rate_per_step: 0.01}\n"
                           "  - {inflow.u_ms: 9, controller: esc}\n");
  }
  void expect_bad_input(const std::string& sweep_text, const std::vector<std::string>& fragments) {
    const std::string f = write("bad.yaml", sweep_text);
    const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
    EXPECT_EQ(r.code, 2) << r.output;
    for (const auto& s : fragments) EXPECT_NE(r.output.find(s), std::string::npos) << "missing '" << s << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(path("out"))) << "bad input must run and write nothing";
  }
  fs::path dir_;
};

}  // namespace

TEST_F(Sweep, JobsTwoAndMpiGiveTheSameResultsAsSerial) {
  const std::string f = six_scenarios();
  const auto serial = run_cli("sweep " + f + " --out " + path("serial") + " --quiet --no-figures");
  ASSERT_EQ(serial.code, 0) << serial.output;
  const auto jobs = run_cli("sweep " + f + " --out " + path("jobs") + " --jobs 2 --quiet --no-figures");
  ASSERT_EQ(jobs.code, 0) << jobs.output;
  const std::string reference = without_timings(read(path("serial") + "/results.csv"));
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 7);  // header + 6 rows
  EXPECT_EQ(reference.find("failed"), std::string::npos) << reference;
  EXPECT_EQ(without_timings(read(path("jobs") + "/results.csv")), reference);
#ifdef WFLAB_TEST_MPIEXEC
  const auto mpi = run_process("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 " +
                               std::string(WFLAB_TEST_MPIEXEC) + " -np 3 --oversubscribe " + WFLAB_CLI + " sweep " + f +
                               " --out " + path("mpi") + " --quiet --no-figures");
  ASSERT_EQ(mpi.code, 0) << mpi.output;
  EXPECT_EQ(without_timings(read(path("mpi") + "/results.csv")), reference);
#else
  GTEST_SKIP() << "wflab built without MPI: the mpirun part is skipped";
#endif
}

TEST_F(Sweep, AScenarioIsTheSameAsAPlainRunFromTheSpinUp) {
  const std::string f = write("plain.yaml", "base_case: case.yaml\nspinup_s: 100\nduration_s: 40\n"
                                            "fixed: {controller: sfo, noise.power_rel_sigma: 0, limits.yaw_rate_deg_s: 0,\n"
                                            "        limits.ct_rate_per_step: 0, mismatch.force_scale_rel: 0}\n"
                                            "dimensions:\n  inflow.u_ms: [8]\n");
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --quiet --no-figures");
  ASSERT_EQ(r.code, 0) << r.output;
  const json sweep = json::parse(read(path("out") + "/sweep.json"));
  const std::string id = sweep["scenarios"][0]["id"], key = sweep["scenarios"][0]["spinup"];
  const auto plain = run_cli("run --case " + path("case.yaml") + " --controller sfo --duration 40 --load-state " + path("out") +
                             "/spinups/" + key + "/state.ckp --out " + path("plain") + " --quiet");
  ASSERT_EQ(plain.code, 0) << plain.output;
  // Every column but the controller's timing, bit for bit.
  const std::string a = read(path("out") + "/" + id + "/timeseries.csv"), b = read(path("plain") + "/timeseries.csv");
  auto drop_update = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string line, out;
    long col = -1;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::string c;
      std::istringstream ls(line);
      while (std::getline(ls, c, ',')) cells.push_back(c);
      if (col < 0) col = std::find(cells.begin(), cells.end(), "update_s") - cells.begin();
      for (long i = 0; i < static_cast<long>(cells.size()); ++i)
        if (i != col) out += cells[static_cast<std::size_t>(i)] + ",";
      out += "\n";
    }
    return out;
  };
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(drop_update(a), drop_update(b));
  const json sa = json::parse(read(path("out") + "/" + id + "/summary.json")), sb = json::parse(read(path("plain") + "/summary.json"));
  EXPECT_EQ(sa["metrics"]["gain_pct"], sb["metrics"]["gain_pct"]);
}

TEST_F(Sweep, AKilledSweepResumesWithoutRedoingFinishedScenarios) {
  // Killed (SIGKILL, hidden --debug-kill-at) as it is about to run the third scenario: two rows done.
  const std::string f = six_scenarios("sweep.yaml", 20);
  const auto killed = run_cli("sweep " + f + " --out " + path("out") + " --quiet --no-figures --debug-kill-at s2");
  ASSERT_NE(killed.code, 0) << killed.output;  // 137 from the shell: killed by signal 9
  auto rows_done = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(path("out"))) n += fs::exists(e.path() / "row.json");
    return n;
  };
  ASSERT_EQ(rows_done(), 2);
  // The results file left by the kill has a row for every scenario: s0 and s1 done (or, if they
  // finished within the wait between two rewrites, still "not run"), the other four not run.
  const json at_kill = json::parse(read(path("out") + "/results.json"));
  ASSERT_EQ(at_kill["rows"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const json& row = at_kill["rows"][i];
    if (i < 2 && row["status"] == "ok") continue;
    EXPECT_EQ(row["status"], "failed") << row.dump();
    EXPECT_EQ(row["error"].get<std::string>().rfind("not run: ", 0), 0u) << row.dump();
  }
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(path("out")))
    if (fs::exists(e.path() / "row.json")) before[e.path().filename()] = read(e.path() / "row.json");

  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 already done, 4 to run"), std::string::npos) << r.output;
  for (const auto& [id, row] : before) EXPECT_EQ(read(path("out") + "/" + id + "/row.json"), row) << id << " was run again";
  const json res = json::parse(read(path("out") + "/results.json"));
  ASSERT_EQ(res["rows"].size(), 6u);
  for (const auto& row : res["rows"]) EXPECT_EQ(row["status"], "ok") << row.dump();
}

namespace {
// Starts `cmd` (sh -c) in a process group of its own, output to `log`; the group's id.
pid_t start_group(const std::string& cmd, const std::string& log) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const std::string line = cmd + " >'" + log + "' 2>&1";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (pid > 0) ::setpgid(pid, pid);  // also here: the group exists before the kill, whoever runs first
  return pid;
}

// Kills (SIGKILL) and reaps a process group when it goes out of scope (also on a failed ASSERT).
struct GroupKiller {
  pid_t group;
  ~GroupKiller() { kill_now(); }
  void kill_now() {
    if (group <= 0) return;
    ::kill(-group, SIGKILL);
    int status = 0;
    ::waitpid(group, &status, 0);
    group = 0;
  }
};

// The rows of a results.json: (ok, "not run") counts; a failure for any other row.
std::pair<int, int> ok_and_not_run(const json& res) {
  int ok = 0, not_run = 0;
  for (const json& row : res["rows"]) {
    if (row["status"] == "ok") {
      ++ok;
    } else {
      EXPECT_EQ(row["status"], "failed") << row.dump();
      EXPECT_EQ(row.value("error", "").rfind("not run: ", 0), 0u) << row.dump();
      ++not_run;
    }
  }
  return {ok, not_run};
}
}  // namespace

TEST_F(Sweep, ASweepKilledAtAnyMomentLeavesAValidResultsFileWithARowForEveryScenario) {
  // SIGKILL (the OOM killer, a scheduler, mpirun's second signal) gives no process a chance to
  // write anything: the results file is rewritten (atomically) as rows finish, every scenario not
  // finished a failed row "not run". Before, results.json was written only at the end. Serial and
  // with --jobs 2, the whole process group is killed as soon as results.json shows a finished
  // row; every version of the file read while the sweep runs is complete and valid.
  const std::string f = six_scenarios("sweep.yaml", 20);
  for (const char* j : {"1", "2"}) {
    const std::string jobs = j;
    SCOPED_TRACE("--jobs " + jobs);
    const std::string out = path("out" + jobs);
    GroupKiller sweep{start_group(std::string(WFLAB_CLI) + " sweep " + f + " --out " + out + " --no-figures --jobs " + jobs,
                                  path("log" + jobs))};
    ASSERT_GT(sweep.group, 0);
    int ok_seen = 0, reads = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (ok_seen == 0 && std::chrono::steady_clock::now() < give_up) {
      if (fs::exists(out + "/results.json")) {
        const json res = json::parse(read(out + "/results.json"), nullptr, false);
        ASSERT_FALSE(res.is_discarded()) << "a results.json that does not parse, read " << reads << " times before";
        ASSERT_EQ(res["rows"].size(), 6u);
        ok_seen = ok_and_not_run(res).first;
        ++reads;
      }
      if (ok_seen == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    sweep.kill_now();
    ASSERT_GT(ok_seen, 0) << "no finished row in results.json within 300 s:\n" << read(path("log" + jobs));

    const json res = json::parse(read(out + "/results.json"));
    ASSERT_EQ(res["rows"].size(), 6u);
    const auto [ok, not_run] = ok_and_not_run(res);
    EXPECT_GE(ok, 1);
    EXPECT_GE(not_run, 1) << "killed as soon as the first row was done, the sweep cannot have finished the others";
    EXPECT_EQ(res["failed"], not_run);
    for (const json& row : res["rows"]) {  // a row shown done is done in its folder (a rerun keeps it)
      if (row["status"] == "ok") {
        EXPECT_TRUE(fs::exists(out + "/" + row["id"].get<std::string>() + "/row.json")) << row.dump();
      }
    }
    // The rerun keeps what was done and runs the rest.
    const auto again = run_cli("sweep " + f + " --out " + out + " --no-figures --jobs " + jobs);
    EXPECT_EQ(again.code, 0) << again.output;
    EXPECT_EQ(ok_and_not_run(json::parse(read(out + "/results.json"))), std::make_pair(6, 0));
  }
}

TEST_F(Sweep, WorkersThatDieAreReplacedAndEveryScenarioGetsARow) {
  // Issue 26.6: with both workers killed (hidden --debug-kill-at, as by the OOM killer) on their
  // first scenarios, the loop stopped with the other scenarios never handed out and no results.
  const std::string f = six_scenarios("sweep.yaml", 10);
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures --jobs 2 --debug-kill-at s0 --debug-kill-at s1");
  EXPECT_EQ(r.code, 3) << r.output;
  const json res = json::parse(read(path("out") + "/results.json"));
  ASSERT_EQ(res["rows"].size(), 6u);
  EXPECT_EQ(res["failed"], 2);
  for (int i = 0; i < 6; ++i) {
    const json& row = res["rows"][i];
    if (i < 2) {
      EXPECT_EQ(row["status"], "failed") << row.dump();
      EXPECT_NE(row["error"].get<std::string>().find("worker process died"), std::string::npos) << row.dump();
    } else {
      EXPECT_EQ(row["status"], "ok") << row.dump();
    }
  }
  // The killed scenarios are not marked done: a rerun runs them (and only them).
  const auto again = run_cli("sweep " + f + " --out " + path("out") + " --no-figures --jobs 2");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("4 already done, 2 to run"), std::string::npos) << again.output;
}

TEST_F(Sweep, ANonFiniteGainIsNullInItsRowAndTheProgressLineSaysSo) {
  // Issue 26.6: the progress line read gain_pct as a double while a non-finite metric is written
  // as null, so such a row ended the sweep (a JSON type error) before any results were written.
  // A power scale near the largest double: each step's power is finite, the window's sum is not,
  // so P_final, P_greedy and the gain are not finite (the run itself completes).
  const std::string f = write("inf.yaml", "base_case: case.yaml\nduration_s: 10\n"
                                          "scenarios:\n  - {controller: greedy, turbine.power_scale: 8.0e300}\n"
                                          "  - {controller: greedy}\n");
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");  // not --quiet: the progress line
  ASSERT_EQ(r.code, 0) << r.output;
  const json res = json::parse(read(path("out") + "/results.json"));
  ASSERT_EQ(res["rows"].size(), 2u);
  EXPECT_EQ(res["rows"][0]["status"], "ok") << res["rows"][0].dump();
  EXPECT_TRUE(res["rows"][0]["gain_pct"].is_null()) << res["rows"][0].dump();
  EXPECT_TRUE(res["rows"][1]["gain_pct"].is_number()) << res["rows"][1].dump();
  EXPECT_NE(r.output.find("ok, gain not finite"), std::string::npos) << r.output;
}

TEST_F(Sweep, AnIoErrorIsTheSameFailedRowSerialAndWithJobs) {
  // Issue 26.6: serial mode ran a task unguarded and the spin-up caught only NumericalError, so an
  // I/O error aborted a serial sweep but was a failed row with --jobs.
  const std::string f = write("io.yaml", "base_case: case.yaml\nspinup_s: 20\nduration_s: 10\n"
                                         "dimensions:\n  inflow.u_ms: [8, 9]\n  controller: [greedy]\n");
  ASSERT_EQ(run_cli("sweep " + f + " --out " + path("ref") + " --quiet --no-figures").code, 0);
  const json plan = json::parse(read(path("ref") + "/sweep.json"));
  std::map<std::string, json> rows;
  for (const char* jobs : {"1", "2"}) {
    const std::string out = path(std::string("out") + jobs);
    fs::create_directories(out + "/spinups");
    fs::copy_file(path("ref") + "/sweep.json", out + "/sweep.json");
    // The first plant's spin-up folder cannot be made: a file is where it goes.
    std::ofstream(out + "/spinups/" + plan["scenarios"][0]["spinup"].get<std::string>()) << "in the way\n";
    const auto r = run_cli("sweep " + f + " --out " + out + " --no-figures --jobs " + jobs);
    EXPECT_EQ(r.code, 3) << jobs << ": " << r.output;
    const json res = json::parse(read(out + "/results.json"));
    ASSERT_EQ(res["rows"].size(), 2u) << jobs;
    EXPECT_EQ(res["rows"][0]["status"], "failed") << res["rows"][0].dump();
    EXPECT_NE(res["rows"][0]["error"].get<std::string>().find("the spin-up failed"), std::string::npos) << res["rows"][0].dump();
    EXPECT_EQ(res["rows"][1]["status"], "ok") << res["rows"][1].dump();
    json row = res["rows"][0];
    std::string e = row["error"];
    for (auto at = e.find(out); at != std::string::npos; at = e.find(out)) e.replace(at, out.size(), "OUT");
    row["error"] = e;
    rows[jobs] = row;
  }
  EXPECT_EQ(rows["1"], rows["2"]);
}

TEST_F(Sweep, RowsOfAnotherBuildAreRunAgain) {
  // Issue 26.8: completed_row ignored which build made a row while results.json stamps this one.
  const std::string f = write("b.yaml", "base_case: case.yaml\nspinup_s: 20\nduration_s: 10\n"
                                        "dimensions:\n  inflow.u_ms: [8, 9]\n  controller: [greedy]\n");
  ASSERT_EQ(run_cli("sweep " + f + " --out " + path("out") + " --quiet --no-figures").code, 0);
  const json plan = json::parse(read(path("out") + "/sweep.json"));
  const std::string id = plan["scenarios"][1]["id"];
  json row = json::parse(read(path("out") + "/" + id + "/row.json"));
  ASSERT_TRUE(row.contains("git_commit"));
  const std::string commit = row["git_commit"];
  row["git_commit"] = "0123abc";  // as if an earlier build had made it
  std::ofstream(path("out") + "/" + id + "/row.json") << row.dump();
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 already done, 1 to run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("made by another build (0123abc"), std::string::npos) << r.output;
  EXPECT_EQ(json::parse(read(path("out") + "/" + id + "/row.json"))["git_commit"], commit);
  const json res = json::parse(read(path("out") + "/results.json"));
  for (const auto& rr : res["rows"]) EXPECT_EQ(rr["git_commit"], res["wflab"]["git_commit"]) << rr.dump();
}

TEST_F(Sweep, AnotherSweepIntoTheSameFolderIsRefused) {
  ASSERT_EQ(run_cli("sweep " + six_scenarios() + " --out " + path("out") + " --quiet --no-figures").code, 0);
  const std::string results = read(path("out") + "/results.csv");
  const auto entries = std::distance(fs::directory_iterator(path("out")), fs::directory_iterator());
  const std::string other = write("other.yaml", "base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\n"
                                                "dimensions:\n  inflow.u_ms: [8, 9]\n");
  const auto r = run_cli("sweep " + other + " --out " + path("out") + " --no-figures");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("another sweep"), std::string::npos) << r.output;
  EXPECT_EQ(read(path("out") + "/results.csv"), results);  // nothing mixed in
  EXPECT_EQ(std::distance(fs::directory_iterator(path("out")), fs::directory_iterator()), entries);
}

TEST_F(Sweep, AFailedScenarioIsAFailedRowAndTheOthersRun) {
  // fixed with three C'_T for two turbines: refused at reset, when the farm is known.
  const std::string f = write("fail.yaml", "base_case: case.yaml\nduration_s: 10\n"
                                           "dimensions:\n  controller: [greedy, {name: fixed, label: bad, settings: {ct: '1,1,1'}}, sfo]\n");
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
  EXPECT_EQ(r.code, 3) << r.output;
  const json res = json::parse(read(path("out") + "/results.json"));
  ASSERT_EQ(res["rows"].size(), 3u);
  EXPECT_EQ(res["rows"][0]["status"], "ok");
  EXPECT_EQ(res["rows"][1]["status"], "failed");
  EXPECT_NE(res["rows"][1]["error"].get<std::string>().find("1,1,1"), std::string::npos) << res["rows"][1].dump();
  EXPECT_EQ(res["rows"][2]["status"], "ok");

  // A rerun keeps the failed row (a failure is deterministic) and says so; --retry-failed runs it again.
  const auto again = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
  EXPECT_EQ(again.code, 3) << again.output;
  EXPECT_NE(again.output.find("3 already done, 0 to run"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("1 of the done scenarios failed before"), std::string::npos) << again.output;
  const std::string failed_row = path("out") + "/" + res["rows"][1]["id"].get<std::string>() + "/row.json";
  fs::remove(path("out") + "/results.json");
  std::ofstream(failed_row, std::ios::app) << " ";  // marks the old row: a retried scenario writes a new one
  const auto retried = run_cli("sweep " + f + " --out " + path("out") + " --no-figures --retry-failed");
  EXPECT_EQ(retried.code, 3) << retried.output;
  EXPECT_NE(retried.output.find("2 already done, 1 to run"), std::string::npos) << retried.output;
  EXPECT_NE(retried.output.find("1 failed scenarios run again"), std::string::npos) << retried.output;
  EXPECT_NE(read(failed_row).back(), ' ') << "the failed scenario was not run again";
  EXPECT_EQ(json::parse(read(path("out") + "/results.json"))["rows"][1]["status"], "failed");
}

TEST_F(Sweep, UnknownFieldIsExit2NamingIt) {
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\ndimensons:\n  inflow.u_ms: [8]\n",
                   {"dimensons", "did you mean 'dimensions'"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\ndimensions:\n  noise.sigma: [0.01]\n",
                   {"noise.sigma", "noise.power_rel_sigma"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\ndimensions:\n  inflow.speed: [8]\n",
                   {"inflow.speed"});
}

TEST_F(Sweep, EmptyDimensionIsExit2NamingIt) {
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\ndimensions:\n  inflow.u_ms: []\n",
                   {"dimensions.inflow.u_ms", "a non-empty list"});
}

TEST_F(Sweep, InvalidValueIsExit2NamingItsPlace) {
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: greedy}\ndimensions:\n  inflow.u_ms: [8, -3]\n",
                   {"dimensions.inflow.u_ms[1]", "-3"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10\ndimensions:\n  controller: [sfo, sfoo]\n",
                   {"dimensions.controller[1]", "sfoo"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: sfo}\ndimensions:\n  limits.yaw_rate_deg_s: [0.3, -1]\n",
                   {"dimensions.limits.yaw_rate_deg_s[1]", "-1", ">= 0"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10\nfixed: {controller: sfo}\ndimensions:\n  settings.step_yaw_dg: [3]\n",
                   {"step_yaw_dg"});
  expect_bad_input("base_case: case.yaml\nduration_s: 10.5\nfixed: {controller: sfo}\ndimensions:\n  inflow.u_ms: [8]\n",
                   {"duration_s", "10.5"});
}

TEST_F(Sweep, BrokenScenarioFoldersAreRunAgain) {
  const std::string f = six_scenarios("sweep.yaml", 20);
  ASSERT_EQ(run_cli("sweep " + f + " --out " + path("out") + " --quiet --no-figures").code, 0);
  const std::string reference = without_timings(read(path("out") + "/results.csv"));
  const json sweep = json::parse(read(path("out") + "/sweep.json"));
  const std::string a = sweep["scenarios"][1]["id"], b = sweep["scenarios"][4]["id"], c = sweep["scenarios"][5]["id"];
  fs::remove(path("out") + "/" + a + "/summary.json");              // a result file missing
  std::ofstream(path("out") + "/" + b + "/row.json") << "{\"id\": ";  // a half-written row
  const std::string d = sweep["scenarios"][2]["id"];
  json old_row = json::parse(read(path("out") + "/" + d + "/row.json"));
  ASSERT_EQ(old_row["schema_version"], 2);
  old_row.erase("schema_version");  // a row of a wflab before the sweep's schema
  std::ofstream(path("out") + "/" + d + "/row.json") << old_row.dump();
  const std::string kept = read(path("out") + "/" + c + "/row.json");
  const auto r = run_cli("sweep " + f + " --out " + path("out") + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3 already done, 3 to run"), std::string::npos) << r.output;
  EXPECT_EQ(json::parse(read(path("out") + "/" + d + "/row.json"))["schema_version"], 2);
  EXPECT_TRUE(fs::exists(path("out") + "/" + a + "/summary.json"));
  EXPECT_EQ(read(path("out") + "/" + c + "/row.json"), kept);
  EXPECT_EQ(without_timings(read(path("out") + "/results.csv")), reference);
}
