// MPI scheduling of a sweep (see sweep_workers.hpp): rank 0 coordinates, ranks 1..N-1 work.
// Waiting ranks poll with MPI_Iprobe and sleep 1 ms in between, so an idle rank does not spin a
// core that a working rank on the same machine needs (OpenMPI's blocking calls busy-wait).
#include <mpi.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "sweep_workers.hpp"
#include "wflab/core/timer.hpp"

namespace wflab::cli {

namespace {
constexpr int kTagTask = 1;
constexpr int kTagResult = 2;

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
  std::vector<SweepTask> running(static_cast<std::size_t>(world.size));
  std::size_t next = 0;
  int busy = 0;
  for (int r = 1; r < world.size && next < tasks.size(); ++r, ++busy) {
    running[static_cast<std::size_t>(r)] = tasks[next];
    send_task(r, tasks[next].kind, tasks[next].index);
    ++next;
  }
  while (busy > 0) {
    const MPI_Status st = wait_for(MPI_ANY_SOURCE, kTagResult);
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
      --busy;
    }
    stats.coordinator_s += sw.seconds();
  }
}

void mpi_stop_workers(const MpiWorld& world) {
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
