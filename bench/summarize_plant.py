#!/usr/bin/env python3
"""Summarises the plant benchmark (Google Benchmark JSON) and the spin-up run as a Markdown table,
including the exponent of step time against the number of unknowns (least squares, log-log)."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python", "wflab"))
import records  # noqa: E402  (summary.json checked against docs/schemas/run-summary.schema.json)


def main(bench_path, spinup_path):
    with open(bench_path) as f:
        bench = json.load(f)
    med = {b["run_name"]: b for b in bench["benchmarks"] if b.get("aggregate_name") == "median"}
    ctx = bench["context"]
    s = records.read(spinup_path, "run-summary")
    print(f"machine: {s['machine']['cpu']}, {s['machine']['logical_cores']} logical cores; wflab "
          f"{s['wflab']['git_commit']}, {s['wflab']['build_type']} build, {s['wflab']['compiler']} "
          f"(Google Benchmark's own library: {ctx.get('library_build_type', '?')} build)")
    print()
    print("| benchmark | median | unit | counters |")
    print("|---|---|---|---|")
    for name, b in med.items():
        counters = {k: v for k, v in b.items() if k in ("krylov_it", "krylov_it_per_step", "n", "nnz", "nnz_L", "s_per_step")}
        cs = ", ".join(f"{k}={v:.4g}" for k, v in counters.items())
        print(f"| {name} | {b['real_time']:.4g} | {b['time_unit']} | {cs} |")
    print()
    for solver in ("Gmres", "Klu"):
        pts = [(b["n"], b["real_time"]) for name, b in med.items() if name.startswith(f"BM_GridScaling_{solver}/")]
        if len(pts) >= 2:
            xs = [math.log(n) for n, _ in pts]
            ys = [math.log(t) for _, t in pts]
            mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
            slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            print(f"grid scaling, {solver}: step time ~ n^{slope:.2f} over n = {int(pts[0][0])}..{int(pts[-1][0])}")
    t = s["timing"]
    print()
    print(f"paper spin-up through the CLI: {s['run']['steps']} steps in {t['wall_s']:.2f} s, "
          f"median {1e3 * t['median_step_s']:.3f} ms/step, solver {s['solver_backend']}, "
          f"final P_total = {s['final']['P_total_W'] / 1e6:.6f} MW (spec §7.2: 7.685320 MW)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
