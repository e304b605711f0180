#!/usr/bin/env python3
"""Scaling study (issue 12): plant step time and SFO update time against grid size and turbine count.

* grid: the paper's farm and domain (cases/paper_3x3.yaml) on 50x25, 100x50, 200x100, 400x200 grids;
  also with the time step shrunk with the cells (dt = 1 s x 50 / nx: the paper grid's Courant
  number on every grid), which separates the solver's cost from the harder systems a fixed dt gives;
* turbines: 3x3, 5x5, 7x7, 10x10 farms on the paper's spacing (5 D x 3 D) and about its resolution
  (cells 0.4 D x 0.5 D), 3 D margins upstream and laterally, 8 D downstream.

For each case: the plant step in a transient (steps 101..100+S from uniform flow, greedy inputs,
one C++ loop: Simulator.advance), and the SFO update (the case's default gmres plant; SFO's
update_s from the C++ harness, median over its updates after the first, which also does KLU's
symbolic analysis), both with sensitivity_solve forward (2N right-hand sides, the bench's
default) and adjoint (one). Fitted exponents t ~ n^p (n = unknowns) by least squares in log-log.
Writes bench/out/scaling/scaling.{json,md,png}. Usage:
  PYTHONPATH=build/python /usr/bin/python3 bench/scaling/scaling.py [--out DIR] [--quick]
"""
import argparse
import json
import os
import statistics
import sys
import tempfile
import time

import numpy as np

import wflab

# The GMRES preconditioner's configurations compared in every row, the default first: ILU(0) + LSC
# with S_ref's Cholesky factor; the same with one AMG V-cycle for S_ref⁻¹; SIMPLE with Cholesky.
CONFIGS = {
    "lsc_ilu0": {"krylov_preconditioner": "lsc_ilu0", "schur_solver": "cholesky"},
    "lsc_ilu0_amg": {"krylov_preconditioner": "lsc_ilu0", "schur_solver": "amg"},
    "simple": {"krylov_preconditioner": "simple", "schur_solver": "cholesky"},
}
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def grid_cases(quick):
    base = wflab.Case.from_yaml(os.path.join(ROOT, "cases", "paper_3x3.yaml")).to_dict()
    sizes = [(50, 25), (100, 50)] if quick else [(50, 25), (100, 50), (200, 100), (400, 200)]
    for nx, ny in sizes:
        d = json.loads(json.dumps(base))
        d["domain"]["nx"], d["domain"]["ny"] = nx, ny
        d["name"] = f"paper_{nx}x{ny}"
        yield d["name"], wflab.Case.from_dict(d)


def farm_cases(quick):
    for k in ([3, 5] if quick else [3, 5, 7, 10]):
        d = {
            "name": f"farm_{k}x{k}",
            "domain": {"margin_upstream_D": 3, "margin_downstream_D": 8, "margin_lateral_D": 3, "cell_x_D": 0.4,
                       "cell_y_D": 0.5},
            "inflow": {"u_ms": 8.0},
            "turbine": {"diameter_m": 126.4, "force_scale": 1.9, "power_scale": 0.99},
            "farm": {"grid": {"rows": k, "columns": k, "spacing_x_D": 5, "spacing_y_D": 3}},
        }
        yield d["name"], wflab.Case.from_dict(d)


def unknowns(case):
    nx, ny = case.nx, case.ny
    return (nx - 3) * (ny - 2) + (nx - 2) * (ny - 3) + (nx - 2) * (ny - 2) - 2


def with_config(case, name):
    d = case.to_dict()
    d.setdefault("solver", {}).update(CONFIGS[name])
    return wflab.Case.from_dict(d)


def plant_steps(case, steps, repeats=2):
    """Median step time over `repeats` runs of steps 101..100+steps from uniform flow, for each
    GMRES configuration, the runs of all interleaved (the machine's load drifts)."""
    sims = {}
    for name in CONFIGS:
        sims[name] = wflab.Simulator(with_config(case, name))
        sims[name].advance(100, 2.0, 0.0)  # past the first-step relaxation, into the transient
    times = {name: [] for name in CONFIGS}
    for _ in range(repeats):
        for name in CONFIGS:
            sim = sims[name].copy()
            t0 = time.perf_counter()
            sim.advance(steps, 2.0, 0.0)
            times[name].append((time.perf_counter() - t0) / steps)
    return {name: float(statistics.median(t)) for name, t in times.items()}


def fixed_courant_case(case):
    """The case with dt = 1 s x 50 / nx: the paper grid's Courant number u dt / dx on every grid."""
    d = case.to_dict()
    d["time"]["dt_s"] = case.dt_s * 50.0 / case.nx
    d["name"] = case.name + "_fixed_courant"
    return wflab.Case.from_dict(d)


def plant_steps_fixed_courant(case, steps, repeats=2):
    """Median step time of the fixed-Courant case over `steps` steps from t = 100 s (the same
    simulated time as plant_steps' start), default configuration."""
    c = fixed_courant_case(case)
    sim = wflab.Simulator(c)
    sim.advance(int(round(100.0 / c.dt_s)), 2.0, 0.0)
    times = []
    for _ in range(repeats):
        s = sim.copy()
        t0 = time.perf_counter()
        s.advance(steps, 2.0, 0.0)
        times.append((time.perf_counter() - t0) / steps)
    return float(statistics.median(times)), c.dt_s


def measure(case, steps, sfo_steps, fixed_courant=False):
    plant_by = plant_steps(case, steps)
    plant = plant_by["lsc_ilu0"]
    sim = wflab.Simulator(case)
    sim.advance(100, 2.0, 0.0)
    sfo = {}
    for mode in ("forward", "adjoint"):
        r = wflab.run_closed_loop(case, "sfo", sfo_steps * case.dt_s, settings={"sensitivity_solve": mode}, state=sim,
                                  compare_greedy=False)
        upd = r.timeseries["update_s"]
        sfo[mode] = {"first_s": float(upd[0]), "median_s": float(statistics.median(upd[1:])),
                     "plant_median_s": float(r.summary["timing"]["median_step_s"])}
    out = {"plant_step_s": plant, "plant_step_by_preconditioner_s": plant_by, "sfo": sfo}
    if fixed_courant:
        out["plant_step_fixed_courant_s"], out["dt_fixed_courant_s"] = plant_steps_fixed_courant(case, steps)
    return out


def fit(ns, ts):
    p, c = np.polyfit(np.log(ns), np.log(ts), 1)
    return float(p)


def atomic_write(path, text, mode="w"):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix="." + os.path.basename(path))
    with os.fdopen(fd, mode) as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "out", "scaling"))
    ap.add_argument("--quick", action="store_true", help="two sizes of each study (a smoke run)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = {"grid": [], "turbines": []}
    for study, cases in (("grid", grid_cases(a.quick)), ("turbines", farm_cases(a.quick))):
        for name, case in cases:
            n = unknowns(case)
            steps = 40 if n > 100000 else 100
            sfo_steps = 4 if n > 100000 else 11
            m = measure(case, steps, sfo_steps, fixed_courant=study == "grid")
            row = {"case": name, "nx": case.nx, "ny": case.ny, "unknowns": n, "turbines": case.n_turbines, **m}
            rows[study].append(row)
            print(f"{study:8s} {name:14s} {case.nx:4d} x {case.ny:4d} n = {n:7d} N = {case.n_turbines:3d}: "
                  f"plant {m['plant_step_s'] * 1e3:8.3f} ms, SFO forward {m['sfo']['forward']['median_s'] * 1e3:9.2f} ms, "
                  f"adjoint {m['sfo']['adjoint']['median_s'] * 1e3:9.2f} ms", flush=True)
    fits = {}
    for study in rows:
        ns = [r["unknowns"] for r in rows[study]]
        fits[study] = {"plant_step": fit(ns, [r["plant_step_s"] for r in rows[study]]),
                       **{f"plant_step_{name}": fit(ns, [r["plant_step_by_preconditioner_s"][name] for r in rows[study]])
                          for name in CONFIGS if name != "lsc_ilu0"},
                       "sfo_forward": fit(ns, [r["sfo"]["forward"]["median_s"] for r in rows[study]]),
                       "sfo_adjoint": fit(ns, [r["sfo"]["adjoint"]["median_s"] for r in rows[study]])}
        if all("plant_step_fixed_courant_s" in r for r in rows[study]):
            fits[study]["plant_step_fixed_courant"] = fit(ns, [r["plant_step_fixed_courant_s"] for r in rows[study]])
    res = {"wflab": {"version": wflab.__version__, "git_commit": wflab.git_commit, "build_type": wflab.build_type},
           "rows": rows, "exponents_vs_unknowns": fits, "quick": a.quick}
    lines = ["# Scaling (`make bench-scaling`)", "",
             "Plant step: steps 101.. from uniform flow (a transient), greedy inputs, one C++ loop, median of two runs "
             "interleaved with the other GMRES configurations (the default lsc_ilu0 with S_ref's Cholesky factor; "
             "lsc_ilu0_amg: schur_solver amg; simple: SIMPLE). SFO update (default solver): median of "
             "`update_s` over its updates after the first; forward = 2N right-hand sides, adjoint = one. "
             "Fixed Courant (grid study): the default configuration with dt = 1 s x 50 / nx, steps from t = 100 s.", "",
             "| study | case | grid | unknowns | turbines | plant step [ms] | plant step, amg [ms] | plant step, simple [ms] "
             "| plant step, fixed Courant [ms] (dt [s]) | SFO forward [ms] | SFO adjoint [ms] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for study in rows:
        for r in rows[study]:
            lines.append(f"| {study} | {r['case']} | {r['nx']} x {r['ny']} | {r['unknowns']} | {r['turbines']} | "
                         f"{r['plant_step_s'] * 1e3:.3f} | {r['plant_step_by_preconditioner_s']['lsc_ilu0_amg'] * 1e3:.3f} | "
                         f"{r['plant_step_by_preconditioner_s']['simple'] * 1e3:.3f} | "
                         + (f"{r['plant_step_fixed_courant_s'] * 1e3:.3f} ({r['dt_fixed_courant_s']:g}) | "
                            if "plant_step_fixed_courant_s" in r else "– | ")
                         + f"{r['sfo']['forward']['median_s'] * 1e3:.2f} | "
                         f"{r['sfo']['adjoint']['median_s'] * 1e3:.2f} |")
    lines += ["", "Fitted exponents p of t ~ n^p (n = unknowns):", "",
              "| study | plant step | plant step, amg | plant step, simple | plant step, fixed Courant | SFO forward "
              "| SFO adjoint |",
              "|---|---|---|---|---|---|---|"]
    for study, f in fits.items():
        fc = f"{f['plant_step_fixed_courant']:.2f}" if "plant_step_fixed_courant" in f else "–"
        lines.append(f"| {study} | {f['plant_step']:.2f} | {f['plant_step_lsc_ilu0_amg']:.2f} | {f['plant_step_simple']:.2f} | "
                     f"{fc} | {f['sfo_forward']:.2f} | "
                     f"{f['sfo_adjoint']:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    atomic_write(os.path.join(a.out, "scaling.md"), text)
    atomic_write(os.path.join(a.out, "scaling.json"), json.dumps(res, indent=2) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, study, title in ((axes[0], "grid", "paper farm, grid refined"), (axes[1], "turbines", "farms of 9..100 turbines")):
        ns = np.array([r["unknowns"] for r in rows[study]])
        curves = [("plant", "plant step", "o-"), ("amg", "plant step, schur_solver amg", "o--"),
                  ("forward", "SFO update, forward", "s-"), ("adjoint", "SFO update, adjoint", "^-")]
        if study == "grid":
            curves.insert(2, ("courant", "plant step, fixed Courant (dt ~ dx)", "o:"))
        for key, label, style in curves:
            if key == "courant":
                ts = np.array([r["plant_step_fixed_courant_s"] for r in rows[study]])
            elif key in ("plant", "amg"):
                ts = np.array([r["plant_step_by_preconditioner_s"]["lsc_ilu0" if key == "plant" else "lsc_ilu0_amg"]
                               for r in rows[study]])
            else:
                ts = np.array([r["sfo"][key]["median_s"] for r in rows[study]])
            p = fit(ns, ts)
            ax.loglog(ns, ts, style, label=f"{label} (n^{p:.2f})")
        ax.axhline(1.0, color="k", lw=0.6, ls=":")
        ax.set_xlabel("unknowns n")
        ax.set_ylabel("time [s]")
        ax.set_title(title)
        ax.legend(fontsize=8)
        ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fd, tmp = tempfile.mkstemp(dir=a.out, prefix=".scaling", suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(a.out, "scaling.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
