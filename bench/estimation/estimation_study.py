#!/usr/bin/python3
"""The table and figure of the estimation study (issue 23 item 6; docs/estimation.md, "The study").

    /usr/bin/python3 bench/estimation/estimation_study.py OUT     # OUT: the sweep folder of
                                                       # cases/sweeps/estimation_study.yaml

reads OUT/results.json (docs/schemas/sweep-results.schema.json) and writes OUT/study.md (one table
per situation: each run's energy and final gain against greedy, the share of its
perfect-estimator run's gain it keeps, the estimate's RMSE) and OUT/figures/estimation_study.png
(final gain per situation and run, with the share kept), each atomically. The situation of a row
is read from its values (scenario, mismatch.case); the run from its controller label.
"""

import json
import math
import os
import sys

SITUATIONS = [("a", "paper case"), ("b", "model mismatch (plant 100 x 50, c_f +10 %)"),
              ("c", "direction swing"), ("d", "T5 trip 600-1200 s")]
RUNS = ["sfo_perfect", "sfo_enkf_power", "sfo_enkf_power_u", "ampc_perfect", "ampc_enkf_power", "ampc_enkf_power_u", "esc"]


def situation(values):
    if values.get("mismatch.case"):
        return "b"
    return {"direction_swing": "c", "trip_t5": "d"}.get(values.get("scenario"), "a")


def perfect_of(label):
    return label.split("_enkf")[0] + "_perfect" if "_enkf" in label else None


def fmt(v, digits=2):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{digits}f}"


def write_atomically(path, text_or_fig):
    tmp = f"{path}.tmp.{os.getpid()}"
    if isinstance(text_or_fig, str):
        with open(tmp, "w") as f:
            f.write(text_or_fig)
    else:
        text_or_fig.savefig(tmp, dpi=150, format="png", bbox_inches="tight")
    os.replace(tmp, path)
    print(f"estimation_study: wrote {path}")


def kept(r, p, key):
    """The share of the perfect-estimator run's gain `key` that run r keeps, as text; '–' without a
    perfect run, 'n/a' when the perfect run's gain is within ±1 % of greedy (a ratio of noise)."""
    if p is None or p["status"] != "ok" or p.get(key) is None or r.get(key) is None:
        return "–"
    if abs(p[key]) < 1.0:
        return "n/a"
    return f"{100.0 * r[key] / p[key]:.0f} %"


def table(rows):
    by = {}
    for r in rows:
        by[(situation(r.get("values", {})), r["controller"])] = r
    lines = []
    for key, title in SITUATIONS:
        lines += [f"### ({key}) {title}", "",
                  "| run | status | energy vs greedy [%] | kept of perfect's | final gain [%] | kept of perfect's | "
                  "RMSE u (run mean) [m/s] | RMSE u (last quarter) [m/s] | update median [ms] |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for label in RUNS:
            r = by.get((key, label))
            if r is None:
                lines.append(f"| {label} | not in the results | | | | | | | |")
                continue
            if r["status"] != "ok":
                lines.append(f"| {label} | failed: {r.get('error', '').replace('|', ' ')[:120]} | | | | | | | |")
                continue
            p = by.get((key, perfect_of(label))) if perfect_of(label) else None
            kept_e, kept_f = kept(r, p, "energy_gain_pct"), kept(r, p, "gain_pct")
            upd = r.get("update_s_median")
            lines.append(f"| {label} | ok | {fmt(r.get('energy_gain_pct'))} | {kept_e} | {fmt(r.get('gain_pct'))} | "
                         f"{kept_f} | {fmt(r.get('est_rmse_u_ms_mean'), 3)} | "
                         f"{fmt(r.get('est_rmse_u_ms_last_quarter'), 3)} | {fmt(1e3 * upd if upd is not None else None, 3)} |")
        lines.append("")
    return "\n".join(lines), by


def figure(by, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"sfo_perfect": "tab:blue", "sfo_enkf_power": "#6baed6", "sfo_enkf_power_u": "#c6dbef",
              "ampc_perfect": "tab:red", "ampc_enkf_power": "#fb6a4a", "ampc_enkf_power_u": "#fcbba1", "esc": "tab:green"}
    fig, ax = plt.subplots(figsize=(11, 4.6))
    width = 0.8 / len(RUNS)
    for j, label in enumerate(RUNS):
        for i, (key, _) in enumerate(SITUATIONS):
            r = by.get((key, label))
            if r is None or r["status"] != "ok" or r.get("gain_pct") is None:
                continue
            x = i + (j - (len(RUNS) - 1) / 2) * width
            ax.bar(x, r["gain_pct"], width, color=colors[label], edgecolor="0.3", lw=0.5, label=label if i == 0 else None)
            p = by.get((key, perfect_of(label))) if perfect_of(label) else None
            if p is not None and p["status"] == "ok" and p.get("gain_pct") and abs(p["gain_pct"]) >= 1.0:
                ax.annotate(f"{100 * r['gain_pct'] / p['gain_pct']:.0f}%", (x, r["gain_pct"]), ha="center", va="bottom",
                            fontsize=6, rotation=90, xytext=(0, 2), textcoords="offset points")
    ax.axhline(0, color="0.4", lw=0.8)
    ax.set_xticks(range(len(SITUATIONS)))
    ax.set_xticklabels([f"({k}) {t}" for k, t in SITUATIONS], fontsize=8)
    ax.set_ylabel("final gain over greedy [%]")
    ax.set_title("Final gain on the plant's state (perfect) and on the EnKF's estimate; % = share of perfect's kept")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    write_atomically(path, fig)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[1]
    try:
        with open(os.path.join(out, "results.json")) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        print(f"estimation_study: {out}/results.json: {e}", file=sys.stderr)
        return 2
    text, by = table(doc["rows"])
    head = (f"# Estimation study\n\n`{doc['sweep']['file']}`, wflab {doc['wflab']['version']} ({doc['wflab']['git_commit']}), "
            f"{doc['machine']['cpu']}; {doc['scenarios']} runs, {doc['failed']} failed. Gains: final-window mean power "
            "against greedy from the same state under the same wind and trip (controllers.md §5); energy: over the whole "
            "run; kept: the run's gain over that of the same controller on the plant's state (n/a where that is within "
            "±1 % of greedy); RMSE: the estimate's u against the plant's on the controller's grid.\n\n")
    write_atomically(os.path.join(out, "study.md"), head + text)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    figure(by, os.path.join(out, "figures", "estimation_study.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
