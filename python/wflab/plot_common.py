"""What every figure of plots.py shares: the controllers' colours and names, the messages on
stderr, and the drawing pieces of a flow picture (field panels, rotor disks, the wind arrow).
Needs only numpy and matplotlib; the caller (plots.py) chooses the backend before importing it.

Conventions (spec/wfsim-model.md §4.2, §7.3): the wind blows towards +x; a positive yaw γ pushes
the wake towards +y; the rotor axis is along the force on the flow, (−cos γ, sin γ), and the disk,
perpendicular to it, is drawn from (x, y) − D/2 (sin γ, cos γ) to (x, y) + D/2 (sin γ, cos γ).
The model itself does not rotate the disk on the grid (spec §1.5); the drawing shows the rotor's
orientation, not the cells the force acts on.
"""

import math
import sys

import numpy as np
import matplotlib.pyplot as plt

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
# Labels


def time_label(run):
    t0 = run.start_time()
    return "time since start of run [s]" + (f" (t$_0$ = {t0:g} s)" if t0 else "")


def gain_text(run):
    """': final gain over greedy +x.xx % (mean of the last W s of T s)', or '' without metrics."""
    g = run.gain_pct()
    if not g:
        return ""
    total = len(run.ts["t_s"]) * run.dt() if run.ts is not None else float("nan")
    window = min(g[1] * run.dt(), total) if g[1] else None
    return f": final gain over greedy {g[0]:+.2f} %" + (f" (mean of the last {window:g} s of {total:g} s)" if window else "")


def yaw_text(yaw_deg):
    return "yaw [deg]: " + ", ".join(f"{g:.1f}" for g in yaw_deg)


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
