// The sweep's forked-worker scheduler (apps/wflab/sweep_workers.cpp) when its workers die and no
// new one can be started: every task still gets exactly one result, saying what happened to it
// (issue 26.6: with every worker dead the loop stopped, the tasks not handed out got no result,
// their rows stayed null and the sweep wrote no results file).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep_workers.hpp"

using nlohmann::json;
using wflab::cli::SweepDispatchStats;
using wflab::cli::SweepTask;

namespace {

// From start() on, this process cannot open a descriptor beyond those it holds: every free number
// below the highest in use is filled with /dev/null and the soft RLIMIT_NOFILE is set just above
// it. A pipe then needs two descriptors that were closed since. restore() undoes both.
class NoNewDescriptors {
 public:
  void start() {
    ::getrlimit(RLIMIT_NOFILE, &old_);
    const int probe = ::open("/dev/null", O_RDONLY);  // the lowest free number
    int highest = probe;
    for (int fd = probe + 1; fd < 4096; ++fd)
      if (::fcntl(fd, F_GETFD) != -1) highest = fd;
    ::close(probe);
    for (;;) {  // fill every hole below `highest`
      const int fd = ::open("/dev/null", O_RDONLY);
      if (fd < 0) break;
      if (fd > highest) {
        ::close(fd);
        break;
      }
      fillers_.push_back(fd);
    }
    rlimit low = old_;
    low.rlim_cur = static_cast<rlim_t>(highest + 1);
    active_ = ::setrlimit(RLIMIT_NOFILE, &low) == 0;
  }
  void restore() {
    if (active_) ::setrlimit(RLIMIT_NOFILE, &old_);
    active_ = false;
    for (int fd : fillers_) ::close(fd);
    fillers_.clear();
  }
  [[nodiscard]] bool active() const { return active_; }
  ~NoNewDescriptors() { restore(); }

 private:
  rlimit old_{};
  bool active_ = false;
  std::vector<int> fillers_;
};

}  // namespace

TEST(SweepWorkers, WhenNoNewWorkerCanStartEveryTaskLeftIsANotRunResult) {
  // One worker: task 0 runs; then no descriptor can be created; task 1 kills its worker (as the
  // OOM killer would); its replacement cannot be started (no pipe), so tasks 2 and 3 are not run.
  const std::vector<SweepTask> tasks = {{1, 0}, {1, 1}, {1, 2}, {1, 3}};
  const wflab::cli::SweepWork work = [](const SweepTask& t) -> std::string {
    if (t.index == 1) ::raise(SIGKILL);
    return json({{"ran", t.index}}).dump();
  };
  NoNewDescriptors limit;
  std::map<long, std::vector<std::string>> results;
  const wflab::cli::SweepDone on_done = [&](const SweepTask& t, const std::string& r) {
    results[t.index].push_back(r);
    if (t.index == 0) limit.start();
  };
  SweepDispatchStats stats;
  wflab::cli::run_tasks_forked(tasks, 1, work, on_done, stats);
  const bool limited = limit.active();
  limit.restore();
  ASSERT_TRUE(limited) << "setrlimit(RLIMIT_NOFILE) refused: the test cannot stop new workers";

  ASSERT_EQ(results.size(), 4u) << "every task gets a result";
  for (const auto& [index, rs] : results) ASSERT_EQ(rs.size(), 1u) << "task " << index << " got " << rs.size() << " results";
  EXPECT_EQ(json::parse(results[0][0]), json({{"ran", 0}}));
  const std::string died = json::parse(results[1][0]).value("fatal", "");
  EXPECT_NE(died.find("died while running it"), std::string::npos) << results[1][0];
  for (long i : {2L, 3L}) {
    const std::string fatal = json::parse(results[i][0]).value("fatal", "");
    EXPECT_EQ(fatal.rfind("not run: ", 0), 0u) << results[i][0];
    EXPECT_NE(fatal.find("pipe"), std::string::npos) << results[i][0];  // why: the new worker's pipe
  }
  EXPECT_EQ(stats.results, 4);
}
