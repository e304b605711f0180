#pragma once
// Scheduling of a sweep's tasks (STYLE §12a: only apps/ knows about processes and MPI). A task is
// one spin-up or one scenario, named by its index; the work function runs it in a worker and
// returns a JSON text (the row); the coordinator hands out tasks one at a time to free workers
// (runs differ a lot in length) and gets each result through `on_done`, in completion order.
#include <functional>
#include <string>
#include <vector>

namespace wflab::cli {

struct SweepTask {
  int kind = 0;  // 0 spin-up, 1 scenario
  long index = 0;
};

using SweepWork = std::function<std::string(const SweepTask&)>;
using SweepDone = std::function<void(const SweepTask&, const std::string& result)>;

/// Statistics of the coordinator: the time it spent between a result and the next hand-out.
struct SweepDispatchStats {
  long results = 0;
  double coordinator_s = 0.0;  // wall time in the coordinator's own code (on_done, dispatch), not waiting
};

/// The tasks one after another in this process; an exception from `work` gives the result
/// {"fatal": "..."}, as in a forked worker.
void run_tasks_serial(const std::vector<SweepTask>& tasks, const SweepWork& work, const SweepDone& on_done,
                      SweepDispatchStats& stats);

/// The tasks on `jobs` forked worker processes. A worker that dies mid-task gives the result
/// {"fatal": "..."} for it and is replaced by a new one, so every task gets a result: run, or
/// {"fatal": "not run: ..."} if no new worker can be started. @throws IoError if the first
/// processes cannot be created.
void run_tasks_forked(const std::vector<SweepTask>& tasks, int jobs, const SweepWork& work, const SweepDone& on_done,
                      SweepDispatchStats& stats);

/// MPI, if this process was started by mpirun/srun (and wflab was built with MPI).
struct MpiWorld {
  bool active = false;  // MPI_Init was called
  int rank = 0;
  int size = 1;
};
/// Initializes MPI when the environment says this is an MPI launch; inactive otherwise.
MpiWorld mpi_start();
/// MPI_Finalize if mpi_start() initialized MPI.
void mpi_finish(const MpiWorld& world);
/// Rank 0: hands the tasks to ranks 1..size-1, one at a time, and collects the results.
void run_tasks_mpi(const MpiWorld& world, const std::vector<SweepTask>& tasks, const SweepDone& on_done,
                   SweepDispatchStats& stats);
/// Ranks >= 1: run the tasks rank 0 sends until it says stop (after every phase, until the end).
void mpi_worker_loop(const MpiWorld& world, const SweepWork& work);
/// Rank 0: tell every worker rank to stop (at the end, or when rank 0 fails).
void mpi_stop_workers(const MpiWorld& world);

}  // namespace wflab::cli
