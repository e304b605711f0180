"""The estimation figures of a run whose controller saw an estimate (issue 23; docs/estimation.md).

estimation.png: the estimate's RMSE of u and v over the domain against the plant, the estimated
inflow speed and direction against the plant's, and the rotor velocity of the first, a middle and
the last turbine, estimated against true; the intervals with an active fault are shaded.

estimation_fields.png: the plant's u field, the estimate's and their difference at up to three
snapshot times (first, middle, last), from OUT/snapshots/ and OUT/estimate_snapshots/ (the run
needs --snapshot-every N). The estimate lives on the controller's grid; when that differs from
the plant's (model mismatch), the plant's field is interpolated bilinearly onto it, as the RMSE is.

Needs only numpy and matplotlib; the drawing pieces (plt, save, note, Field, read_csv) come from
plots.py, which calls these.
"""

import math
import os

import numpy as np


def has_estimate(run):
    return run.ts is not None and "est_rmse_u_ms" in run.ts


def _fault_spans(run, t):
    """[(t_start, t_end)] of the steps with faults_active > 0."""
    if "faults_active" not in run.ts:
        return []
    on = np.asarray(run.ts["faults_active"]) > 0
    spans, start = [], None
    dt = run.dt()
    for k, a in enumerate(on):
        if a and start is None:
            start = t[k] - dt
        if not a and start is not None:
            spans.append((start, t[k] - dt))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def fig_estimation(run, path, plt, save, note):
    ts = run.ts
    t = run.time_since_start()
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 9.0), sharex=True)
    spans = _fault_spans(run, t)
    name = ((run.summary or {}).get("estimation") or {}).get("name", "estimate")

    ax = axes[0]
    ax.semilogy(t, ts["est_rmse_u_ms"], color="tab:blue", label="RMSE of u")
    ax.semilogy(t, ts["est_rmse_v_ms"], color="tab:orange", label="RMSE of v")
    spread = ts.get("est_spread_u_ms")
    if spread is not None and np.any(np.asarray(spread) > 0):  # an ensemble: what it believes its error is
        ax.semilogy(t, spread, color="tab:blue", ls="--", lw=1.0, label="ensemble spread of u")
    ax.set_ylabel("RMSE over the domain [m/s]")
    ax.set_title(f"{run.title}: {name} against the plant")

    ax = axes[1]
    speed_est = np.hypot(ts["est_inflow_u_ms"], ts["est_inflow_v_ms"])
    speed = np.hypot(ts["inflow_u_ms"], ts["inflow_v_ms"]) if "inflow_u_ms" in ts else None
    ax.plot(t, speed_est, color="tab:blue", label="estimated speed")
    if speed is not None:
        ax.plot(t, speed, color="k", ls="--", lw=1.0, label="plant's speed")
    ax.set_ylabel("inflow speed [m/s]")
    ax2 = ax.twinx()
    ax2.grid(False)
    ax2.plot(t, np.degrees(np.arctan2(ts["est_inflow_v_ms"], ts["est_inflow_u_ms"])), color="tab:green", lw=1.0,
             label="estimated direction")
    if speed is not None:
        ax2.plot(t, np.degrees(np.arctan2(ts["inflow_v_ms"], ts["inflow_u_ms"])), color="tab:green", ls=":", lw=1.0,
                 label="plant's direction")
    ax2.set_ylabel("inflow direction [deg]")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="best", fontsize=8)

    ax = axes[2]
    n = sum(1 for c in ts if c.startswith("est_U_"))
    picks = sorted({1, max(1, (n + 1) // 2), n}) if n else []
    colors = ["tab:blue", "tab:red", "tab:purple"]
    for c, i in zip(colors, picks):
        if f"U_{i}_ms" in ts:
            ax.plot(t, ts[f"U_{i}_ms"], color=c, lw=1.0, label=f"T{i} true")
        ax.plot(t, ts[f"est_U_{i}_ms"], color=c, lw=1.0, ls="--", label=f"T{i} estimated")
    ax.set_ylabel("rotor velocity U [m/s]")
    ax.set_xlabel("time since start of run [s]")
    ax.legend(loc="best", fontsize=8, ncol=2)
    for a in axes:
        for s0, s1 in spans:
            a.axvspan(s0, s1, color="0.85", zorder=0)
    if spans:
        axes[0].axvspan(np.nan, np.nan, color="0.85", label="a fault active")
    axes[0].legend(loc="best", fontsize=8)
    fig.tight_layout()
    save(fig, path)


def _bilinear(field, x, y, xq, yq):
    """field [ny, nx] on the grid (x, y), at the points xq [m], yq [n] (a grid): [n, m]."""
    rows = np.array([np.interp(xq, x, field[j]) for j in range(field.shape[0])])  # [ny, m]
    return np.array([np.interp(yq, y, rows[:, i]) for i in range(rows.shape[1])]).T


def fig_estimation_fields(run, path, plt, save, note, Field, read_csv):
    est_dir = os.path.join(run.folder, "estimate_snapshots")
    est_idx = read_csv(os.path.join(est_dir, "index.csv"))
    idx = run.snapshot_index
    if est_idx is None or idx is None or not len(est_idx["step"]):
        note(f"{run.folder}: no estimate_snapshots/; no estimation fields figure (run with --snapshot-every N)")
        return
    plant_files = {int(s): f for s, f in zip(idx["step"], idx["file"])}
    common = [k for k, s in enumerate(est_idx["step"]) if int(s) in plant_files]
    if not common:
        note(f"{run.folder}: the snapshots and estimate_snapshots share no step; no estimation fields figure")
        return
    picks = sorted({common[0], common[len(common) // 2], common[-1]})
    rows = []
    for k in picks:
        step = int(est_idx["step"][k])
        est = Field(os.path.join(est_dir, est_idx["file"][k]))
        true = Field(os.path.join(run.snapshot_dir, plant_files[step]))
        if true.u.shape != est.u.shape or not np.allclose(true.x, est.x) or not np.allclose(true.y, est.y):
            true_u = _bilinear(true.u, true.x, true.y, est.x, est.y)
        else:
            true_u = true.u
        rows.append((float(est_idx["t_s"][k]) - run.start_time(), est, true_u))
    vmin = min(float(np.nanmin(r[2])) for r in rows)
    vmax = max(float(np.nanmax(r[2])) for r in rows)
    emax = max(float(np.nanmax(np.abs(r[1].u - r[2]))) for r in rows) or 1.0
    lx, ly = rows[0][1].x[-1], rows[0][1].y[-1]
    aspect = ly / max(lx, 1e-9)
    fig, axes = plt.subplots(len(rows), 3, figsize=(14.0, len(rows) * (4.3 * aspect + 0.8) + 0.5), squeeze=False,
                             constrained_layout=True)
    for r, (t, est, true_u) in enumerate(rows):
        err = est.u - true_u
        rmse = math.sqrt(float(np.nanmean(err ** 2)))
        meshes = []
        for c, (data, title, cmap, lo, hi) in enumerate([
                (true_u, f"plant u, t = {t:g} s", "viridis", vmin, vmax),
                (est.u, "estimated u", "viridis", vmin, vmax),
                (err, f"estimate − plant (RMS {rmse:.3g} m/s)", "RdBu_r", -emax, emax)]):
            ax = axes[r][c]
            meshes.append(ax.pcolormesh(est.x, est.y, data, cmap=cmap, vmin=lo, vmax=hi, shading="nearest"))
            ax.set_aspect("equal")
            ax.set_title(title, fontsize=9)
            ax.grid(False)
            if r == len(rows) - 1:
                ax.set_xlabel("x [m]")
            if c == 0:
                ax.set_ylabel("y [m]")
        fig.colorbar(meshes[1], ax=list(axes[r][:2]), shrink=0.9, label="u [m/s]")
        fig.colorbar(meshes[2], ax=axes[r][2], shrink=0.9, label="Δu [m/s]")
    fig.suptitle(f"{run.title}: the plant's u, the estimate and its error (on the estimate's grid)")
    save(fig, path)
