#pragma once
// The CLI's subcommands. Each returns the process exit code; errors are thrown as
// ConfigError (exit 2) or NumericalError (exit 3) and mapped in main.cpp.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wflab/harness/loads.hpp"
#include "wflab/io/case_config.hpp"

namespace wflab::cli {

struct RunOptions {
  std::string case_file;
  double duration_s = 0;
  std::string out_dir;
  std::optional<std::string> ct;        // "--ct" text
  std::optional<std::string> yaw_deg;   // "--yaw" text
  std::optional<std::string> inputs;    // "--inputs" CSV
  std::optional<std::string> inflow;    // "--inflow" CSV: a time-varying inflow (overrides the case's)
  std::optional<std::string> save_state;
  std::optional<std::string> load_state;
  std::optional<std::string> initial_commands;  // run folder / summary.json / optimum.json: q_{-1}
  std::optional<std::string> linear_solver;  // override of solver.linear_solver
  std::optional<std::string> controller;
  std::optional<std::string> controller_config;
  std::vector<std::string> set;             // --set key=value
  std::string estimator = "perfect";
  std::optional<std::string> estimator_config;  // --estimator-config YAML: the estimator's settings, measurements
  std::optional<std::string> wind_preview;      // --wind-preview perfect|persistence
  std::optional<std::string> faults;            // --faults YAML: drop-outs, stuck sensors, trips (docs/estimation.md)
  long snapshot_every = 0;                  // --snapshot-every N: u, v every N steps (0 = none)
  harness::LoadsOptions loads;              // --wohler-exponent, --del-cycles, --yaw-dead-band
  bool quiet = false;
  long debug_internal_error_at_step = 0;    // hidden, for tests: an internal error after step K (0 = none)
};

/// `wflab run`. @throws ConfigError, NumericalError, IoError (exit 2, 3, 4); with
/// --debug-internal-error-at-step K (fault injection for the tests) a std::logic_error from
/// inside the run loop after step K, which main reports as an internal error (exit 5).
int run_command(const RunOptions& options);

/// Options of `wflab bench` (the paper's benchmark, controllers.md §4–§6).
struct BenchOptions {
  std::string case_file;
  std::string out_dir;
  std::vector<std::string> only;       // run labels to run (empty: all); the spin-up always runs
  double spinup_s = 6000;              // greedy spin-up from uniform flow [s] (§4.1)
  double duration_scale = 1.0;         // multiplies every run length (rounded to whole steps)
  std::vector<std::string> durations;  // "label=seconds" overrides, after the scale
  std::optional<std::string> scenario; // --scenario NAME: the controllers through a wind scenario
  double optimum_every_s = 60.0;       // --optimum-every: waypoints of the quasi-static optimum [s]
  std::vector<double> optimum_at_s;    // --optimum-at: its waypoint times instead [s]
  bool no_optimum = false;             // --no-optimum: without it
  bool quiet = false;
  std::vector<std::string> debug_damage;  // hidden, for tests: LABEL=summary|timeseries (damage_run_output)
};

/// Spin-up, then every selected run one after another through run_command(); writes
/// OUT/results.json and OUT/results.md. A run that fails numerically, or whose output cannot be
/// written or read back (a malformed summary.json, an empty CSV cell), is a failed row with its
/// error (`error_kind` numerical or io); the other runs still run. Returns 0; 3 if a run failed
/// numerically; 4 if a run's output could not be written or read back (4 wins over 3).
/// @throws ConfigError for a bad option (before anything runs or is written)
/// @throws NumericalError if the spin-up fails (no run can start without it)
/// @throws IoError if OUT, the spin-up's output or results.json cannot be written or read back
int bench_command(const BenchOptions& options);
/// `wflab bench --scenario NAME` (apps/wflab/scenario_bench.cpp): greedy, SFO, ESC, AMPC-RTI through
/// cases/scenarios/NAME.yaml (next to the case file's folder) or a scenario file path.
int scenario_bench_command(const BenchOptions& options);
/// Options of `wflab sweep` (docs/sweeps.md).
struct SweepOptions {
  std::string sweep_file;
  std::string out_dir;
  int jobs = 1;             // worker processes on this machine (1: in this process)
  bool quiet = false;
  bool no_figures = false;  // skip the matplotlib figures
  bool retry_failed = false;  // a rerun also redoes the scenarios whose rows say failed
  std::vector<std::string> debug_kill_at;  // hidden, for tests: SIGKILL the process about to run these scenario ids
};

/// Runs a sweep file's scenarios (apps/wflab/sweep_command.cpp): serial, on --jobs N forked
/// workers, or on the ranks of an MPI launch. Returns 0, or 3 if a scenario failed (its row says
/// why; the others ran). @throws ConfigError for a bad sweep file or option (before anything
/// runs), or if --out holds another sweep's results.
int sweep_command(const SweepOptions& options);
/// load_case_file, with the file's path in front of every validation issue's key.
/// @throws ConfigError
[[nodiscard]] io::CaseConfig load_case(const std::string& case_file);
int check_config_command(const std::string& case_file);

/// `wflab reference cases` (docs/cases.md as Markdown) or `controllers` (the defaults as JSON).
int reference_command(const std::string& what);

/// Options of `wflab optimize` (the best steady inputs, docs/optimum.md).
struct OptimizeOptions {
  std::string case_file;
  std::string out_dir;
  std::string objective = "power";      // power | sfo_cost
  std::string algorithm = "lbfgs";      // lbfgs | slsqp | mma (NLopt)
  long starts = 8;                      // greedy, each --start, then seeded random ones
  std::uint64_t seed = 1;               // of the random starts
  std::vector<std::string> start_files; // --start: run folders / summary.json / optimum.json
  std::optional<std::string> sfo_config;  // SFO's settings (the cost weights of sfo_cost)
  std::vector<std::string> set;         // --set key=value of those settings
  long max_evaluations = 100;           // per start
  long max_time_steps = 500;            // per steady solve's pseudo-transient phases (more: a barrier)
  long verify_steps = 3000;             // time-stepped reachability check of every start's result
  std::optional<long> threads;          // starts at once; default: the cores, at most the starts
  bool no_figure = false;
  bool quiet = false;
};

/// Multi-start optimisation of the case's steady inputs; writes OUT/optimum.json, OUT/fields.csv
/// and OUT/optimum.png. @throws ConfigError for a bad option (before anything runs),
/// NumericalError if no start succeeds.
int optimize_command(const OptimizeOptions& options);

/// Runs python/wflab/plots.py with `args` under WFLAB_PYTHON; returns its exit code.
/// @throws IoError if the script is missing or cannot be started.
int run_plots_script(const std::vector<std::string>& args);

/// Options of `wflab plot` (the figures of python/wflab/plots.py).
struct PlotOptions {
  std::string run_dir;                    // a `wflab run` folder, or
  std::optional<std::string> bench_dir;   // --bench DIR: a `wflab bench` folder
  std::optional<std::string> out_dir;     // --out: where the figures go (default: <folder>/figures)
};
/// Runs plots.py with the Python the package is built for; returns its exit code (2: nothing to plot).
int plot_command(const PlotOptions& options);

}  // namespace wflab::cli
