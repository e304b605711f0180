#!/usr/bin/python3
"""Figures from wflab's output files (needs only numpy and matplotlib; ffmpeg for the movie;
jsonschema, if installed, to check summary.json and results.json against docs/schemas/).

Two entry points:

    /usr/bin/python3 python/wflab/plots.py RUN_DIR [--out FIGDIR]
        any single `wflab run` output folder (timeseries.csv, summary.json, fields.csv,
        optional snapshots/). FIGDIR defaults to RUN_DIR/figures.

    /usr/bin/python3 python/wflab/plots.py --bench DIR [--out FIGDIR]
        a benchmark folder DIR/<label>/ of run folders (spinup, greedy, sfo, esc, ampc_rti and
        sensitivity runs named <controller>_<what changes>, e.g. sfo_step_yaw_3): the paper's
        figures. FIGDIR defaults to DIR/figures.

Missing runs and optional files are skipped with a message on stderr. Every file is written to
a temporary name in FIGDIR and renamed when complete. Exit code 0 when every figure that could be
made was made, 1 if any figure failed (the others are still written), 2 for a bad command line
or a folder with nothing to plot.

This file is the entry: which figures a folder gets, and writing them. The drawing is in its
siblings, each function returning its figure: plot_common.py (colours, names, drawing pieces),
plot_data.py (reading the files: Run, Field), plot_run.py (the figures of one run: layout, power,
inputs, R_k, u fields, u/v snapshots, movie), plot_bench.py (a bench folder's Fig. 2 and Fig. 5,
the AMPC study, a `wflab optimize` folder), loads_plots.py (the bench's gain against loads).
"""

import argparse
import os
import sys
import traceback

import matplotlib

if __package__:  # imported as wflab.plots: the package's modules; the caller's backend (Jupyter's) stays
    from . import estimation_plots, loads_plots, plot_bench, plot_run, tracking_plots  # noqa: E402
    from .plot_common import CONTROLLER_COLORS, DPI, note  # noqa: E402
    from .plot_data import Field, Run, read_csv  # noqa: E402
else:  # run as a script (`wflab plot`, the bench): the modules beside this file, no display
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    matplotlib.use("Agg")  # before any module below imports pyplot
    import estimation_plots  # noqa: E402
    import loads_plots  # noqa: E402
    import plot_bench  # noqa: E402
    import plot_run  # noqa: E402
    import tracking_plots  # noqa: E402
    from plot_common import CONTROLLER_COLORS, DPI, note  # noqa: E402
    from plot_data import Field, Run, read_csv  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

load_bench = plot_bench.load_bench  # {label: Run} of a bench folder
PAPER_CONTROLLERS = plot_bench.PAPER_CONTROLLERS


# ----------------------------------------------------------------------------------------------
# Writing


def save(fig, path):
    """Saves `fig` as PNG atomically (temporary file in the same folder, then rename)."""
    folder = os.path.dirname(path) or "."
    tmp = os.path.join(folder, f".{os.path.basename(path)}.tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=DPI, format="png", bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)
    print(f"plots: wrote {path}")


def write(fig, path):
    """Saves a figure a drawing function returned; None (nothing to draw, said on stderr) writes nothing."""
    if fig is not None:
        save(fig, path)


def run_jobs(jobs):
    """Runs each (what, job); 1 if any raised (reported, the others still run), else 0."""
    failed = 0
    for what, job in jobs:
        try:
            job()
        except Exception:  # one broken figure must not stop the others; reported and counted
            failed += 1
            note(f"the {what} figure failed:")
            traceback.print_exc()
    return 1 if failed else 0


# ----------------------------------------------------------------------------------------------
# The figures of one run folder


def fig_power(run, path):
    """path: the farm power of `run` (plot_run.power)."""
    write(plot_run.power(run), path)


def fig_inputs(run, path, title=None):
    """path: C'_T and yaw of every turbine, with the bounds (plot_run.inputs)."""
    write(plot_run.inputs(run, title), path)


def single_run_fields(run, out):
    """out/u_field.png: u at the start and the end of the run (plot_run.start_and_end_fields)."""
    write(plot_run.start_and_end_fields(run), os.path.join(out, "u_field.png"))


def single_run(folder, out):
    """Every figure of one run folder into out; the exit code of run_jobs (2: not a run folder)."""
    run = Run(folder)
    if run.is_empty():
        note(f"{folder}: no summary.json, timeseries.csv or fields.csv: not a wflab run folder")
        return 2
    os.makedirs(out, exist_ok=True)
    jobs = [("layout", lambda: write(plot_run.layout(run), os.path.join(out, "layout.png"))),
            ("power", lambda: fig_power(run, os.path.join(out, "power.png"))),
            ("inputs", lambda: fig_inputs(run, os.path.join(out, "inputs.png"))),
            ("R_k", lambda: write(plot_run.realtime_ratio([run], "realtime_ratio.png"),
                                  os.path.join(out, "realtime_ratio.png"))),
            ("u fields", lambda: single_run_fields(run, out)),
            ("movie", lambda: plot_run.movie(run, os.path.join(out, "u_field.mp4")))]
    if estimation_plots.has_estimate(run):  # a controller that saw an estimate (docs/estimation.md)
        jobs += [("estimation", lambda: estimation_plots.fig_estimation(run, os.path.join(out, "estimation.png"), plt, save, note)),
                 ("estimation fields", lambda: estimation_plots.fig_estimation_fields(
                     run, os.path.join(out, "estimation_fields.png"), plt, save, note, Field, read_csv))]
    return run_jobs(jobs)


# ----------------------------------------------------------------------------------------------
# The figures of a bench folder, its AMPC study, a `wflab optimize` folder


def fig_bench_power(runs, path):
    """path: Fig. 2, each controller's farm power against greedy (plot_bench.power)."""
    write(plot_bench.power(runs, os.path.basename(path)), path)


def bench(folder, out):
    """The paper's figures of a bench folder into out; the exit code of run_jobs (2: no runs)."""
    if not os.path.isdir(folder):
        note(f"{folder}: not a folder")
        return 2
    runs = load_bench(folder)
    if not runs:
        note(f"{folder}: no run folders (DIR/<label>/ with summary.json or timeseries.csv)")
        return 2
    note("runs found: " + ", ".join(runs))
    os.makedirs(out, exist_ok=True)
    ref = runs.get("spinup") or next(iter(runs.values()))
    sfo = runs.get("sfo")

    def layout():
        write(plot_run.layout(ref, title="Fig. 1: layout (turbine positions / D)"), os.path.join(out, "fig1_layout.png"))

    def inputs():
        if sfo is None:
            note("no sfo run; no Fig. 3")
            return
        fig_inputs(sfo, os.path.join(out, "fig3_sfo_inputs.png"), title="Fig. 3: SFO's C'$_T$ and yaw, with the bounds")

    def ratio():
        present = [runs[c] for c in PAPER_CONTROLLERS if c in runs]
        if not present:
            note("no controller runs; no Fig. 4")
            return
        write(plot_run.realtime_ratio(present, "fig4_realtime_ratio.png",
                                      title="Fig. 4: real-time ratio R$_k$ = (cumulative update time) / t$_k$"),
              os.path.join(out, "fig4_realtime_ratio.png"))

    def ampc_flow():
        ampc = runs.get("ampc_rti")
        if ampc is None:
            note("no ampc_rti run; no AMPC-RTI flow picture")
            return
        write(plot_run.flow_uv(ampc, "AMPC-RTI: streamwise u and lateral v", geom=ref.geometry()),
              os.path.join(out, "fig6_ampc_flow.png"))

    def sfo_movie():
        if sfo is None:
            note("no sfo run; no movie")
            return
        plot_run.movie(sfo, os.path.join(out, "sfo_u_field.mp4"), title="u field during SFO")

    return run_jobs([("Fig. 1", layout), ("Fig. 2", lambda: fig_bench_power(runs, os.path.join(out, "fig2_power.png"))),
                     ("Fig. 3", inputs), ("Fig. 4", ratio),
                     ("u fields", lambda: write(plot_bench.end_fields(runs), os.path.join(out, "fig5_u_fields.png"))),
                     ("AMPC-RTI flow", ampc_flow), ("movie", sfo_movie),
                     ("loads", lambda: loads_plots.fig_gain_vs_loads(runs, os.path.join(out, "fig7_gain_vs_loads.png"),
                                                                     plt, CONTROLLER_COLORS, save, note)),
                     ("tracking", lambda: tracking_plots.fig_tracking(folder, runs, os.path.join(out, "fig8_tracking.png"),
                                                                      plt, CONTROLLER_COLORS, save, note))])


def fig_ampc_study(folder, path):
    """Exit code: 0 written, 2 nothing to draw (no results.json or no study rows)."""
    fig = plot_bench.ampc_study(folder)
    if fig is None:
        return 2
    save(fig, path)
    return 0


def fig_optimum(folder, path):
    """Exit code: 0 written, 2 not a `wflab optimize` folder."""
    fig = plot_bench.optimum(folder)
    if fig is None:
        return 2
    save(fig, path)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description="Figures from wflab output folders (matplotlib; ffmpeg for MP4).")
    p.add_argument("run_dir", nargs="?", help="a `wflab run` output folder")
    p.add_argument("--bench", metavar="DIR", help="a benchmark folder DIR/<label>/ of run folders")
    p.add_argument("--ampc-study", metavar="DIR", help="an AMPC study folder (wflab bench --only ampc_study): "
                   "fig7_ampc_study.png only")
    p.add_argument("--optimum", metavar="DIR", help="a `wflab optimize` folder: DIR/optimum.png (or in --out)")
    p.add_argument("--out", metavar="FIGDIR", help="where the figures go (default: <folder>/figures)")
    a = p.parse_args(argv)
    if sum(bool(x) for x in (a.run_dir, a.bench, a.ampc_study, a.optimum)) != 1:
        p.print_usage(sys.stderr)
        note("give one of RUN_DIR, --bench DIR, --ampc-study DIR, --optimum DIR")
        return 2
    if a.optimum:
        out = a.out or a.optimum
        os.makedirs(out, exist_ok=True)
        return fig_optimum(a.optimum, os.path.join(out, "optimum.png"))
    if a.ampc_study:
        out = a.out or os.path.join(a.ampc_study, "figures")
        os.makedirs(out, exist_ok=True)
        return fig_ampc_study(a.ampc_study, os.path.join(out, "fig7_ampc_study.png"))
    if a.bench:
        return bench(a.bench, a.out or os.path.join(a.bench, "figures"))
    if not os.path.isdir(a.run_dir):
        note(f"{a.run_dir}: not a folder")
        return 2
    return single_run(a.run_dir, a.out or os.path.join(a.run_dir, "figures"))


if __name__ == "__main__":
    sys.exit(main())
