#!/usr/bin/env python3
"""The AMPC design study's figure (issue 24; `wflab bench --only ampc_design`): the farm power of
every design run beside SFO's and the greedy level over the study's 3000 s (top), and each run's
energy against SFO's over the first 500, 1000 and 3000 s (bottom).

    python3 python/wflab/ampc_design_plot.py bench/out/ampc_design [--out DIR]

writes DIR/fig8_ampc_design.png (default DIR: FOLDER/figures). Exit 2 if FOLDER has no design runs.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plots  # noqa: E402  (matplotlib with the Agg backend, the readers)
from plots import np, plt  # noqa: E402

SPANS = ("500", "1000", "3000")


def figure(folder, path):
    res = plots.read_json(os.path.join(folder, "results.json"), "bench-results")
    if res is None:
        plots.note(f"{folder}/results.json missing or not a bench's results; no design figure")
        return 2
    runs = [r for r in res.get("runs", []) if isinstance(r.get("study"), dict) and "design" in r["study"]]
    if not runs:
        plots.note(f"{folder}: no AMPC design runs in results.json; no figure")
        return 2
    p_greedy = float((res.get("spinup") or {}).get("P_total_W") or float("nan")) / 1e6
    sfo = next((r for r in runs if r.get("controller") == "sfo"), None)
    ampc = [r for r in runs if r.get("controller") == "ampc_rti"]
    fig, axes = plt.subplots(2, 1, figsize=(11, 10), gridspec_kw={"height_ratios": [3, 2]})
    cmap = plt.get_cmap("tab10")
    horizon = 3000.0
    for i, r in enumerate(ampc + ([sfo] if sfo else [])):
        run = plots.Run(os.path.join(folder, r.get("dir", r["label"])), r["label"])
        if run.ts is None:
            plots.note(f"{r['label']}: no timeseries; left out")
            continue
        t, pw = run.time_since_start(), run.ts["P_total_W"] / 1e6
        is_sfo = r is sfo
        label = r["label"].replace("ampc_design_", "")
        if r.get("status") != "ok":
            label += ", diverged" if r.get("failed_at_s") is None else f", diverged at {r['failed_at_s']:g} s"
        axes[0].plot(t, pw, lw=2.0 if is_sfo else 1.0, ls="-" if is_sfo or i % 2 == 0 else "--",
                     color=plots.CONTROLLER_COLORS["sfo"] if is_sfo else cmap((i + 1) % 10), label=label)
    if np.isfinite(p_greedy):
        axes[0].axhline(p_greedy, color=plots.CONTROLLER_COLORS["greedy"], lw=1.0, ls=":",
                        label=f"greedy ({p_greedy:.2f} MW)")
    axes[0].set_xlim(0, horizon)
    axes[0].set_xlabel("time since the controller started [s]")
    axes[0].set_ylabel("farm power [MW]")
    axes[0].grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8, ncol=2)
    axes[0].set_title("AMPC design study (issue 24): each configuration 3000 s from the greedy state, SFO beside")
    # Energy against SFO's over the first 500, 1000, 3000 s.
    e_sfo = (sfo or {}).get("study", {}).get("design", {}).get("energy_J", {})
    width = 0.8 / max(1, len(SPANS))
    x = np.arange(len(ampc))
    for k, span in enumerate(SPANS):
        vals = []
        for r in ampc:
            e = r["study"]["design"].get("energy_J", {}).get(span)
            ref = e_sfo.get(span)
            vals.append(100.0 * (e / ref - 1.0) if e is not None and ref else np.nan)
        axes[1].bar(x + (k - 1) * width, vals, width, label=f"first {span} s")
    axes[1].axhline(0.0, color=plots.CONTROLLER_COLORS["sfo"], lw=1.0)
    axes[1].set_xticks(x)
    axes[1].set_xticklabels([r["label"].replace("ampc_design_", "") for r in ampc], rotation=15, fontsize=8)
    axes[1].set_ylabel("energy against SFO's [%]")
    axes[1].grid(alpha=0.3, axis="y")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    plots.save(fig, path)
    return 0


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("folder")
    a.add_argument("--out", default=None)
    o = a.parse_args()
    out = o.out or os.path.join(o.folder, "figures")
    os.makedirs(out, exist_ok=True)
    return figure(o.folder, os.path.join(out, "fig8_ampc_design.png"))


if __name__ == "__main__":
    sys.exit(main())
