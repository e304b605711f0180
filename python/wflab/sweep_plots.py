#!/usr/bin/python3
"""Figures of a `wflab sweep` folder (needs only matplotlib; `wflab sweep` runs it itself).

    /usr/bin/python3 python/wflab/sweep_plots.py SWEEP_DIR [--out FIGDIR]

Reads SWEEP_DIR/results.json and writes into FIGDIR (default SWEEP_DIR/figures):

- gain_vs_<dim>.png: gain over greedy against a numeric dimension (inflow.u_ms if the sweep has
  it, else the first numeric one), one line per controller (and per value of the other
  dimensions, when there are any);
- heatmap_<dim1>_<dim2>_<controller>[_<other dim>_<value>...].png: the gain over the first two
  numeric dimensions, one figure per controller and per value of every other dimension, when
  the sweep has at least two numeric dimensions;
- gain_by_scenario.png: the gain of every scenario as a bar, when the sweep has no numeric
  dimension with two values or more (e.g. only controllers or scenarios).

Failed scenarios are left out (a gap in the line, a blank cell). Each file is written under a
temporary name and renamed when complete. Exit 0, 1 if a figure failed, 2 if there is nothing
to read.
"""

import argparse
import json
import os
import sys

import matplotlib

if __package__:  # imported as wflab.sweep_plots: the package's records; the caller's backend stays
    from . import records  # noqa: E402
else:  # run as a script: records.py beside this file, no display
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import records  # noqa: E402

    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _save(fig, path):
    tmp = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=120, format="png", bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def _numeric_dims(rows, dims):
    out = []
    for d in dims:
        vals = [r["values"].get(d) for r in rows]
        if d != "controller" and vals and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            if len(set(vals)) > 1:
                out.append(d)
    return out


def _safe(name):
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in name)


def gain_lines(rows, dims, x, figdir):
    others = [d for d in dims if d not in (x, "controller")]
    groups = {}
    for r in rows:
        key = (r["controller"],) + tuple(json.dumps(r["values"].get(d)) for d in others)
        groups.setdefault(key, []).append(r)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for key, rs in sorted(groups.items()):
        rs = sorted(rs, key=lambda r: r["values"][x])
        xs = [r["values"][x] for r in rs]
        ys = [r["gain_pct"] if r["status"] == "ok" else float("nan") for r in rs]
        label = key[0] + "".join(f", {d}={json.loads(v)}" for d, v in zip(others, key[1:]))
        ax.plot(xs, ys, marker="o", label=label)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel(x)
    ax.set_ylabel("gain over greedy [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    _save(fig, os.path.join(figdir, f"gain_vs_{_safe(x)}.png"))


def heatmaps(rows, dims, a, b, figdir):
    """One heat map of the gain over (a, b) per controller and per value of every other dimension."""
    others = [d for d in dims if d not in (a, b, "controller")]
    groups = {}
    for r in rows:
        key = (r["controller"],) + tuple(json.dumps(r["values"].get(d)) for d in others)
        groups.setdefault(key, []).append(r)
    for key, rs in sorted(groups.items()):
        ctrl = key[0]
        rest = [(d, json.loads(v)) for d, v in zip(others, key[1:])]
        xa = sorted({r["values"][a] for r in rs})
        xb = sorted({r["values"][b] for r in rs})
        grid = [[float("nan")] * len(xa) for _ in xb]
        for r in rs:
            if r["status"] == "ok":
                grid[xb.index(r["values"][b])][xa.index(r["values"][a])] = r["gain_pct"]
        fig, ax = plt.subplots(figsize=(5.6, 4.2))
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xa)), [str(v) for v in xa])
        ax.set_yticks(range(len(xb)), [str(v) for v in xb])
        ax.set_xlabel(a)
        ax.set_ylabel(b)
        ax.set_title(f"{ctrl}" + "".join(f", {d}={v}" for d, v in rest) + ": gain over greedy [%]", fontsize=9)
        for j, row in enumerate(grid):
            for i, v in enumerate(row):
                if v == v:
                    ax.text(i, j, f"{v:.2f}", ha="center", va="center", color="w", fontsize=7)
        fig.colorbar(im, ax=ax)
        suffix = "".join(f"_{_safe(d)}_{_safe(str(v))}" for d, v in rest)
        _save(fig, os.path.join(figdir, f"heatmap_{_safe(a)}_{_safe(b)}_{_safe(ctrl)}{suffix}.png"))


def gain_bars(rows, dims, figdir):
    """The gain of every scenario as a bar (a failed one: an empty slot named FAILED)."""
    labels, gains = [], []
    for r in rows:
        parts = [f"{d}={r['values'].get(d)}" for d in dims if d != "controller"]
        labels.append(", ".join([r["controller"]] + parts))
        gains.append(r["gain_pct"] if r["status"] == "ok" and r.get("gain_pct") is not None else float("nan"))
    fig, ax = plt.subplots(figsize=(6.4, 1.2 + 0.45 * len(rows)))
    pos = list(range(len(rows)))
    ax.barh(pos, [g if g == g else 0.0 for g in gains], color="tab:blue")
    for p, g in zip(pos, gains):
        ax.text(g if g == g else 0.0, p, f" {g:+.2f} %" if g == g else " FAILED", va="center", fontsize=8)
    ax.set_yticks(pos, labels, fontsize=8)
    ax.invert_yaxis()  # the sweep's order from the top
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("gain over greedy [%]")
    ax.grid(alpha=0.3, axis="x")
    _save(fig, os.path.join(figdir, "gain_by_scenario.png"))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep_dir")
    p.add_argument("--out")
    args = p.parse_args(argv)
    try:
        doc = records.read(os.path.join(args.sweep_dir, "results.json"), "sweep-results")
    except (OSError, records.RecordError) as e:
        print(f"sweep_plots: cannot read results.json: {e}", file=sys.stderr)
        return 2
    rows, dims = doc["rows"], doc["sweep"]["dimensions"]
    figdir = args.out or os.path.join(args.sweep_dir, "figures")
    os.makedirs(figdir, exist_ok=True)
    num = _numeric_dims(rows, dims)
    status = 0
    if not num:
        print("sweep_plots: no numeric dimension with two values or more: the gain of each scenario as bars",
              file=sys.stderr)
        jobs = [lambda: gain_bars(rows, dims, figdir)]
    else:
        x = "inflow.u_ms" if "inflow.u_ms" in num else num[0]
        jobs = [lambda: gain_lines(rows, dims, x, figdir)]
    if len(num) >= 2:
        jobs.append(lambda: heatmaps(rows, dims, num[0], num[1], figdir))
    for job in jobs:
        try:
            job()
        except Exception as e:  # one failed figure does not stop the others
            print(f"sweep_plots: a figure failed: {e}", file=sys.stderr)
            status = 1
    print(f"sweep_plots: figures in {figdir}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
