// `wflab plot`: the figures of python/wflab/plots.py for a run or a bench folder, so a user never
// needs the script's path. Runs the Python the package is built for (WFLAB_PYTHON, with
// matplotlib) on the copy of plots.py next to the build's Python package, or on the source's.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/run_folder.hpp"

namespace wflab::cli {

namespace {
namespace fs = std::filesystem;

fs::path plots_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "python" / "wflab" / "plots.py";  // build/bin -> build/python
    if (fs::exists(beside)) return beside;
  }
  return fs::path(WFLAB_SOURCE_DIR) / "python" / "wflab" / "plots.py";
}
}  // namespace

int run_plots_script(const std::vector<std::string>& script_args) {
  const fs::path script = plots_script();
  if (!fs::exists(script)) throw IoError(script.string(), "plots.py is not installed next to this wflab");
  std::vector<std::string> args{WFLAB_PYTHON, script.string()};
  args.insert(args.end(), script_args.begin(), script_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw IoError(script.string(), "cannot start the Python that draws the figures");
  if (pid == 0) {
    execv(argv[0], argv.data());
    std::fprintf(stderr, "wflab plot: cannot run %s\n", argv[0]);
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 5;  // plots.py: 0 ok, 2 nothing to plot
}

int plot_command(const PlotOptions& o) {
  if (o.run_dir.empty() == !o.bench_dir)
    throw ConfigError("wflab plot", o.run_dir.empty() ? "" : o.run_dir, "either a run folder or --bench DIR");
  const std::string folder = o.bench_dir ? *o.bench_dir : o.run_dir;
  if (!fs::is_directory(folder)) throw ConfigError(o.bench_dir ? "--bench" : "RUN_DIR", folder, "an existing output folder");
  // A run's results without its completion mark: a run that was stopped or is still going, or an
  // earlier run's files (a failed run's failed_run_* files are drawn: they say what they are).
  if (!o.bench_dir && (fs::exists(fs::path(folder) / "timeseries.csv") || fs::exists(fs::path(folder) / "fields.csv")))
    io::require_complete_run_folder(folder, "RUN_DIR");
  std::vector<std::string> args;
  if (o.bench_dir) {
    args.push_back("--bench");
    args.push_back(*o.bench_dir);
  } else {
    args.push_back(o.run_dir);
  }
  if (o.out_dir) {
    args.push_back("--out");
    args.push_back(*o.out_dir);
  }
  return run_plots_script(args);
}

}  // namespace wflab::cli
