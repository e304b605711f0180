// `mpirun -np 3 wflab sweep` when a worker rank dies (issue 26.6): MPI cannot replace it and
// mpirun ends the job, SIGTERM to every rank, SIGKILL after odls_base_sigkill_timeout seconds.
// Rank 0 stops at the SIGTERM and writes the results: the scenarios done are ok rows, the others
// failed rows that say they were not run; a rerun runs those and only those. (Before, rank 0
// waited for the dead rank's result until it was killed: no results file.) With mpirun's default
// kill window rank 0 may die before that final write; the results file written as rows finished
// is then what is left. Label long: three mpirun launches and the kill sequences take several
// seconds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using wflab::test_support::run_process;

#ifdef WFLAB_TEST_MPIEXEC
namespace {
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace
#endif

#ifdef WFLAB_TEST_MPIEXEC
namespace {
// A folder with the small case and a sweep of four scenarios: the command that runs it under
// mpirun -np 3 with `mpi_options`, from that folder into out/.
std::string dead_rank_sweep(const fs::path& dir, const std::string& mpi_options) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << "name: small\n"
                                      "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                                      "inflow: {u_ms: 8.0}\nturbine: {diameter_m: 100}\nsolver: {linear_solver: gmres}\n"
                                      "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n";
  std::ofstream(dir / "sweep.yaml") << "name: dead_rank\nbase_case: case.yaml\nduration_s: 20\n"
                                       "dimensions:\n  inflow.u_ms: [8, 9, 10, 11]\n  controller: [greedy]\n";
  return "cd " + dir.string() + " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 " +
         std::string(WFLAB_TEST_MPIEXEC) + " -np 3 --oversubscribe " + mpi_options + " " + WFLAB_CLI +
         " sweep sweep.yaml --out out --no-figures";
}
}  // namespace
#endif

TEST(SweepMpi, ADeadRankEndsTheJobWithAResultsFileWhoseRowsSayWhatHappened) {
#ifndef WFLAB_TEST_MPIEXEC
  GTEST_SKIP() << "wflab built without MPI";
#else
  const fs::path dir = fs::temp_directory_path() / "wflab_sweep_mpi_dead_rank";
  // Rank 2 gets s1 first and dies on it (hidden --debug-kill-at, as by the OOM killer). The kill
  // sequence's wait is raised from 1 s to 3 s: rank 0's final atomic writes (with fsync) need
  // more than what is left of 1 s on a loaded machine (docs/sweeps.md).
  const std::string mpirun = dead_rank_sweep(dir, "--mca odls_base_sigkill_timeout 3");
  const auto killed = run_process(mpirun + " --quiet --debug-kill-at s1");
  EXPECT_NE(killed.code, 0) << killed.output;  // mpirun reports the killed rank
  ASSERT_TRUE(fs::exists(dir / "out" / "results.json")) << killed.output;
  const json res = json::parse(read(dir / "out" / "results.json"));
  ASSERT_EQ(res["rows"].size(), 4u);
  int ok = 0;
  for (const json& row : res["rows"]) {
    if (row["status"] == "ok") {
      ++ok;
      continue;
    }
    EXPECT_EQ(row["status"], "failed") << row.dump();
    EXPECT_EQ(row["error"].get<std::string>().rfind("not run: the sweep was stopped", 0), 0u) << row.dump();
  }
  EXPECT_NE(res["rows"][1]["status"], "ok") << res["rows"][1].dump();  // s1, whose rank died
  // The rows not run are not marked done: the same command runs them, and only them.
  const auto again = run_process(mpirun);  // not --quiet: the first line counts the rows kept
  EXPECT_EQ(again.code, 0) << again.output;
  const json done = json::parse(read(dir / "out" / "results.json"));
  for (const json& row : done["rows"]) EXPECT_EQ(row["status"], "ok") << row.dump();
  const std::string expect = std::to_string(ok) + " already done, " + std::to_string(4 - ok) + " to run";
  EXPECT_NE(again.output.find(expect), std::string::npos) << expect << " in:\n" << again.output;
  fs::remove_all(dir);
#endif
}

TEST(SweepMpi, WithTheDefaultKillWindowTheResultsFileStillHasARowForEveryScenario) {
  // mpirun's default wait between SIGTERM and SIGKILL (1 s) is often too short for rank 0's final
  // write, but results.json is rewritten (atomically) as rows finish, from before the first task
  // on: whenever rank 0 is killed, the file is complete and valid, each row done or "not run".
  // (Before, results.json was written only at the end: none in 5 of 5 launches.)
#ifndef WFLAB_TEST_MPIEXEC
  GTEST_SKIP() << "wflab built without MPI";
#else
  const fs::path dir = fs::temp_directory_path() / "wflab_sweep_mpi_default_window";
  const auto killed = run_process(dead_rank_sweep(dir, "") + " --quiet --debug-kill-at s1");
  EXPECT_NE(killed.code, 0) << killed.output;
  ASSERT_TRUE(fs::exists(dir / "out" / "results.json")) << killed.output;
  const json res = json::parse(read(dir / "out" / "results.json"));
  ASSERT_EQ(res["rows"].size(), 4u);
  int not_run = 0;
  for (const json& row : res["rows"]) {
    if (row["status"] == "ok") continue;
    ++not_run;
    EXPECT_EQ(row["status"], "failed") << row.dump();
    EXPECT_EQ(row["error"].get<std::string>().rfind("not run: ", 0), 0u) << row.dump();
  }
  EXPECT_EQ(res["failed"], not_run);
  EXPECT_NE(res["rows"][1]["status"], "ok") << res["rows"][1].dump();  // s1, whose rank died
  fs::remove_all(dir);
#endif
}
