#!/usr/bin/python3
"""The robustness study's table and figure (make bench-robustness) from a sweep folder.

    /usr/bin/python3 bench/robustness/robustness_table.py SWEEP_DIR

Reads SWEEP_DIR/results.json of cases/sweeps/robustness_paper*.yaml and writes
SWEEP_DIR/robustness.md (gain over greedy per controller and perturbation) and
SWEEP_DIR/robustness.png (grouped bars). Needs only matplotlib.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "wflab"))
import records  # noqa: E402  (results.json checked against docs/schemas/sweep-results.schema.json)

VARIANTS = [
    ("none", "unperturbed"),
    ("mismatch.force_scale_rel=0.1", "c_f +10 %"),
    ("mismatch.force_scale_rel=-0.1", "c_f -10 %"),
    ("noise.power_rel_sigma=0.01", "1 % power noise"),
    ("limits.yaw_rate_deg_s=0.3", "yaw rate 0.3 deg/s"),
]
KEYS = ("mismatch.force_scale_rel", "noise.power_rel_sigma", "limits.yaw_rate_deg_s")


def variant(values):
    for k in KEYS:
        if k in values and values[k] != 0:
            return f"{k}={values[k]}"
    return "none"


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = argv[1]
    doc = records.read(os.path.join(folder, "results.json"), "sweep-results")
    table = {}
    lengths = {}
    for r in doc["rows"]:
        c = r["controller"]
        table.setdefault(c, {})[variant(r["values"])] = r
        lengths[c] = r["values"].get("duration_s", doc["sweep"]["duration_s"])
    ctrls = list(table)
    md = [f"# Robustness: `{doc['sweep']['name']}`", "",
          f"{doc['sweep']['description']}. Gain over greedy [%] (final-window mean power, controllers.md §5), "
          "and in brackets the energy over the whole run against greedy's [%]. wflab "
          f"{doc['wflab']['version']} ({doc['wflab']['git_commit']}), {doc['machine']['cpu']}.", "",
          "| controller (run length) | " + " | ".join(v[1] for v in VARIANTS) + " |",
          "|---|" + "---|" * len(VARIANTS)]
    for c in ctrls:
        cells = []
        for key, _ in VARIANTS:
            r = table[c].get(key)
            if r is None:
                cells.append("—")
            elif r["status"] != "ok":
                cells.append("failed")
            else:
                cells.append(f"{r['gain_pct']:.2f} ({r['energy_gain_pct']:.2f})")
        md.append(f"| {c} ({lengths[c]:g} s) | " + " | ".join(cells) + " |")
    with open(os.path.join(folder, "robustness.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    w = 0.8 / len(VARIANTS)
    for j, (key, label) in enumerate(VARIANTS):
        ys = [table[c][key]["gain_pct"] if key in table[c] and table[c][key]["status"] == "ok" else float("nan") for c in ctrls]
        xs = [i + (j - (len(VARIANTS) - 1) / 2) * w for i in range(len(ctrls))]
        bars = ax.bar(xs, ys, w, label=label)
        for x, c in zip(xs, ctrls):
            r = table[c].get(key)
            if r is not None and r["status"] != "ok":  # a failed run: marked, not drawn as a zero
                ax.text(x, 1, "failed", rotation=90, ha="center", va="bottom", fontsize=7, color=bars.patches[0].get_facecolor())
    ax.set_xticks(range(len(ctrls)), ctrls)
    ax.set_ylabel("gain over greedy [%]")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(doc["sweep"]["name"])
    fig.savefig(os.path.join(folder, "robustness.png"), dpi=120, bbox_inches="tight")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
