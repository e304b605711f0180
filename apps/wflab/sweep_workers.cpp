// Serial and forked-process scheduling of a sweep (see sweep_workers.hpp); MPI in sweep_mpi.cpp.
#include "sweep_workers.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>

#include "wflab/core/error.hpp"
#include "wflab/core/timer.hpp"

namespace wflab::cli {

namespace {
bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w);
  }
  return true;
}
bool read_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}

std::string run_guarded(const SweepWork& work, const SweepTask& t) {
  try {
    return work(t);
  } catch (const std::exception& e) {
    return nlohmann::json({{"fatal", e.what()}}).dump();
  }
}

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;
  bool busy = false;
  SweepTask task;
};

[[noreturn]] void worker_main(int in, int out, const SweepWork& work) {
  for (;;) {
    std::int64_t msg[2];
    if (!read_all(in, msg, sizeof msg) || msg[0] < 0) _exit(0);
    const std::string r = run_guarded(work, {static_cast<int>(msg[0]), static_cast<long>(msg[1])});
    const std::uint64_t len = r.size();
    if (!write_all(out, &len, sizeof len) || !write_all(out, r.data(), r.size())) _exit(1);
  }
}
}  // namespace

void run_tasks_serial(const std::vector<SweepTask>& tasks, const SweepWork& work, const SweepDone& on_done,
                      SweepDispatchStats& stats) {
  for (const auto& t : tasks) {
    const std::string r = run_guarded(work, t);  // as a forked worker does: the same rows for any --jobs
    const Stopwatch sw;
    on_done(t, r);
    stats.coordinator_s += sw.seconds();
    ++stats.results;
  }
}

void run_tasks_forked(const std::vector<SweepTask>& tasks, int jobs, const SweepWork& work, const SweepDone& on_done,
                      SweepDispatchStats& stats) {
  if (tasks.empty()) return;
  const int n = std::min<int>(jobs, static_cast<int>(tasks.size()));
  std::vector<Worker> workers(static_cast<std::size_t>(n));
  ::signal(SIGPIPE, SIG_IGN);
  // Starts a worker process in slot w (also to replace one that died).
  const auto spawn = [&](Worker& w) {
    int a[2], b[2];
    if (::pipe(a) != 0) throw IoError("pipe", std::string("cannot create a pipe: ") + std::strerror(errno));
    if (::pipe(b) != 0) {
      ::close(a[0]), ::close(a[1]);
      throw IoError("pipe", std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) throw IoError("fork", std::string("cannot start a worker process: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(a[1]);
      ::close(b[0]);
      for (auto& o : workers)
        if (o.pid > 0 && &o != &w) {
          if (o.to >= 0) ::close(o.to);
          if (o.from >= 0) ::close(o.from);
        }
      worker_main(a[0], b[1], work);
    }
    ::close(a[0]);
    ::close(b[1]);
    w = Worker{};
    w.pid = pid, w.to = a[1], w.from = b[0];
  };
  const auto reap = [](Worker& w) {
    if (w.to >= 0) ::close(w.to);
    if (w.from >= 0) ::close(w.from);
    int status = 0;
    if (w.pid > 0) ::waitpid(w.pid, &status, 0);
    w = Worker{};
  };
  for (auto& w : workers) spawn(w);
  std::size_t next = 0;
  // Gives worker w the next task, or tells it to stop. A task a worker cannot be sent goes to
  // the next free worker (a replacement if need be): every task is run exactly once.
  const auto hand_out = [&](Worker& w) {
    if (next < tasks.size()) {
      w.task = tasks[next];
      const std::int64_t msg[2] = {w.task.kind, w.task.index};
      w.busy = write_all(w.to, msg, sizeof msg);
      if (w.busy) ++next;
    } else {
      const std::int64_t stop[2] = {-1, 0};
      (void)write_all(w.to, stop, sizeof stop);
      w.busy = false;
    }
    return w.busy || next >= tasks.size();
  };
  // A worker that is gone (killed, out of memory): reaped, and replaced while tasks are left. If
  // no new worker can be started, the tasks not handed out yet are failed (a rerun runs them).
  const auto replace = [&](Worker& w) {
    reap(w);
    if (next >= tasks.size()) return;
    std::string why;
    try {
      spawn(w);
      if (hand_out(w)) return;
      why = "a new worker process cannot be reached";
    } catch (const IoError& e) {
      why = e.what();
    }
    reap(w);
    for (; next < tasks.size(); ++next) {
      on_done(tasks[next], nlohmann::json({{"fatal", "not run: " + why}}).dump());
      ++stats.results;
    }
  };
  for (auto& w : workers)
    if (!hand_out(w)) replace(w);
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<std::size_t> who;
    for (std::size_t i = 0; i < workers.size(); ++i)
      if (workers[i].busy) fds.push_back({workers[i].from, POLLIN, 0}), who.push_back(i);
    if (fds.empty()) break;
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw IoError("poll", std::strerror(errno));
    }
    for (std::size_t j = 0; j < fds.size(); ++j) {
      if (!(fds[j].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = workers[who[j]];
      std::uint64_t len = 0;
      std::string r;
      bool ok = read_all(w.from, &len, sizeof len);
      if (ok) {
        r.resize(len);
        ok = read_all(w.from, r.data(), len);
      }
      const Stopwatch sw;
      if (!ok) {  // the worker died while running its task: that task is failed, a new worker goes on
        const SweepTask lost = w.task;
        w.busy = false;
        replace(w);
        on_done(lost, nlohmann::json({{"fatal", "the worker process died while running it"}}).dump());
        ++stats.results;
        stats.coordinator_s += sw.seconds();
        continue;
      }
      on_done(w.task, r);
      ++stats.results;
      if (!hand_out(w)) replace(w);
      stats.coordinator_s += sw.seconds();
    }
  }
  for (auto& w : workers) reap(w);
}

#ifndef WFLAB_HAVE_MPI
MpiWorld mpi_start() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* e = std::getenv(v);
    if (e && std::atoi(e) > 1)
      throw ConfigError("mpirun", std::string(v) + "=" + e, "a wflab built with MPI (cmake -DWFLAB_WITH_MPI=ON), or --jobs N");
  }
  return {};
}
void mpi_finish(const MpiWorld&) {}
void run_tasks_mpi(const MpiWorld&, const std::vector<SweepTask>&, const SweepDone&, SweepDispatchStats&) {}
void mpi_worker_loop(const MpiWorld&, const SweepWork&) {}
void mpi_stop_workers(const MpiWorld&) {}
#endif

}  // namespace wflab::cli
