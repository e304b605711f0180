#!/usr/bin/env python3
"""Python overhead of wflab's package on the paper case at the greedy state (issue 11 targets).

Measured in one process, interleaved, on copies of the same state, so every variant does the
same plant work:
  * cpp:  Simulator.advance(N) -- the plant stepped N times in one C++ loop (no Python per step)
  * py:   N calls of Simulator.step(ct, yaw_deg) from Python
  * env:  N calls of FarmEnv.step(action) (control period 1 plant step, absolute actions)
  * the Python controller's round trip: median update_s of run_closed_loop with a Python greedy
    controller (the harness times the C++ -> Python -> C++ call), next to the C++ greedy's.
Reports medians over repetitions and the ratios. Usage:
  PYTHONPATH=build/python /usr/bin/python3 bench/python/python_overhead.py [--case C] [--spinup S] [--out DIR]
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
import wflab.env


class PyGreedy:
    def reset(self, setup):
        self.n = setup.n_turbines

    def update(self, m):
        return 2.0, 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="cases/paper_3x3.yaml")
    ap.add_argument("--spinup", type=float, default=6000.0, help="greedy spin-up from uniform flow [s]")
    ap.add_argument("--steps", type=int, default=400, help="steps per repetition")
    ap.add_argument("--repetitions", type=int, default=9)
    ap.add_argument("--out", default="bench/out/python")
    a = ap.parse_args()

    case = wflab.Case.from_yaml(a.case)
    base = wflab.Simulator(case)
    base.run(a.spinup, inputs=(2.0, 0.0))
    n = base.n_turbines
    action = np.r_[np.full(n, 2.0), np.zeros(n)]
    env = wflab.env.FarmEnv(case, start_state=base, episode_steps=10**9)

    t_cpp, t_py, t_env = [], [], []
    for _ in range(a.repetitions):
        s = base.copy()
        t0 = time.perf_counter()
        s.advance(a.steps, 2.0, 0.0)
        t_cpp.append((time.perf_counter() - t0) / a.steps)

        s = base.copy()
        t0 = time.perf_counter()
        for _ in range(a.steps):
            s.step(2.0, 0.0)
        t_py.append((time.perf_counter() - t0) / a.steps)

        env.reset()
        t0 = time.perf_counter()
        for _ in range(a.steps):
            env.step(action)
        t_env.append((time.perf_counter() - t0) / a.steps)

    r_py = wflab.run_closed_loop(case, PyGreedy(), a.steps * case.dt_s, state=base, compare_greedy=False)
    r_cpp = wflab.run_closed_loop(case, "greedy", a.steps * case.dt_s, state=base, compare_greedy=False)
    same = bool(np.array_equal(r_py.timeseries["P_total_W"], r_cpp.timeseries["P_total_W"]))

    cpp, py, ev = (statistics.median(t) for t in (t_cpp, t_py, t_env))
    res = {
        "case": a.case, "spinup_s": a.spinup, "steps": a.steps, "repetitions": a.repetitions,
        "wflab": {"version": wflab.__version__, "git_commit": wflab.git_commit, "build_type": wflab.build_type},
        "plant_step_cpp_s": cpp, "plant_step_python_s": py, "farm_env_step_s": ev,
        "python_step_overhead": py / cpp - 1.0, "farm_env_ratio": ev / cpp,
        "python_controller_round_trip_s": float(np.median(r_py.timeseries["update_s"])),
        "cpp_greedy_update_s": float(np.median(r_cpp.timeseries["update_s"])),
        "python_greedy_equals_cpp_greedy": same,
    }
    lines = [
        f"# Python overhead ({a.case}, greedy state after {a.spinup:g} s, {a.steps} steps x {a.repetitions}, medians)",
        "",
        "| measure | value | target |",
        "|---|---|---|",
        f"| plant step, C++ loop (Simulator.advance) | {cpp * 1e6:.1f} us | |",
        f"| plant step, Simulator.step from Python | {py * 1e6:.1f} us | |",
        f"| Python overhead of Simulator.step | {100 * (py / cpp - 1):+.1f} % | <= 10 % |",
        f"| FarmEnv.step / plant step | {ev / cpp:.3f} | <= 1.2 |",
        f"| Python controller round trip (update_s) | {res['python_controller_round_trip_s'] * 1e6:.2f} us | <= 20 us |",
        f"| C++ greedy update_s | {res['cpp_greedy_update_s'] * 1e6:.2f} us | |",
        f"| Python greedy == C++ greedy (power, bit for bit) | {same} | True |",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    os.makedirs(a.out, exist_ok=True)
    for name, content in (("python_overhead.json", json.dumps(res, indent=2) + "\n"), ("python_overhead.md", text)):
        fd, tmp = tempfile.mkstemp(dir=a.out, prefix="." + name)
        with os.fdopen(fd, "w") as f:
            f.write(content)
        os.replace(tmp, os.path.join(a.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
