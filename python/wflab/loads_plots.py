"""The loads figure of a bench folder (issue 25): each controller's power gain over greedy against
its farm DEL of the tower-base moment proxy and against its yaw travel, from the runs'
summary.json ("loads", "metrics"; docs/outputs.md). Needs only matplotlib. The greedy baseline's
DEL is drawn as a vertical line: about 0 in a steady flow, so no ratio is taken.

Gain: metrics.gain_pct (final window against the run's greedy baseline) when the run has it, else
(a `wflab bench --scenario` folder, where greedy is a run of its own) the energy of the run against
the greedy run's. The greedy DEL likewise: metrics.greedy_del_moment_Nm, else the greedy run's
loads.farm.del_moment_Nm.
"""

import math


def _farm(run):
    return ((run.summary or {}).get("loads") or {}).get("farm")


def _energy(run):
    if run.ts is None or "P_total_W" not in run.ts:
        return float("nan")
    return float(sum(run.ts["P_total_W"]))


def points(runs):
    """[(label, controller, gain [%], farm DEL of M [MN m], greedy's [MN m] or None, yaw travel [deg])]
    of every run with loads, greedy's own run left out."""
    greedy = runs.get("greedy")
    greedy_farm = _farm(greedy) if greedy is not None else None
    out = []
    for label, run in runs.items():
        farm = _farm(run)
        if farm is None or run.controller == "greedy" or label == "spinup":
            continue
        m = (run.summary or {}).get("metrics") or {}
        gain = m.get("gain_pct")
        if gain is None and greedy is not None:
            eg = _energy(greedy)
            gain = 100.0 * (_energy(run) / eg - 1.0) if eg and math.isfinite(eg) else None
        ref = m.get("greedy_del_moment_Nm")
        if ref is None and greedy_farm is not None:
            ref = greedy_farm.get("del_moment_Nm")
        dm = farm.get("del_moment_Nm")
        if gain is None or dm is None:
            continue
        out.append((label, run.controller, float(gain), float(dm) / 1e6, None if ref is None else float(ref) / 1e6,
                    float(farm.get("yaw_travel_deg") or 0.0)))
    return out


def fig_gain_vs_loads(runs, path, plt, colors, save, note):
    """Two panels: gain against the farm DEL change and against the farm's yaw travel, one marker
    per run (the controller's colour), labelled with its folder name."""
    pts = points(runs)
    if not pts:
        note("no run with loads and a gain over greedy; no loads figure")
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    refs = [ref for *_, ref, _ in pts if ref is not None]
    for label, controller, gain, dm, _, travel in pts:
        c = colors.get(controller, "k")
        for ax, x in zip(axes, (dm, travel)):
            ax.scatter([x], [gain], color=c, s=30, zorder=3)
            ax.annotate(label, (x, gain), xytext=(4, 3), textcoords="offset points", fontsize=7)
    for ax in axes:
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel("power gain over greedy [%]")
    if refs:
        axes[0].axvline(max(refs), color=colors.get("greedy", "0.35"), lw=0.8, ls="--", label="greedy baseline")
        axes[0].legend(loc="best", fontsize=8)
    axes[0].set_xlabel("farm DEL of the tower-base moment proxy [MN m]")
    axes[1].set_xlabel("farm yaw travel Σ|Δγ| [deg]")
    fig.suptitle("Power gain against loads (rainflow DEL, m = 4) and yaw activity")
    fig.tight_layout()
    save(fig, path)
