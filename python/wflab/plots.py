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

Conventions (spec/wfsim-model.md §4.2, §7.3): the wind blows towards +x; a positive yaw γ pushes
the wake towards +y; the rotor axis is along the force on the flow, (−cos γ, sin γ), and the disk,
perpendicular to it, is drawn from (x, y) − D/2 (sin γ, cos γ) to (x, y) + D/2 (sin γ, cos γ).
The model itself does not rotate the disk on the grid (spec §1.5); the drawing shows the rotor's
orientation, not the cells the force acts on.
"""

import argparse
import csv
import json
import math
import os
import sys
import traceback

import numpy as np
import matplotlib

if __package__:  # imported as wflab.plots: the package's modules; the caller's backend (Jupyter's) stays
    from . import records  # noqa: E402
    from . import loads_plots  # noqa: E402
    from . import tracking_plots  # noqa: E402
else:  # run as a script (`wflab plot`, the bench): records.py beside this file, no display
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import records  # noqa: E402
    import loads_plots  # noqa: E402
    import tracking_plots  # noqa: E402

    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from matplotlib import animation  # noqa: E402

DPI = 150
FIELD_CMAP = "viridis"
ROTOR_COLOR = "white"
# One colour per controller, the same in every figure.
CONTROLLER_COLORS = {"greedy": "0.35", "sfo": "tab:blue", "ampc_rti": "tab:red", "esc": "tab:green",
                     "fixed": "tab:purple"}
CONTROLLER_TITLES = {"greedy": "greedy", "sfo": "SFO", "ampc_rti": "AMPC-RTI", "esc": "ESC", "fixed": "fixed inputs"}

plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10, "legend.fontsize": 8,
                     "axes.grid": True, "grid.alpha": 0.3})


def note(msg):
    print(f"plots: {msg}", file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Reading wflab's files


def read_csv(path):
    """A CSV file with a header line as {column: array}; numeric columns as float arrays
    ("nan"/"inf" included), other columns as arrays of str. None if the file is missing."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    header, body = rows[0], [r for r in rows[1:] if r]
    cols = {}
    for c, name in enumerate(header):
        values = [r[c] if c < len(r) else "nan" for r in body]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            cols[name] = np.array(values, dtype=str)
    return cols


def read_json(path, record=None):
    """The parsed file; None if it is missing or not valid JSON (a damaged run: noted, not drawn).
    record ("run-summary", "bench-results"): also checked against its schema (records.py,
    docs/schemas/); one that does not match is noted and ignored as well."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        try:
            doc = json.load(f)
        except ValueError as e:
            note(f"{path} is not valid JSON ({e}); ignored")
            return None
    if record:
        try:
            records.check(doc, record, path)
        except records.RecordError as e:
            note(f"{e}; ignored")
            return None
    return doc


class Field:
    """A u, v field file (i,j,x_m,y_m,u_ms,v_ms): x [nx], y [ny], u and v [ny, nx] in m/s."""

    def __init__(self, path):
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        i = data[:, 0].astype(int)
        j = data[:, 1].astype(int)
        nx, ny = i.max(), j.max()
        self.x = np.zeros(nx)
        self.y = np.zeros(ny)
        self.x[i - 1] = data[:, 2]
        self.y[j - 1] = data[:, 3]
        self.u = np.full((ny, nx), np.nan)
        self.v = np.full((ny, nx), np.nan)
        self.u[j - 1, i - 1] = data[:, 4]
        self.v[j - 1, i - 1] = data[:, 5]


class Run:
    """One `wflab run` output folder. Every attribute may be None when its file is missing."""

    def __init__(self, folder, label=None):
        self.folder = folder
        self.label = label or os.path.basename(os.path.normpath(folder))
        self.summary = read_json(os.path.join(folder, "summary.json"), "run-summary")
        self.ts = read_csv(os.path.join(folder, "timeseries.csv"))
        # A run that stopped with a numerical failure keeps only the steps before it: drawn, marked.
        self.failed = False
        if self.ts is None:
            self.ts = read_csv(os.path.join(folder, "failed_run_steps_before_failure.csv"))
            self.failed = self.ts is not None
        # Snapshots of a complete run, or those a failed run kept on the way to its failure.
        self.snapshot_dir = os.path.join(folder, "snapshots")
        if self.failed and not os.path.isdir(self.snapshot_dir):
            self.snapshot_dir = os.path.join(folder, "failed_run_snapshots_before_failure")
        self.snapshot_index = read_csv(os.path.join(self.snapshot_dir, "index.csv"))
        if self.snapshot_index is not None and "file" not in self.snapshot_index:
            note(f"{folder}/snapshots/index.csv has no 'file' column; snapshots ignored")
            self.snapshot_index = None

    @property
    def fields_path(self):
        p = os.path.join(self.folder, "fields.csv")
        return p if os.path.isfile(p) else None

    def is_empty(self):
        return self.summary is None and self.ts is None and self.fields_path is None

    @property
    def controller(self):
        s = self.summary or {}
        name = s.get("controller", {}).get("name", "")
        if not name and self.failed:  # no summary.json: the bench names a run after its controller
            name = next((c for c in sorted(CONTROLLER_TITLES, key=len, reverse=True)
                         if self.label == c or self.label.startswith(c + "_")), "")
        return name

    @property
    def title(self):
        """The controller's name, plus what a sensitivity run changes (from its folder label)."""
        base = CONTROLLER_TITLES.get(self.controller, self.controller or self.label)
        if self.controller and self.label.startswith(self.controller + "_"):
            return f"{base} ({self.label[len(self.controller) + 1:].replace('_', ' ')})"
        return base

    @property
    def n_turbines(self):
        if self.ts is not None:
            return sum(1 for c in self.ts if c.startswith("CT_"))
        g = self.geometry()
        return len(g["turbines"]) if g else 0

    def geometry(self):
        """Domain lengths, turbine positions [m] and rotor diameter [m] from summary.json."""
        case = (self.summary or {}).get("case")
        if not case:
            return None
        try:
            return {"lx": float(case["domain"]["length_x_m"]), "ly": float(case["domain"]["length_y_m"]),
                    "D": float(case["turbine"]["diameter_m"]),
                    "turbines": [(float(t["x_m"]), float(t["y_m"])) for t in case["farm"]["turbines"]]}
        except (KeyError, TypeError, ValueError):
            return None

    def bounds(self):
        """(ct_min, ct_max, yaw_min_deg, yaw_max_deg) of a closed-loop run, else None (a plain run's
        bounds are only the plant's input ranges)."""
        c = (self.summary or {}).get("controller", {})
        b = c.get("bounds")
        if not b or c.get("name") == "fixed":
            return None
        try:
            return float(b["ct_min"]), float(b["ct_max"]), float(b["yaw_min_deg"]), float(b["yaw_max_deg"])
        except (KeyError, TypeError, ValueError):
            return None

    def start_time(self):
        run = (self.summary or {}).get("run", {})
        if run.get("start_time_s") is not None:
            return float(run["start_time_s"])
        if self.ts is not None and "t_s" in self.ts and len(self.ts["t_s"]):
            return float(self.ts["t_s"][0]) - self.dt()
        return 0.0

    def dt(self):
        try:
            return float(self.summary["case"]["time"]["dt_s"])
        except (KeyError, TypeError, ValueError):
            t = self.ts["t_s"] if self.ts is not None and "t_s" in self.ts else []
            return float(t[1] - t[0]) if len(t) > 1 else 1.0

    def time_since_start(self):
        return self.ts["t_s"] - self.start_time()

    def final_yaw_deg(self, n):
        try:
            y = [float(v) for v in self.summary["final"]["commands"]["yaw_deg"]]
            if len(y) == n:
                return y
        except (KeyError, TypeError, ValueError):
            pass
        if self.ts is not None and all(f"yaw_{t}_deg" in self.ts for t in range(1, n + 1)) and len(self.ts["t_s"]):
            return [float(self.ts[f"yaw_{t}_deg"][-1]) for t in range(1, n + 1)]
        return [0.0] * n

    def realtime_ratio(self):
        """(t_k since the start, R_k) per step, and (R_max, R_final): R_k = (sum of the update times
        of calls 1..k) / (k dt), controllers.md §5. R_max and R_final are the run's metrics from
        summary.json (computed once, by harness::real_time_ratio); the curve between them is the
        same sum over this run's update_s column (tests/python/test_records.py checks they agree).
        For a failed run (no summary) both come from the curve."""
        t = self.time_since_start()
        k = np.arange(1, len(t) + 1)
        r = np.cumsum(self.ts["update_s"]) / (k * self.dt())
        m = (self.summary or {}).get("metrics") or {}
        if m.get("R_max") is not None and m.get("R_final") is not None:
            return t, r, (float(m["R_max"]), float(m["R_final"]))
        return t, r, (float(np.nanmax(r)) if len(r) else float("nan"), float(r[-1]) if len(r) else float("nan"))

    def gain_pct(self):
        m = (self.summary or {}).get("metrics")
        if m and m.get("gain_pct") is not None:
            return float(m["gain_pct"]), int(m.get("final_window_steps", 0) or 0)
        return None


def time_label(run):
    t0 = run.start_time()
    return "time since start of run [s]" + (f" (t$_0$ = {t0:g} s)" if t0 else "")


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


# ----------------------------------------------------------------------------------------------
# Drawing pieces


def rotor_segments(turbines, D, yaw_deg):
    """End points [m] of each rotor disk: centre ± D/2 (sin γ, cos γ) (see the module comment)."""
    segs = []
    for (x, y), g in zip(turbines, yaw_deg):
        r = math.radians(g)
        dx, dy = 0.5 * D * math.sin(r), 0.5 * D * math.cos(r)
        segs.append(((x - dx, x + dx), (y - dy, y + dy)))
    return segs


def draw_rotors(ax, geom, yaw_deg, color=ROTOR_COLOR, lw=2.5, numbers=False):
    D = geom["D"]
    lines = []
    for k, (xs, ys) in enumerate(rotor_segments(geom["turbines"], D, yaw_deg)):
        (line,) = ax.plot(np.array(xs) / D, np.array(ys) / D, color=color, lw=lw, solid_capstyle="round", zorder=5)
        lines.append(line)
        if numbers:
            x, y = geom["turbines"][k]
            ax.annotate(f"T{k + 1}", (x / D, y / D), xytext=(6, 0), textcoords="offset points", color=color,
                        fontsize=8, va="center", zorder=6)
    return lines


def field_panel(ax, field, geom, yaw_deg, vmin, vmax, component="u", cmap=FIELD_CMAP):
    """pcolormesh of u (or v) [m/s] in x/D, y/D with the rotor disks; returns the mesh (for a colour bar)."""
    D = geom["D"] if geom else 1.0
    ax.grid(False)
    mesh = ax.pcolormesh(field.x / D, field.y / D, getattr(field, component), shading="nearest", cmap=cmap,
                         vmin=vmin, vmax=vmax, rasterized=True)
    if geom:
        draw_rotors(ax, geom, yaw_deg)
    ax.set_aspect("equal")
    ax.set_xlim(field.x[0] / D, field.x[-1] / D)
    ax.set_ylim(field.y[0] / D, field.y[-1] / D)
    ax.set_xlabel("x / D [-]" if geom else "x [m]")
    ax.set_ylabel("y / D [-]" if geom else "y [m]")
    return mesh


def draw_wind(ax, wind):
    """An arrow at the inflow edge in the wind's direction, with its speed and direction."""
    u, v = wind
    if not (np.isfinite(u) and np.isfinite(v)) or math.hypot(u, v) == 0:
        return
    s = math.hypot(u, v)
    dx, dy = 0.1 * u / s, 0.1 * v / s  # in axes fractions (the axes keep the domain's aspect)
    ax.annotate("", xy=(0.03 + dx, 0.88 + dy), xytext=(0.03, 0.88), xycoords="axes fraction",
                arrowprops={"arrowstyle": "-|>", "lw": 1.6, "color": "w"}, zorder=7)
    ax.text(0.03, 0.83, f"wind {s:.3g} m/s, {math.degrees(math.atan2(v, u)):+.3g}°", transform=ax.transAxes,
            color="w", fontsize=8, va="top", zorder=7, bbox={"facecolor": "k", "alpha": 0.35, "lw": 0, "pad": 1.5})


def field_limits(fields):
    lo = min(np.nanmin(f.u) for f in fields)
    hi = max(np.nanmax(f.u) for f in fields)
    return min(0.0, lo), hi


def yaw_text(yaw_deg):
    return "yaw [deg]: " + ", ".join(f"{g:.1f}" for g in yaw_deg)


# ----------------------------------------------------------------------------------------------
# Single-run figures


def fig_layout(run, path, title=None):
    geom = run.geometry()
    if not geom:
        note(f"{run.folder}: no case in summary.json; no layout figure")
        return
    D = geom["D"]
    fig, ax = plt.subplots(figsize=(7, 7 * geom["ly"] / geom["lx"] + 0.8))
    ax.add_patch(plt.Rectangle((0, 0), geom["lx"] / D, geom["ly"] / D, fill=False, lw=1.2, ec="k"))
    draw_rotors(ax, geom, [0.0] * len(geom["turbines"]), color="k", lw=2.5, numbers=True)
    xs = [x / D for x, _ in geom["turbines"]]
    ys = [y / D for _, y in geom["turbines"]]
    ax.plot(xs, ys, "o", color="tab:red", ms=3, zorder=6)
    ax.annotate("", xy=(1.6, 0.5 * geom["ly"] / D), xytext=(0.3, 0.5 * geom["ly"] / D),
                arrowprops={"arrowstyle": "->", "lw": 1.5, "color": "tab:blue"})
    ax.text(0.3, 0.5 * geom["ly"] / D + 0.35, "wind", color="tab:blue", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-0.5, geom["lx"] / D + 0.5)
    ax.set_ylim(-0.5, geom["ly"] / D + 0.5)
    ax.set_xlabel("x / D [-]")
    ax.set_ylabel("y / D [-]")
    ax.set_title(title or f"Layout: {len(geom['turbines'])} turbines, D = {D:g} m, domain "
                          f"{geom['lx']:g} m × {geom['ly']:g} m")
    save(fig, path)


def inflow_of(run):
    """(speed [m/s], direction [deg]) per step from timeseries.csv's inflow columns, or None."""
    if run.ts is None or "inflow_u_ms" not in run.ts or "inflow_v_ms" not in run.ts:
        return None
    u, v = run.ts["inflow_u_ms"], run.ts["inflow_v_ms"]
    return np.hypot(u, v), np.degrees(np.arctan2(v, u))


def fig_power(run, path):
    """The farm power; with the greedy comparison (summary.json's metrics) the two means the gain in
    the title compares, P_final and P_greedy over the final window (shaded); with an inflow that
    changes, its speed and direction in a panel below (a constant one is named in the title)."""
    if run.ts is None or "P_total_W" not in run.ts:
        note(f"{run.folder}: no timeseries.csv; no power figure")
        return
    t = run.time_since_start()
    inflow = inflow_of(run)
    varying = inflow is not None and len(t) and (np.ptp(inflow[0]) > 0 or np.ptp(inflow[1]) > 0)
    if varying:
        fig, (ax, ai) = plt.subplots(2, 1, figsize=(7, 5.6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    else:
        fig, ax = plt.subplots(figsize=(7, 3.6))
    color = CONTROLLER_COLORS.get(run.controller, "k")
    ax.plot(t, run.ts["P_total_W"] / 1e6, color=color, lw=1.2, label=run.title)
    m = (run.summary or {}).get("metrics") or {}
    window = int(m.get("final_window_steps") or 0)
    if m.get("P_final_W") is not None and m.get("P_greedy_W") is not None and window > 0 and len(t):
        w = min(window, len(t))
        t0, t1 = float(t[-w]) - run.dt(), float(t[-1])
        ax.axvspan(t0, t1, color="0.92", zorder=0)
        ax.hlines(m["P_final_W"] / 1e6, t0, t1, color=color, lw=2.2, alpha=0.55,
                  label=rf"$\bar{{P}}_{{final}}$ = {m['P_final_W'] / 1e6:.4g} MW (mean of the last {w * run.dt():g} s)")
        ax.hlines(m["P_greedy_W"] / 1e6, t0, t1, color=CONTROLLER_COLORS["greedy"], lw=1.6, ls="--",
                  label=rf"$\bar{{P}}_{{greedy}}$ = {m['P_greedy_W'] / 1e6:.4g} MW (greedy from the same state, same window)")
    ax.set_ylabel("total farm power [MW]")
    ax.legend(loc="best", fontsize=8)
    title = f"Farm power, {run.title}" + gain_text(run)
    if inflow is not None and len(t) and not varying:
        title += f"\ninflow {inflow[0][0]:.3g} m/s at {inflow[1][0]:.3g}° (constant)"
    ax.set_title(title, fontsize=10)
    if varying:
        ai.plot(t, inflow[0], color="tab:blue", lw=1.2)
        ai.set_ylabel("inflow speed [m/s]", color="tab:blue")
        ad = ai.twinx()
        ad.plot(t, inflow[1], color="tab:red", lw=1.0, ls="--")
        ad.set_ylabel("direction [deg]", color="tab:red")
        ad.grid(False)
        ai.set_xlabel(time_label(run))
    else:
        ax.set_xlabel(time_label(run))
    save(fig, path)


def turbine_rows(run):
    """The row of each turbine (0 = the first the wind meets): turbines within half a rotor
    diameter of each other in x share a row. All 0 without the case's geometry."""
    g = run.geometry()
    n = run.n_turbines
    if not g or len(g["turbines"]) != n:
        return [0] * n
    xs = sorted({x for x, _ in g["turbines"]})
    starts = [xs[0]] if xs else []
    for x in xs[1:]:
        if x - starts[-1] > 0.5 * g["D"]:
            starts.append(x)
    return [max(i for i, s in enumerate(starts) if x >= s - 1e-9) for x, _ in g["turbines"]]


ROW_LINESTYLES = ["-", "--", ":", "-."]


def fig_inputs(run, path, title=None):
    n = run.n_turbines
    if run.ts is None or n == 0 or not all(f"CT_{t}" in run.ts and f"yaw_{t}_deg" in run.ts for t in range(1, n + 1)):
        note(f"{run.folder}: no C'_T/yaw columns in timeseries.csv; no input figure")
        return
    t = run.time_since_start()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    # A line style per row and, within a row, colours spread over one colour map: every turbine
    # has its own (colour, style) and neighbours in a row differ most (nine default colours cannot
    # be told apart where their lines overlap).
    rows = turbine_rows(run)
    place = [sum(1 for j in range(k) if rows[j] == rows[k]) for k in range(n)]  # position in its row
    per_row = max(place) + 1 if n else 1
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, per_row)) if per_row > 1 else ["tab:blue"]
    for k in range(1, n + 1):
        style = {"color": colors[place[k - 1]], "lw": 1.1, "ls": ROW_LINESTYLES[rows[k - 1] % len(ROW_LINESTYLES)]}
        label = f"T{k}" + (f" (row {rows[k - 1] + 1})" if max(rows) > 0 else "")
        a1.plot(t, run.ts[f"CT_{k}"], label=label, **style)
        a2.plot(t, run.ts[f"yaw_{k}_deg"], label=label, **style)
    b = run.bounds()
    if b:
        for ax, (lo, hi) in ((a1, b[:2]), (a2, b[2:])):
            for v in (lo, hi):
                ax.axhline(v, color="k", ls="--", lw=0.9)
            ax.text(0.005, hi, f" upper bound {hi:g}", transform=ax.get_yaxis_transform(), ha="left", va="bottom",
                    fontsize=8)
            ax.text(0.005, lo, f" lower bound {lo:g}", transform=ax.get_yaxis_transform(), ha="left", va="top",
                    fontsize=8)
            span = hi - lo
            ax.set_ylim(lo - 0.1 * span, hi + 0.1 * span)
    a1.set_ylabel("C'$_T$ [-]")
    a2.set_ylabel("yaw [deg]")
    a2.set_xlabel(time_label(run))
    a1.legend(loc="center left", bbox_to_anchor=(1.01, -0.1), frameon=False, fontsize=9, handlelength=1.5,
              ncol=1 if n <= 12 else 2)
    a1.set_title(title or f"Turbine inputs, {run.title}")
    save(fig, path)


def fig_realtime_ratio(runs, path, title="Real-time ratio R$_k$ = (cumulative update time) / t$_k$"):
    """R_k = (sum of the update times of calls 1..k) / t_k ([BENCH] §4.2, controllers.md §5) of every
    run with an update_s column, one line each, log-log, with R = 1."""
    fig, ax = plt.subplots(figsize=(7, 3.8))
    drawn = 0
    for run in runs:
        if run.ts is None or "update_s" not in run.ts:
            note(f"{run.folder}: no update_s column; not in the R_k figure")
            continue
        t, r, (r_max, r_final) = run.realtime_ratio()
        r = np.where(r > 0, r, np.nan)  # log axis
        ax.plot(t, r, lw=1.0, color=CONTROLLER_COLORS.get(run.controller),
                label=f"{run.title} (max {r_max:.2g}, final {r_final:.2g})" + (", failed" if run.failed else ""))
        drawn += 1
    if not drawn:
        plt.close(fig)
        note(f"no run with update_s; no {os.path.basename(path)}")
        return
    ax.axhline(1.0, color="k", ls="--", lw=1.0, label="R = 1 (real time)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, max(hi, 3.0))
    ax.set_xlabel("time since the controller started t$_k$ [s]")
    ax.set_ylabel("R$_k$ [-]")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    save(fig, path)


def fig_fields(panels, path, suptitle, ncols=None, winds=None):
    """panels: list of (title, Field, geometry, yaw_deg); one shared colour scale and colour bar.
    winds: the inflow (u, v) [m/s] of each panel, drawn as an arrow (None: no arrows). The title is
    centred over the panels (not over panels and colour bar)."""
    if not panels:
        return
    fields = [p[1] for p in panels]
    vmin, vmax = field_limits(fields)
    n = len(panels)
    ncols = ncols or (1 if n == 1 else 2)
    nrows = math.ceil(n / ncols)
    geom = panels[0][2]
    aspect = (geom["ly"] / geom["lx"]) if geom else (fields[0].y[-1] / max(fields[0].x[-1], 1e-9))
    w = 6.0 * ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(w + 1.0, nrows * (6.0 * aspect + 0.9) + 0.3), squeeze=False,
                             constrained_layout=True)
    mesh = None
    for k, (ax, (title, field, g, yaw)) in enumerate(zip(axes.flat, panels)):
        mesh = field_panel(ax, field, g, yaw, vmin, vmax)
        ax.set_title(title, fontsize=10)
        if winds and k < len(winds) and winds[k] is not None:
            draw_wind(ax, winds[k])
    for ax in list(axes.flat)[n:]:
        ax.remove()
    cb = fig.colorbar(mesh, ax=axes.ravel().tolist()[:n], shrink=0.8 if nrows > 1 else 1.0, aspect=30, pad=0.02)
    cb.set_label("u [m/s]")
    head = fig.suptitle(suptitle)
    # Centre the title over the panels: lay out once, keep those positions, move the title.
    fig.draw_without_rendering()
    fig.set_layout_engine("none")
    boxes = [ax.get_position() for ax in list(axes.flat)[:n]]
    head.set_x(0.5 * (min(b.x0 for b in boxes) + max(b.x1 for b in boxes)))
    save(fig, path)


def fig_flow_uv(run, path, title, rows=4, geom=None):
    """u and v side by side at `rows` snapshots spread over the run (first and last included), with
    the rotor disks at that snapshot's yaw; one colour scale per column (v symmetric about 0).
    geom: the case's geometry when the run has none of its own (a failed run writes no summary)."""
    idx = run.snapshot_index
    if idx is None or not len(idx["file"]):
        note(f"{run.folder}: no snapshots; no u/v picture (run with --snapshot-every N)")
        return
    geom = run.geometry() or geom
    n = sum(1 for k in idx if k.startswith("yaw_") and k.endswith("_deg"))
    if geom and len(geom["turbines"]) != n:
        note(f"{run.folder}: {n} turbines in the snapshots, {len(geom['turbines'])} in the case; rotors not drawn")
        geom = None
    files = list(idx["file"])
    picks = sorted(set(int(round(k)) for k in np.linspace(0, len(files) - 1, min(rows, len(files)))))
    fields = [Field(os.path.join(run.snapshot_dir, files[k])) for k in picks]
    ulo, uhi = field_limits(fields)
    vmax = max(float(np.nanmax(np.abs(f.v))) for f in fields) or 1.0
    aspect = (geom["ly"] / geom["lx"]) if geom else 0.5
    fig, axes = plt.subplots(len(picks), 2, figsize=(13.0, len(picks) * (6.0 * aspect + 0.8) + 0.6), squeeze=False,
                             constrained_layout=True)
    for row, (k, f) in enumerate(zip(picks, fields)):
        yaw = [float(idx[f"yaw_{t}_deg"][k]) for t in range(1, n + 1)] if n else []
        t_s = float(idx["t_s"][k])
        um = field_panel(axes[row][0], f, geom, yaw, ulo, uhi)
        axes[row][0].set_title(f"u, t = {t_s:g} s\n{yaw_text(yaw)}", fontsize=9)
        vm = field_panel(axes[row][1], f, geom, yaw, -vmax, vmax, component="v", cmap="RdBu_r")
        axes[row][1].set_title(f"v (lateral), t = {t_s:g} s", fontsize=9)
    fig.colorbar(um, ax=axes[:, 0].tolist(), shrink=0.8, aspect=30, pad=0.02).set_label("u [m/s]")
    fig.colorbar(vm, ax=axes[:, 1].tolist(), shrink=0.8, aspect=30, pad=0.02).set_label("v [m/s]")
    fig.suptitle(title + (" (failed run: up to the last snapshot before the failure)" if run.failed else ""))
    save(fig, path)


def field_title(what, run, t_s, yaw):
    return f"{what} (t = {t_s:g} s)\n{yaw_text(yaw)}"


def movie(run, path, title=None, max_frames=400):
    """MP4 of the u field from run's snapshots (ffmpeg via matplotlib's FFMpegWriter)."""
    idx = run.snapshot_index
    if idx is None or len(idx["file"]) == 0:
        note(f"{run.folder}: no snapshots/; no movie (run with --snapshot-every N)")
        return
    if not animation.FFMpegWriter.isAvailable():
        note("ffmpeg not found; no movie (Debian: apt-get install ffmpeg)")
        return
    geom = run.geometry()
    n = run.n_turbines
    files = list(idx["file"])
    picks = np.unique(np.linspace(0, len(files) - 1, min(len(files), max_frames)).round().astype(int))
    fields = [Field(os.path.join(run.snapshot_dir, files[k])) for k in picks]
    yaws = [[float(idx[f"yaw_{t}_deg"][k]) if f"yaw_{t}_deg" in idx else 0.0 for t in range(1, n + 1)] for k in picks]
    times = [float(idx["t_s"][k]) for k in picks]
    vmin, vmax = field_limits(fields)
    aspect = geom["ly"] / geom["lx"] if geom else float(fields[0].y[-1] / max(fields[0].x[-1], 1e-9))
    # Pixel sizes: the axes keep the domain's aspect; both sizes even (libx264 with yuv420p needs them).
    wpx, left, axw, top, bottom = 1200, 70, 960, 50, 60
    axh = int(round(axw * aspect))
    hpx = (axh + top + bottom + 1) // 2 * 2
    fig = plt.figure(figsize=(wpx / 100, hpx / 100), dpi=100)
    ax = fig.add_axes([left / wpx, bottom / hpx, axw / wpx, axh / hpx])
    cax = fig.add_axes([(left + axw + 25) / wpx, bottom / hpx, 20 / wpx, axh / hpx])
    cax.grid(False)
    mesh = field_panel(ax, fields[0], geom, yaws[0], vmin, vmax)
    cb = fig.colorbar(mesh, cax=cax)
    cb.set_label("u [m/s]")
    rotor_lines = [line for line in ax.lines] if geom else []
    head = ax.set_title("")
    fps = int(min(30, max(4, len(fields) / 15)))
    t0 = run.start_time()
    name = title or f"u field, {run.title}"
    writer = animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p", "-crf", "23"])
    folder = os.path.dirname(path) or "."
    tmp = os.path.join(folder, f".{os.path.basename(path)}.tmp.{os.getpid()}.mp4")
    try:
        with writer.saving(fig, tmp, dpi=100):
            for f, yaw, t in zip(fields, yaws, times):
                mesh.set_array(f.u.ravel())
                if geom:
                    for line, (xs, ys) in zip(rotor_lines, rotor_segments(geom["turbines"], geom["D"], yaw)):
                        line.set_data(np.array(xs) / geom["D"], np.array(ys) / geom["D"])
                head.set_text(f"{name}: t − t$_0$ = {t - t0:7.0f} s   (t$_0$ = {t0:g} s)")
                writer.grab_frame()
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)
    print(f"plots: wrote {path} ({len(fields)} frames, {fps} frames/s)")


def single_run(folder, out):
    run = Run(folder)
    if run.is_empty():
        note(f"{folder}: no summary.json, timeseries.csv or fields.csv: not a wflab run folder")
        return 2
    os.makedirs(out, exist_ok=True)
    jobs = [("layout", lambda: fig_layout(run, os.path.join(out, "layout.png"))),
            ("power", lambda: fig_power(run, os.path.join(out, "power.png"))),
            ("inputs", lambda: fig_inputs(run, os.path.join(out, "inputs.png"))),
            ("R_k", lambda: fig_realtime_ratio([run], os.path.join(out, "realtime_ratio.png"))),
            ("u fields", lambda: single_run_fields(run, out)),
            ("movie", lambda: movie(run, os.path.join(out, "u_field.mp4")))]
    return run_jobs(jobs)


def single_run_fields(run, out):
    geom = run.geometry()
    n = len(geom["turbines"]) if geom else 0
    panels, winds = [], []
    inflow = inflow_of(run)
    wind_at = (lambda k: (float(run.ts["inflow_u_ms"][k]), float(run.ts["inflow_v_ms"][k]))) if inflow is not None \
        and len(run.ts["inflow_u_ms"]) else (lambda k: None)
    idx = run.snapshot_index
    if idx is not None and len(idx["file"]) and float(idx["step"][0]) == 0:
        yaw0 = [float(idx[f"yaw_{t}_deg"][0]) for t in range(1, n + 1)] if n else []
        panels.append((field_title("start of run", run, float(idx["t_s"][0]), yaw0),
                       Field(os.path.join(run.snapshot_dir, idx["file"][0])), geom, yaw0))
        winds.append(wind_at(0))
    if run.fields_path:
        t_end = (run.summary or {}).get("run", {}).get("end_time_s")
        yaw = run.final_yaw_deg(n)
        panels.append((field_title("end of run", run, float(t_end) if t_end is not None else float("nan"), yaw),
                       Field(run.fields_path), geom, yaw))
        winds.append(wind_at(-1))
    else:
        note(f"{run.folder}: no fields.csv; no final u field")
    if not panels:
        return
    wide = geom is None or geom["ly"] / geom["lx"] < 0.7  # wide domains stacked, others side by side
    fig_fields(panels, os.path.join(out, "u_field.png"), f"Streamwise velocity u, {run.title}",
               ncols=1 if wide else 2, winds=winds)


def run_jobs(jobs):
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
# Benchmark (paper) figures

PAPER_CONTROLLERS = ["sfo", "ampc_rti", "esc"]
# The sensitivity runs of one controller in a Fig. 2 panel (e.g. sfo_step_yaw_3, sfo_wfsim_linear):
# each its own colour and line style, none the controller's own colour or greedy's grey dashes.
SENSITIVITY_STYLES = [("tab:orange", ":"), ("tab:purple", "-."), ("tab:olive", (0, (5, 1, 1, 1, 1, 1))),
                      ("tab:brown", (0, (1, 1)))]


def load_bench(folder):
    runs = {}
    for name in sorted(os.listdir(folder)):
        sub = os.path.join(folder, name)
        if os.path.isdir(sub) and not name.startswith(".") and name != "figures" \
                and not os.path.isfile(os.path.join(sub, "optimum.json")):  # the bench's `wflab optimize` folders
            run = Run(sub, name)
            if not run.is_empty():
                runs[name] = run
    return runs


def baseline_cut(greedy, run):
    """The greedy power [MW] over the first len(run) steps (or all of greedy's if it is shorter)."""
    if greedy is None or greedy.ts is None:
        return None
    k = min(len(greedy.ts["P_total_W"]), len(run.ts["P_total_W"]))
    if k < len(run.ts["P_total_W"]):
        note(f"greedy baseline ({len(greedy.ts['P_total_W'])} steps) is shorter than {run.label} "
             f"({len(run.ts['P_total_W'])} steps); drawn over its length")
    return greedy.time_since_start()[:k], greedy.ts["P_total_W"][:k] / 1e6


def gain_text(run):
    """': final gain over greedy +x.xx % (mean of the last W s of T s)', or '' without metrics."""
    g = run.gain_pct()
    if not g:
        return ""
    total = len(run.ts["t_s"]) * run.dt() if run.ts is not None else float("nan")
    window = min(g[1] * run.dt(), total) if g[1] else None
    return f": final gain over greedy {g[0]:+.2f} %" + (f" (mean of the last {window:g} s of {total:g} s)" if window else "")


def fig_bench_power(runs, path):
    present = [c for c in PAPER_CONTROLLERS if c in runs and runs[c].ts is not None]
    for c in PAPER_CONTROLLERS:
        if c not in present:
            note(f"no {c} run (or no timeseries.csv); its panel in {os.path.basename(path)} is left out")
    if not present:
        return
    greedy = runs.get("greedy")
    if greedy is None or greedy.ts is None:
        note("no greedy run; Fig. 2 without the baseline curve")
        greedy = None
    fig, axes = plt.subplots(len(present), 1, figsize=(7.5, 2.9 * len(present)), squeeze=False)
    for ax, c in zip(axes[:, 0], present):
        run = runs[c]
        ax.plot(run.time_since_start(), run.ts["P_total_W"] / 1e6, color=CONTROLLER_COLORS[c], lw=1.1,
                label=run.title)
        variants = [(label, other) for label, other in runs.items()  # sensitivity runs, e.g. sfo_step_yaw_3
                    if label.startswith(c + "_") and other.ts is not None and other.controller == c]
        for k, (label, other) in enumerate(variants):
            g = other.gain_pct()
            color, ls = SENSITIVITY_STYLES[k % len(SENSITIVITY_STYLES)]
            ax.plot(other.time_since_start(), other.ts["P_total_W"] / 1e6, color=color, lw=1.0, ls=ls,
                    label=other.title + (f", gain {g[0]:+.2f} %" if g else ""))
        base = baseline_cut(greedy, run)
        if base is not None:
            ax.plot(base[0], base[1], color=CONTROLLER_COLORS["greedy"], lw=1.0, ls="--", label="greedy")
        title = CONTROLLER_TITLES[c] + gain_text(run)
        if run.failed and len(run.ts["t_s"]):
            t_fail = float(run.time_since_start()[-1]) + run.dt()
            ax.axvline(t_fail, color="k", lw=0.8, ls="-.", label="numerical failure")
            title += f": numerical failure at {t_fail:g} s (steps before it shown)"
            # The runaway's last steps (|U|³ of a diverging flow counts as power) would flatten the
            # rest: scale to the first 95 % of the steps and say where the curve leaves the axes.
            p = run.ts["P_total_W"] / 1e6
            head = p[: max(1, int(0.95 * len(p)))]
            top = 1.15 * float(np.nanmax(head))
            if float(np.nanmax(p)) > top:
                ax.set_ylim(top=top)
                ax.annotate(f"{float(np.nanmax(p)):.0f} MW at the failure (off the axes)", (t_fail, top),
                            xytext=(-6, -12), textcoords="offset points", ha="right", fontsize=8)
        ax.set_title(title)
        ax.set_ylabel("farm power [MW]")
        ax.set_xlabel("time since the controller started [s]")
        ax.legend(loc="upper left", fontsize=8)
    fig.suptitle("Fig. 2: total farm power, each controller against greedy from the same state", y=1.0)
    fig.tight_layout()
    save(fig, path)


def bench_fields(runs, path):
    panels = []
    spin = runs.get("spinup")
    ref = next((r for r in runs.values() if r.geometry()), None)
    geom = ref.geometry() if ref else None
    n = len(geom["turbines"]) if geom else 0
    if spin and spin.fields_path:
        t = (spin.summary or {}).get("run", {}).get("end_time_s", float("nan"))
        yaw = spin.final_yaw_deg(n)
        panels.append((f"greedy state after the spin-up (t = {t:g} s)\n{yaw_text(yaw)}", Field(spin.fields_path), geom,
                       yaw))
    else:
        note("no spinup/fields.csv; no greedy-state picture")
    for c in PAPER_CONTROLLERS:
        run = runs.get(c)
        if run is None or not run.fields_path:
            note(f"no {c}/fields.csv; no picture at the end of {c}")
            continue
        t = (run.summary or {}).get("run", {}).get("end_time_s", float("nan"))
        yaw = run.final_yaw_deg(n)
        panels.append((f"end of {run.title} (t = {t:g} s)\n{yaw_text(yaw)}", Field(run.fields_path), geom, yaw))
    if panels:
        fig_fields(panels, path, "Streamwise velocity u (rotor disks drawn at their yaw angle)")


def bench(folder, out):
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
        fig_layout(ref, os.path.join(out, "fig1_layout.png"), title="Fig. 1: layout (turbine positions / D)")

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
        fig_realtime_ratio(present, os.path.join(out, "fig4_realtime_ratio.png"),
                           title="Fig. 4: real-time ratio R$_k$ = (cumulative update time) / t$_k$")

    def ampc_flow():
        ampc = runs.get("ampc_rti")
        if ampc is None:
            note("no ampc_rti run; no AMPC-RTI flow picture")
            return
        fig_flow_uv(ampc, os.path.join(out, "fig6_ampc_flow.png"), "AMPC-RTI: streamwise u and lateral v",
                    geom=ref.geometry())

    def sfo_movie():
        if sfo is None:
            note("no sfo run; no movie")
            return
        movie(sfo, os.path.join(out, "sfo_u_field.mp4"), title="u field during SFO")

    return run_jobs([("Fig. 1", layout), ("Fig. 2", lambda: fig_bench_power(runs, os.path.join(out, "fig2_power.png"))),
                     ("Fig. 3", inputs), ("Fig. 4", ratio),
                     ("u fields", lambda: bench_fields(runs, os.path.join(out, "fig5_u_fields.png"))),
                     ("AMPC-RTI flow", ampc_flow), ("movie", sfo_movie),
                     ("loads", lambda: loads_plots.fig_gain_vs_loads(runs, os.path.join(out, "fig7_gain_vs_loads.png"),
                                                                     plt, CONTROLLER_COLORS, save, note)),
                     ("tracking", lambda: tracking_plots.fig_tracking(folder, runs, os.path.join(out, "fig8_tracking.png"),
                                                                      plt, CONTROLLER_COLORS, save, note))])


def fig_ampc_study(folder, path):
    """The AMPC study (`wflab bench --only ampc_study`): the farm power of every study run, SFO's
    and the greedy level in one panel; a diverged run drawn up to its failure, marked."""
    res = read_json(os.path.join(folder, "results.json"), "bench-results")
    if res is None:
        note(f"{folder}/results.json missing or not a bench's results; no AMPC study figure")
        return 2
    study = [r for r in res.get("runs", []) if "study" in r]
    if not study:
        note(f"{folder}: no AMPC study runs in results.json; no figure")
        return 2
    p_greedy = float((res.get("spinup") or {}).get("P_total_W") or float("nan")) / 1e6
    fig, axes = plt.subplots(2, 1, figsize=(10, 9), gridspec_kw={"height_ratios": [3, 2]})
    ampc = [r for r in study if r.get("controller") == "ampc_rti"]
    cmap = plt.get_cmap("tab10")
    tops = []
    for i, r in enumerate(study):
        run = Run(os.path.join(folder, r.get("dir", r["label"])), r["label"])
        if run.ts is None:
            note(f"{r['label']}: no timeseries; left out")
            continue
        t, pw = run.time_since_start(), run.ts["P_total_W"] / 1e6
        is_sfo = r.get("controller") == "sfo"
        color = CONTROLLER_COLORS["sfo"] if is_sfo else cmap((ampc.index(r) + 1) % 10)
        g = r.get("gain_pct")
        label = r["label"].replace("ampc_study_", "") + (f" ({g:+.1f} % last 100 s)" if g is not None else "")
        failed = r.get("status") != "ok"
        if failed:
            at = r.get("failed_at_s")
            label += f", diverged at {at:g} s" if at is not None else ", failed (its output could not be read)"
            tops.append(float(np.nanmax(pw[: max(1, int(0.95 * len(pw)))])))
        else:
            tops.append(float(np.nanmax(pw)))
        for ax in axes:
            ax.plot(t, pw, color=color, lw=2.0 if is_sfo else 1.0, label=label, ls="-" if is_sfo or i % 2 == 0 else "--")
    for ax in axes:
        if np.isfinite(p_greedy):
            ax.axhline(p_greedy, color=CONTROLLER_COLORS["greedy"], lw=1.0, ls=":", label=f"greedy ({p_greedy:.2f} MW)")
        ax.set_xlabel("time since the controller started [s]")
        ax.set_ylabel("farm power [MW]")
        ax.grid(alpha=0.3)
    if tops:
        axes[0].set_ylim(0.9 * p_greedy if np.isfinite(p_greedy) else None, 1.1 * max(tops))
    axes[0].set_title("AMPC study (controllers.md §2.3a): every candidate from the greedy state, N$_p$ = N$_c$ = 200, "
                      "N$_r$ = 1\n(diverged runs drawn up to their failure; the runaway leaves the axes)")
    axes[0].legend(loc="upper left", fontsize=7.5, ncol=2)
    axes[1].set_xlim(0, 100)
    axes[1].set_ylim(0.9 * p_greedy if np.isfinite(p_greedy) else None, 1.35 * p_greedy if np.isfinite(p_greedy) else None)
    axes[1].set_title("the first 100 s")
    fig.tight_layout()
    save(fig, path)
    return 0


def fig_optimum(folder, path):
    """The steady u field at the optimum of `wflab optimize` (OUT/fields.csv, rotors at the best
    yaw) above the farm power each start reached."""
    doc = read_json(os.path.join(folder, "optimum.json"))
    fields = os.path.join(folder, "fields.csv")
    if doc is None or not os.path.isfile(fields):
        note(f"{folder}: no optimum.json and fields.csv: not a `wflab optimize` folder")
        return 2
    geom = None
    case = doc.get("case")
    if case:
        try:
            geom = {"lx": float(case["domain"]["length_x_m"]), "ly": float(case["domain"]["length_y_m"]),
                    "D": float(case["turbine"]["diameter_m"]),
                    "turbines": [(float(t["x_m"]), float(t["y_m"])) for t in case["farm"]["turbines"]]}
        except (KeyError, TypeError, ValueError):
            geom = None
    best = doc["best"]
    field = Field(fields)
    aspect = geom["ly"] / geom["lx"] if geom else 0.5
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.5, 6.0 * aspect + 3.2), constrained_layout=True,
                                 gridspec_kw={"height_ratios": [6.0 * aspect, 2.2]})
    vmin, vmax = field_limits([field])
    mesh = field_panel(ax, field, geom, best["yaw_deg"], vmin, vmax)
    fig.colorbar(mesh, ax=ax, aspect=30, pad=0.02).set_label("u [m/s]")
    ax.set_title(f"Steady optimum ({doc.get('objective')}): P = {best['farm_power_w'] / 1e6:.4f} MW, "
                 f"{best['gain_over_greedy_pct']:+.2f} % over greedy\n" + yaw_text(best["yaw_deg"]) + "\nC'$_T$: "
                 + ", ".join(f"{c:.2f}" for c in best["ct"]), fontsize=9)
    starts = [s for s in doc.get("starts", [])]
    names = [s["name"] for s in starts]
    power = [s["farm_power_w"] / 1e6 if s.get("ok") else 0.0 for s in starts]
    colors = ["tab:green" if s["name"] == best["start"] else ("tab:blue" if s.get("ok") else "tab:red") for s in starts]
    bx.bar(range(len(starts)), power, color=colors)
    bx.axhline(doc["greedy"]["farm_power_w"] / 1e6, color="k", lw=1, ls="--", label="greedy")
    bx.set_xticks(range(len(starts)), names, rotation=30, ha="right", fontsize=8)
    bx.set_ylabel("steady P [MW]")
    lo = min([p for p in power if p > 0] + [doc["greedy"]["farm_power_w"] / 1e6])
    bx.set_ylim(0.95 * lo, 1.01 * max(power + [lo]))
    bx.legend(fontsize=8, loc="lower right")
    bx.set_title("farm power at the end of each start (green: best, red: failed)", fontsize=9)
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
