// MPI scheduling of a sweep (see sweep_workers.hpp): rank 0 coordinates, ranks 1..N-1 work.
// Waiting ranks poll with MPI_Iprobe and sleep 1 ms in between, so an idle rank does not spin a
// core that a working rank on the same machine needs (OpenMPI's blocking calls busy-wait).
//
// A rank that dies cannot be replaced under MPI: mpirun (OpenMPI's default) ends the job, sending
// SIGTERM to every other rank and SIGKILL a second later (odls_base_sigkill_timeout). Rank 0
// catches SIGTERM and SIGINT while it coordinates: it stops waiting and reports every task still
// running or not handed out as "not run", so the sweep writes its results before it is killed.
#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <nlohmann/json.hpp>

#include "sweep_workers.hpp"
#include "wflab/core/timer.hpp"

namespace wflab::cli {

namespace {
constexpr int kTagTask = 1;
constexpr int kTagResult = 2;

volatile std::sig_atomic_t g_stop_signal = 0;  // the signal that stops rank 0's dispatch (0: none)

extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// From the first dispatch on, SIGTERM and SIGINT stop rank 0's dispatch instead of the process.
void catch_stop_signals() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
}

std::string stopped_text() {
  return nlohmann::json({{"fatal", "not run: the sweep was stopped (signal " + std::to_string(g_stop_signal) +
                                       "; mpirun stops every rank when one dies)"}}).dump();
}

// Waits for a result from any worker rank without busy-waiting; false if a stop signal came first.
bool wait_for_result(MPI_Status& st) {
  for (int flag = 0;;) {
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) return true;
    if (g_stop_signal) return false;
    ::usleep(1000);
  }
}

// Waits for a message with `tag` from `source` without busy-waiting; returns its status.
MPI_Status wait_for(int source, int tag) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    ::usleep(1000);
  }
}

void send_task(int rank, std::int64_t kind, std::int64_t index) {
  const std::int64_t msg[2] = {kind, index};
  MPI_Send(msg, 2, MPI_INT64_T, rank, kTagTask, MPI_COMM_WORLD);
}
}  // namespace

MpiWorld mpi_start() {
  bool launched = false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) launched = launched || std::getenv(v);
  if (!launched) return {};
  MpiWorld w;
  MPI_Init(nullptr, nullptr);
  w.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void mpi_finish(const MpiWorld& world) {
  if (world.active) MPI_Finalize();
}

void run_tasks_mpi(const MpiWorld& world, const std::vector<SweepTask>& tasks, const SweepDone& on_done,
                   SweepDispatchStats& stats) {
  catch_stop_signals();
  std::vector<SweepTask> running(static_cast<std::size_t>(world.size));
  std::vector<bool> is_busy(static_cast<std::size_t>(world.size), false);
  std::size_t next = 0;
  int busy = 0;
  // Stopped (a rank died, or the job was cancelled): every task running or not handed out has
  // the result "not run" (a failed row, not written to the folder: a rerun runs it).
  const auto report_stopped = [&] {
    std::vector<SweepTask> left;
    for (int r = 1; r < world.size; ++r)
      if (is_busy[static_cast<std::size_t>(r)]) left.push_back(running[static_cast<std::size_t>(r)]);
    left.insert(left.end(), tasks.begin() + static_cast<std::ptrdiff_t>(next), tasks.end());
    for (const SweepTask& t : left) {
      on_done(t, stopped_text());
      ++stats.results;
    }
  };
  if (g_stop_signal) return report_stopped();
  for (int r = 1; r < world.size && next < tasks.size(); ++r, ++busy) {
    running[static_cast<std::size_t>(r)] = tasks[next];
    is_busy[static_cast<std::size_t>(r)] = true;
    send_task(r, tasks[next].kind, tasks[next].index);
    ++next;
  }
  while (busy > 0) {
    MPI_Status st;
    if (!wait_for_result(st)) return report_stopped();
    const Stopwatch sw;
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    std::string r(static_cast<std::size_t>(len), '\0');
    MPI_Recv(r.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    on_done(running[static_cast<std::size_t>(st.MPI_SOURCE)], r);
    ++stats.results;
    if (next < tasks.size()) {
      running[static_cast<std::size_t>(st.MPI_SOURCE)] = tasks[next];
      send_task(st.MPI_SOURCE, tasks[next].kind, tasks[next].index);
      ++next;
    } else {
      is_busy[static_cast<std::size_t>(st.MPI_SOURCE)] = false;
      --busy;
    }
    stats.coordinator_s += sw.seconds();
  }
}

void mpi_stop_workers(const MpiWorld& world) {
  if (g_stop_signal) return;  // the job is being ended: a rank is gone, a send to it could abort rank 0
  for (int r = 1; r < world.size; ++r) send_task(r, -1, 0);
}

void mpi_worker_loop(const MpiWorld& world, const SweepWork& work) {
  (void)world;
  for (;;) {
    (void)wait_for(0, kTagTask);
    std::int64_t msg[2];
    MPI_Recv(msg, 2, MPI_INT64_T, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (msg[0] < 0) return;
    std::string r;
    try {
      r = work({static_cast<int>(msg[0]), static_cast<long>(msg[1])});
    } catch (const std::exception& e) {
      r = nlohmann::json({{"fatal", e.what()}}).dump();
    }
    MPI_Send(r.data(), static_cast<int>(r.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
  }
}

}  // namespace wflab::cli
