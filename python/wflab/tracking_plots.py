"""The moving-optimum figure of a `wflab bench --scenario` folder (issue 25 item 4): the quasi-static
optimum of OUT/moving_optimum.json (the steady optimum of the farm power and of SFO's cost J at
waypoints of the wind, linear in time between them; docs/farms-and-wind.md) beside SFO's inputs,
and every controller's farm power against the optimum's steady power. Needs only matplotlib and
numpy.

The optimum's power is the steady power of its inputs at each moment's wind: a bound, not a
reachable trajectory (the flow needs minutes to follow the inputs; the optimum follows the wind at
once), so the figure says so in its title.
"""

import json
import os

import numpy as np

ORDER = ["greedy", "sfo", "esc", "ampc_rti"]
OPTIMUM_STYLES = {"sfo_cost": ("k", "--", "J optimum"), "power": ("tab:orange", ":", "power optimum")}


def read_optimum(folder):
    """OUT/moving_optimum.json as a dict, or None if the folder has none."""
    path = os.path.join(folder, "moving_optimum.json")
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def waypoint_series(opt, objective):
    """(t [s], farm power [W], C'_T [waypoints x N], yaw [deg, waypoints x N]) of one objective."""
    w = opt[objective]["waypoints"]
    t = np.array([p["t_s"] for p in w], dtype=float)
    power = np.array([p["farm_power_w"] for p in w], dtype=float)
    ct = np.array([p["ct"] for p in w], dtype=float)
    yaw = np.array([p["yaw_deg"] for p in w], dtype=float)
    return t, power, ct, yaw


def fig_tracking(folder, runs, path, plt, colors, save, note):
    """Farm power of every run and of both optima over the scenario; then, one row per turbine,
    SFO's C'_T and yaw with both optima's (linear between the waypoints, which are marked)."""
    opt = read_optimum(folder)
    if opt is None:
        note("no moving_optimum.json (not a `wflab bench --scenario` folder, or --no-optimum); no tracking figure")
        return
    present = [c for c in ORDER if c in runs and runs[c].ts is not None]
    sfo = runs.get("sfo")
    n = len(opt["sfo_cost"]["waypoints"][0]["ct"])
    fig = plt.figure(figsize=(10, 2.6 + 1.25 * n))
    gs = fig.add_gridspec(n + 1, 2, height_ratios=[2.2] + [1] * n, hspace=0.35)
    ax_p = fig.add_subplot(gs[0, :])
    for c in present:
        r = runs[c]
        ax_p.plot(r.time_since_start(), r.ts["P_total_W"] / 1e6, color=colors.get(c, "k"), lw=1.0, label=c)
    series = {}
    for objective, (color, ls, label) in OPTIMUM_STYLES.items():
        if objective not in opt:
            continue
        series[objective] = waypoint_series(opt, objective)
        t, p, _, _ = series[objective]
        ax_p.plot(t, p / 1e6, color=color, ls=ls, lw=1.3, marker=".", ms=3,
                  label=f"{label} (steady power, {opt[objective]['energy_MWh']:.3f} MWh)")
    ax_p.set_ylabel("farm power [MW]")
    ax_p.legend(loc="best", fontsize=7, ncol=2)
    ax_p.set_title(f"Scenario {opt.get('scenario', '')}: the quasi-static optimum (a bound, not a reachable "
                   "trajectory) and the controllers", fontsize=10)
    if sfo is None or sfo.ts is None:
        note("no sfo run; the tracking figure shows the optima's inputs alone")
    for i in range(n):
        for col, (key, name) in enumerate(((f"CT_{i + 1}", "C'$_T$"), (f"yaw_{i + 1}_deg", "yaw [deg]"))):
            ax = fig.add_subplot(gs[i + 1, col], sharex=ax_p)
            if sfo is not None and sfo.ts is not None and key in sfo.ts:
                ax.plot(sfo.time_since_start(), sfo.ts[key], color=colors.get("sfo", "tab:blue"), lw=1.0,
                        label="SFO" if i == 0 else None)
            for objective, (color, ls, label) in OPTIMUM_STYLES.items():
                if objective not in series:
                    continue
                t, _, ct, yaw = series[objective]
                ax.plot(t, (ct if col == 0 else yaw)[:, i], color=color, ls=ls, lw=1.1,
                        label=label if i == 0 else None)
            ax.set_ylabel(f"T{i + 1} {name}", fontsize=7)
            ax.tick_params(labelsize=7)
            if i == 0:
                ax.legend(loc="best", fontsize=6)
            if i < n - 1:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel("time since the scenario started [s]", fontsize=8)
    save(fig, path)
