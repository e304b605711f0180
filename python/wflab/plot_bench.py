"""The figures of a benchmark folder (`wflab bench`, DIR/<label>/ run folders: the paper's Fig. 2
and Fig. 5), of its AMPC study (`--only ampc_study`) and of a `wflab optimize` folder. Each drawing
function returns its figure (None when there is nothing to draw: said on stderr) and plots.py
writes it; the bench's other figures are the single-run ones of plot_run.py. Needs numpy and
matplotlib."""

import os

import numpy as np
import matplotlib.pyplot as plt

if __package__:  # imported as wflab.plot_bench: the package's modules
    from .plot_common import CONTROLLER_COLORS, CONTROLLER_TITLES, field_limits, field_panel, gain_text, note, yaw_text  # noqa: E402
    from .plot_data import Field, Run, read_json  # noqa: E402
    from .plot_run import field_panels  # noqa: E402
else:  # beside plots.py run as a script (which put this folder on sys.path)
    from plot_common import CONTROLLER_COLORS, CONTROLLER_TITLES, field_limits, field_panel, gain_text, note, yaw_text  # noqa: E402
    from plot_data import Field, Run, read_json  # noqa: E402
    from plot_run import field_panels  # noqa: E402


PAPER_CONTROLLERS = ["sfo", "ampc_rti", "esc"]


# The sensitivity runs of one controller in a Fig. 2 panel (e.g. sfo_step_yaw_3, sfo_wfsim_linear):
# each its own colour and line style, none the controller's own colour or greedy's grey dashes.
SENSITIVITY_STYLES = [("tab:orange", ":"), ("tab:purple", "-."), ("tab:olive", (0, (5, 1, 1, 1, 1, 1))),
                      ("tab:brown", (0, (1, 1)))]


def load_bench(folder):
    """{label: Run} of every run folder in a bench folder (not figures/, not optimize folders)."""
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


def power(runs, name):
    present = [c for c in PAPER_CONTROLLERS if c in runs and runs[c].ts is not None]
    for c in PAPER_CONTROLLERS:
        if c not in present:
            note(f"no {c} run (or no timeseries.csv); its panel in {name} is left out")
    if not present:
        return None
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
    return fig


def end_fields(runs):
    """Fig. 5: u after the spin-up and at the end of each paper controller's run."""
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
    return field_panels(panels, "Streamwise velocity u (rotor disks drawn at their yaw angle)")


def ampc_study(folder):
    """The AMPC study (`wflab bench --only ampc_study`): the farm power of every study run, SFO's
    and the greedy level in one panel; a diverged run drawn up to its failure, marked."""
    res = read_json(os.path.join(folder, "results.json"), "bench-results")
    if res is None:
        note(f"{folder}/results.json missing or not a bench's results; no AMPC study figure")
        return None
    study = [r for r in res.get("runs", []) if "study" in r]
    if not study:
        note(f"{folder}: no AMPC study runs in results.json; no figure")
        return None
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
    return fig


def optimum(folder):
    """The steady u field at the optimum of `wflab optimize` (OUT/fields.csv, rotors at the best
    yaw) above the farm power each start reached."""
    doc = read_json(os.path.join(folder, "optimum.json"))
    fields = os.path.join(folder, "fields.csv")
    if doc is None or not os.path.isfile(fields):
        note(f"{folder}: no optimum.json and fields.csv: not a `wflab optimize` folder")
        return None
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
    return fig
