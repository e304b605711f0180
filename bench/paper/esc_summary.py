#!/usr/bin/env python3
"""Summary of one ESC run folder of `wflab run --controller esc` (controllers.md §3.2, §5).

    esc_summary.py RUN_DIR [RUN_DIR ...]

Reads RUN_DIR/timeseries.csv (the esc_* signal columns) and RUN_DIR/summary.json (the harness
metrics, greedy baseline included) and prints, per run: the gain over greedy over the last
12 566 s, the last 1047 s and the last step; the oscillation of the farm power; per turbine the
C'_T estimate's drift (initial rate over the first 2000 s, net rate, mean |step|, share of steps
on the projection clip) and the yaw estimate (final, max |.|). Needs numpy.
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "wflab"))
import records  # noqa: E402  (summary.json checked against docs/schemas/run-summary.schema.json)


def summarize(run_dir):
    with open(f"{run_dir}/timeseries.csv") as f:
        rows = csv.reader(f)
        header = next(rows)
        a = np.array([[float(x) for x in row] for row in rows])
    col = {name: i for i, name in enumerate(header)}
    meta = records.read(f"{run_dir}/summary.json", "run-summary")
    m = meta["metrics"]
    cfg = meta["controller"]["config"]
    n = sum(1 for name in header if name.startswith("esc_CT_hat_"))
    ct = np.stack([a[:, col[f"esc_CT_hat_{i}"]] for i in range(1, n + 1)], 1)
    yaw = np.stack([a[:, col[f"esc_yaw_hat_{i}_deg"]] for i in range(1, n + 1)], 1)
    p = a[:, col["P_total_W"]] / 1e6
    steps = len(p)
    window = min(12566, steps)
    ma = np.convolve(p, np.ones(1047) / 1047, mode="valid")
    b = meta["controller"]["bounds"]
    clip_hi, clip_lo = b["ct_max"] - cfg["amp_ct"], b["ct_min"] + cfg["amp_ct"]
    ct0 = ct[0]
    k0 = min(2000, steps - 1)
    out = {
        "run": run_dir,
        "steps": steps,
        "gain_yaw": cfg["gain_yaw"],
        "gain_ct": cfg["gain_ct"],
        "gain_pct_last_12566_s": m["gain_pct"],
        "gain_pct_last_1047_s": m["gain_pct_other_windows"].get("window_1047_steps"),
        "gain_pct_last_step": m["gain_last_step_pct"],
        "P_greedy_MW": m["P_greedy_W"] / 1e6,
        "P_std_last_window_MW": float(p[-window:].std()),
        "P_minus_1047s_average_std_MW": float((p[1046:] - ma)[-window:].std()),
        "max_abs_yaw_hat_deg": float(np.abs(yaw).max()),
        "turbines": [],
    }
    for i in range(n):
        d = np.diff(ct[:, i])
        out["turbines"].append({
            "T": i + 1,
            "ct_hat_end": float(ct[-1, i]),
            "ct_rate_first_2000_s_per_s": float((ct[k0, i] - ct0[i]) / k0),
            "ct_rate_net_per_s": float((ct[-1, i] - ct0[i]) / steps),
            "ct_mean_abs_step": float(np.abs(d).mean()),
            "ct_share_on_clip": float(np.mean((ct[:, i] >= clip_hi) | (ct[:, i] <= clip_lo))),
            "yaw_hat_end_deg": float(yaw[-1, i]),
            "max_abs_yaw_hat_deg": float(np.abs(yaw[:, i]).max()),
        })
    return out


def print_markdown(s):
    print(f"## {s['run']}  ({s['steps']} s, gain_yaw = {s['gain_yaw']}, gain_ct = {s['gain_ct']})")
    print(f"gain over greedy ({s['P_greedy_MW']:.4f} MW): last 12 566 s {s['gain_pct_last_12566_s']:+.3f} %, "
          f"last 1047 s {s['gain_pct_last_1047_s']:+.3f} %, last step {s['gain_pct_last_step']:+.3f} %")
    print(f"power std over the last window {s['P_std_last_window_MW']:.4f} MW "
          f"(about its 1047 s moving average: {s['P_minus_1047s_average_std_MW']:.4f} MW); "
          f"max |yaw_hat| {s['max_abs_yaw_hat_deg']:.2f} deg")
    print("| T | CT_hat end | CT rate, first 2000 s [1/s] | net [1/s] | mean abs step | on clip | yaw_hat end [deg] | max abs yaw_hat |")
    print("|---|---|---|---|---|---|---|---|")
    for t in s["turbines"]:
        print(f"| {t['T']} | {t['ct_hat_end']:.4f} | {t['ct_rate_first_2000_s_per_s']:.2e} | {t['ct_rate_net_per_s']:.2e} | "
              f"{t['ct_mean_abs_step']:.2e} | {t['ct_share_on_clip']:.2f} | {t['yaw_hat_end_deg']:+.3f} | {t['max_abs_yaw_hat_deg']:.3f} |")
    print()


if __name__ == "__main__":
    for d in sys.argv[1:]:
        print_markdown(summarize(d))
