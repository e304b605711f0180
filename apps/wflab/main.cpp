// wflab command-line interface (CLI11). Exit codes: 0 ok, 2 bad input, 3 numerical failure,
// 4 an output cannot be written, 5 internal error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "number_flags.hpp"
#include "steady_optimiser.hpp"
#include "wflab/core/build_info.hpp"
#include "wflab/core/error.hpp"

namespace {
constexpr int kExitBadInput = 2;
constexpr int kExitNumerical = 3;
constexpr int kExitIo = 4;
constexpr int kExitInternal = 5;
}  // namespace

int main(int argc, char** argv) {
  using namespace wflab;
  cli::register_steady_optimiser();  // ampc_rti's initial_guess steady_optimum
  CLI::App app{"wflab: dynamic wind-farm flow simulation (WFSim model) and closed-loop control"};
  app.require_subcommand(1);
  const wflab::BuildInfo build = wflab::build_info();
  app.set_version_flag("--version", "wflab " + build.version + " (" + build.git_commit + ", " + build.build_type + ", " +
                                        build.compiler + ")");
  app.option_defaults()->always_capture_default();  // --help shows every option's default

  cli::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Simulate a case with constant or scheduled turbine inputs");
  run_cmd->add_option("--case", run.case_file, "Case file (YAML)")->required();
  // A required option has no default to show (its member's initial value is never used).
  run_cmd->add_option("--duration", run.duration_s, "Simulated time [s]")->required()->check(cli::finite_number())->default_str("");
  run_cmd->add_option("--out", run.out_dir, "Output folder (created if missing)")->required();
  run_cmd->add_option("--ct", run.ct, "C'_T of every turbine, or a comma list (one per turbine); default 2");
  run_cmd->add_option("--yaw", run.yaw_deg, "Yaw [deg] of every turbine, or a comma list; default 0");
  run_cmd->add_option("--inputs", run.inputs,
                      "Input schedule CSV: t_s,CT_1..CT_N,yaw_1_deg..yaw_N_deg (each row holds from its t_s)");
  run_cmd->add_option("--inflow", run.inflow,
                      "Time-varying inflow CSV: t_s,u_ms,v_ms or t_s,speed_ms,direction_deg (linear in time between rows; "
                      "replaces the case's inflow.schedule)");
  run_cmd->add_option("--save-state", run.save_state, "Write the final flow state (checkpoint) to FILE");
  run_cmd->add_option("--load-state", run.load_state, "Start from a checkpoint (time continues from it)");
  run_cmd->add_option("--initial-commands", run.initial_commands,
                      "The inputs applied before t = 0, where the controller starts: a run's final inputs (its folder "
                      "or summary.json) or an optimum.json's best; default greedy's (C'_T 2, yaw 0)");
  run_cmd->add_option("--linear-solver", run.linear_solver, "Override solver.linear_solver: klu, eigen_lu, gmres");
  run_cmd->add_option("--controller", run.controller,
                      "Close the loop with a registered controller (greedy, fixed, sfo, esc, ampc_rti, ...)");
  run_cmd->add_option("--controller-config", run.controller_config, "Controller settings (YAML)");
  run_cmd->add_option("--set", run.set, "Override one controller setting: key=value (repeatable)");
  run_cmd->add_option("--estimator", run.estimator,
                      "Flow estimator for model-based controllers: perfect (the plant's state), open_loop, enkf "
                      "(docs/estimation.md)");
  run_cmd->add_option("--estimator-config", run.estimator_config,
                      "The estimator's settings, its measurements and wind_preview (YAML, docs/estimation.md)");
  run_cmd->add_option("--faults", run.faults,
                      "Faults during the run: sensor drop-outs, stuck sensors, turbine trips (a YAML faults: list, or a "
                      "scenario file's; times from the run's start; docs/estimation.md)");
  run_cmd->add_option("--wind-preview", run.wind_preview,
                      "What a model-based controller's model knows of the wind: perfect (the inflow schedule) or "
                      "persistence (its estimate's inflow held); default perfect with --estimator perfect, else persistence");
  run_cmd->add_option("--wohler-exponent", run.loads.wohler_exponent,
                      "Wöhler exponent m of the DELs in summary.json's loads (default 4, a steel tower; 10 for blades)")
      ->check(cli::finite_number());
  run_cmd->add_option("--del-cycles", run.loads.equivalent_cycles,
                      "Equivalent cycles N_eq of the DELs (default 0: the run's duration in seconds, 1 Hz)")
      ->check(cli::finite_number());
  run_cmd->add_option("--yaw-dead-band", run.loads.yaw_dead_band_deg,
                      "Yaw moves above this [deg] count in yaw_duty and yaw_reversals (default 0.01)")
      ->check(cli::finite_number());
  run_cmd->add_option("--snapshot-every", run.snapshot_every,
                      "Write the u, v field, time and turbine commands every N steps (and at the first and last "
                      "step) to OUT/snapshots/ (0 = none)")->check(cli::whole_number());
  run_cmd->add_flag("--quiet", run.quiet, "No progress or summary line on stderr");
  // Fault injection for the tests (docs/testing.md), not shown by --help.
  run_cmd->add_option("--debug-internal-error-at-step", run.debug_internal_error_at_step,
                      "Throw an internal error from the run loop after step K")
      ->group("")->check(cli::whole_number());

  cli::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "The paper's benchmark: greedy spin-up, then every controller run "
                                                "one after another from it; writes results.json and results.md");
  bench_cmd->add_option("--case", bench.case_file, "Case file (YAML), e.g. cases/paper_3x3.yaml")->required();
  bench_cmd->add_option("--out", bench.out_dir, "Output folder (created if missing)")->required();
  bench_cmd->add_option("--only", bench.only,
                        "Comma list of runs: greedy, sfo, sfo_step_yaw_3, sfo_wfsim_linear, esc, esc_gain_yaw_x10, ampc_rti (the default set, "
                        "then the steady optimum: optimum), ampc_rti_fixed_step (only when named)")
      ->delimiter(',');
  bench_cmd->add_option("--spinup", bench.spinup_s, "Greedy spin-up from uniform flow [s] (default 6000)")->check(cli::finite_number());
  bench_cmd->add_option("--duration-scale", bench.duration_scale,
                        "Multiply every run length (greedy and ESC 40000, SFO 10000, ESC gain_yaw x10 20000, AMPC 1000 s)")->check(cli::finite_number());
  bench_cmd->add_option("--duration", bench.durations, "Run length of one run: LABEL=SECONDS (repeatable)");
  auto* scenario_opt = bench_cmd->add_option("--scenario", bench.scenario,
                        "Run greedy, sfo, esc and ampc_rti through a wind scenario instead: NAME of cases/scenarios/NAME.yaml "
                        "(next to the case's folder) or a file; writes OUT/scenario_results.{json,md}");
  bench_cmd->add_option("--optimum-every", bench.optimum_every_s,
                        "With --scenario: waypoints of the quasi-static optimum every SECONDS (default 60; "
                        "OUT/moving_optimum.json)")->needs(scenario_opt)->check(cli::finite_number());
  bench_cmd->add_option("--optimum-at", bench.optimum_at_s,
                        "With --scenario: the quasi-static optimum's waypoint times [s], comma list, instead")
      ->needs(scenario_opt)->delimiter(',')->check(cli::finite_number());
  bench_cmd->add_flag("--no-optimum", bench.no_optimum, "With --scenario: without the quasi-static optimum")->needs(scenario_opt);
  bench_cmd->add_flag("--quiet", bench.quiet, "No progress on stderr");
  // Fault injection for the tests (docs/testing.md), not shown by --help.
  bench_cmd->add_option("--debug-damage", bench.debug_damage, "LABEL=summary|timeseries|diverge: damage a run's output, or fail it numerically")
      ->group("");

  cli::PlotOptions plot;
  auto* plot_cmd = app.add_subcommand("plot", "Figures of a run folder or of a bench folder (python/wflab/plots.py, matplotlib)");
  plot_cmd->add_option("run_dir", plot.run_dir, "A `wflab run` output folder");
  plot_cmd->add_option("--bench", plot.bench_dir, "A `wflab bench` output folder (the paper's figures)");
  plot_cmd->add_option("--out", plot.out_dir, "Where the figures go (default: <folder>/figures)");

  cli::OptimizeOptions opt;
  auto* opt_cmd = app.add_subcommand("optimize", "The best steady inputs of a case (NLopt, exact gradients, several starts): "
                                                 "OUT/optimum.json, OUT/fields.csv (the steady field), OUT/optimum.png");
  opt_cmd->add_option("--case", opt.case_file, "Case file (YAML), constant inflow")->required();
  opt_cmd->add_option("--out", opt.out_dir, "Output folder (created if missing)")->required();
  opt_cmd->add_option("--objective", opt.objective,
                      "power (maximise the steady farm power) or sfo_cost (minimise SFO's regularised cost J, controllers.md 1.1)");
  opt_cmd->add_option("--starts", opt.starts, "Number of starts: greedy, each --start, then seeded random ones in the bounds")->check(cli::whole_number());
  opt_cmd->add_option("--seed", opt.seed, "Seed of the random starts")->check(cli::whole_number(0));
  opt_cmd->add_option("--start", opt.start_files,
                      "Also start from a run's final inputs (a `wflab run` folder, e.g. an SFO run) or an optimum.json "
                      "(repeatable)");
  opt_cmd->add_option("--algorithm", opt.algorithm, "NLopt algorithm: lbfgs, slsqp or mma");
  opt_cmd->add_option("--max-evaluations", opt.max_evaluations, "Steady solves per start at most")->check(cli::whole_number());
  opt_cmd->add_option("--max-time-steps", opt.max_time_steps,
                      "Time steps a steady solve may take between Newton attempts, in all (beyond: no steady state, a barrier)")->check(cli::whole_number());
  opt_cmd->add_option("--verify-steps", opt.verify_steps,
                      "Time steps of the check that each start's result is reached by the time stepping from greedy's "
                      "steady state (0: no check)")->check(cli::whole_number());
  opt_cmd->add_option("--threads", opt.threads,
                      "Starts run at once, one thread each (default: the number of cores, at most the number of "
                      "starts); the results do not depend on it")->check(cli::whole_number());
  opt_cmd->add_option("--sfo-config", opt.sfo_config, "SFO settings (YAML) whose p_ref_w, mu, mu_yaw_per_deg2 define sfo_cost");
  opt_cmd->add_option("--set", opt.set, "Override one SFO setting: key=value (repeatable)");
  opt_cmd->add_flag("--no-figure", opt.no_figure, "Do not draw OUT/optimum.png");
  opt_cmd->add_flag("--quiet", opt.quiet, "No progress or summary line on stderr");

  std::string reference_what;
  auto* ref_cmd = app.add_subcommand("reference", "Print a reference docs/ is generated from (make docs)");
  ref_cmd->add_option("what", reference_what, "cases (Markdown) or controllers (the defaults, JSON)")->required();
  cli::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "Run a sweep file's scenarios (a base case x dimensions; docs/sweeps.md): "
                                                "one run folder each, OUT/results.{csv,json,md} and figures; resumable; "
                                                "--jobs N local workers, or under mpirun -np N");
  sweep_cmd->add_option("file", sweep.sweep_file, "Sweep file (YAML), e.g. cases/sweeps/speeds_small.yaml")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "Output folder (created if missing; a rerun resumes it)")->required();
  sweep_cmd->add_option("--jobs", sweep.jobs, "Worker processes on this machine (default 1; 1 under mpirun)")->check(cli::whole_number());
  sweep_cmd->add_flag("--quiet", sweep.quiet, "No progress on stderr");
  sweep_cmd->add_flag("--no-figures", sweep.no_figures, "Do not run the matplotlib figure script");
  sweep_cmd->add_flag("--retry-failed", sweep.retry_failed,
                      "On a rerun, run the scenarios whose rows say failed again (they are kept otherwise: a failure "
                      "is deterministic for the same wflab)");
  // Fault injection for the tests (docs/testing.md), not shown by --help.
  sweep_cmd->add_option("--debug-kill-at", sweep.debug_kill_at,
                        "SIGKILL the process about to run scenario ID or sN (a worker with --jobs, else the sweep)")
      ->group("");

  std::string check_file;
  auto* check_cmd = app.add_subcommand("check-config", "Validate a case file and print its grid and turbine cells");
  check_cmd->add_option("file", check_file, "Case file (YAML)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (*run_cmd) return cli::run_command(run);
    if (*bench_cmd) return bench.scenario ? cli::scenario_bench_command(bench) : cli::bench_command(bench);
    if (*sweep_cmd) return cli::sweep_command(sweep);
    if (*opt_cmd) return cli::optimize_command(opt);
    if (*check_cmd) return cli::check_config_command(check_file);
    if (*plot_cmd) return cli::plot_command(plot);
    if (*ref_cmd) return cli::reference_command(reference_what);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "wflab: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "wflab: %s\nNo results were written.\n", e.what());
    return kExitNumerical;
  } catch (const IoError& e) {
    std::fprintf(stderr, "wflab: I/O failure: %s\n", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wflab: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return 0;
}
