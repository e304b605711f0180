"""The figures of one `wflab run` folder (a `Run`): layout, farm power, turbine inputs, the
real-time ratio R_k, u fields at the start and end, u and v at snapshots, and the movie. Each
drawing function returns its figure (None when the run lacks what it needs: said on stderr) and
plots.py writes it; the movie, an MP4 written frame by frame, writes its own file atomically.
Needs numpy and matplotlib (ffmpeg for the movie)."""

import math
import os

import numpy as np
import matplotlib.pyplot as plt
from matplotlib import animation

if __package__:  # imported as wflab.plot_run: the package's modules
    from .plot_common import (CONTROLLER_COLORS, draw_rotors, draw_wind, field_limits, field_panel,  # noqa: E402
                              gain_text, note, rotor_segments, time_label, yaw_text)
    from .plot_data import Field  # noqa: E402
else:  # beside plots.py run as a script (which put this folder on sys.path)
    from plot_common import (CONTROLLER_COLORS, draw_rotors, draw_wind, field_limits, field_panel,  # noqa: E402
                             gain_text, note, rotor_segments, time_label, yaw_text)
    from plot_data import Field  # noqa: E402


def layout(run, title=None):
    """The domain, the turbines (numbered) and the wind direction, in x/D and y/D."""
    geom = run.geometry()
    if not geom:
        note(f"{run.folder}: no case in summary.json; no layout figure")
        return None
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
    return fig


def inflow_of(run):
    """(speed [m/s], direction [deg]) per step from timeseries.csv's inflow columns, or None."""
    if run.ts is None or "inflow_u_ms" not in run.ts or "inflow_v_ms" not in run.ts:
        return None
    u, v = run.ts["inflow_u_ms"], run.ts["inflow_v_ms"]
    return np.hypot(u, v), np.degrees(np.arctan2(v, u))


def power(run):
    """The farm power; with the greedy comparison (summary.json's metrics) the two means the gain in
    the title compares, P_final and P_greedy over the final window (shaded); with an inflow that
    changes, its speed and direction in a panel below (a constant one is named in the title)."""
    if run.ts is None or "P_total_W" not in run.ts:
        note(f"{run.folder}: no timeseries.csv; no power figure")
        return None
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
    return fig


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


def inputs(run, title=None):
    """C'_T and yaw of every turbine over the run, with the controller's bounds."""
    n = run.n_turbines
    if run.ts is None or n == 0 or not all(f"CT_{t}" in run.ts and f"yaw_{t}_deg" in run.ts for t in range(1, n + 1)):
        note(f"{run.folder}: no C'_T/yaw columns in timeseries.csv; no input figure")
        return None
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
    return fig


def realtime_ratio(runs, name, title="Real-time ratio R$_k$ = (cumulative update time) / t$_k$"):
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
        note(f"no run with update_s; no {name}")
        return None
    ax.axhline(1.0, color="k", ls="--", lw=1.0, label="R = 1 (real time)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, max(hi, 3.0))
    ax.set_xlabel("time since the controller started t$_k$ [s]")
    ax.set_ylabel("R$_k$ [-]")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    return fig


def field_panels(panels, suptitle, ncols=None, winds=None):
    """panels: list of (title, Field, geometry, yaw_deg); one shared colour scale and colour bar.
    winds: the inflow (u, v) [m/s] of each panel, drawn as an arrow (None: no arrows). The title is
    centred over the panels (not over panels and colour bar)."""
    if not panels:
        return None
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
    return fig


def flow_uv(run, title, rows=4, geom=None):
    """u and v side by side at `rows` snapshots spread over the run (first and last included), with
    the rotor disks at that snapshot's yaw; one colour scale per column (v symmetric about 0).
    geom: the case's geometry when the run has none of its own (a failed run writes no summary)."""
    idx = run.snapshot_index
    if idx is None or not len(idx["file"]):
        note(f"{run.folder}: no snapshots; no u/v picture (run with --snapshot-every N)")
        return None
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
    return fig


def field_title(what, run, t_s, yaw):
    return f"{what} (t = {t_s:g} s)\n{yaw_text(yaw)}"


def start_and_end_fields(run):
    """u at the start (the step-0 snapshot) and at the end (fields.csv), with the wind drawn."""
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
        return None
    wide = geom is None or geom["ly"] / geom["lx"] < 0.7  # wide domains stacked, others side by side
    return field_panels(panels, f"Streamwise velocity u, {run.title}", ncols=1 if wide else 2, winds=winds)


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
