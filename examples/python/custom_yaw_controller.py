#!/usr/bin/env python3
"""Your own controller in the loop: a perturb-and-observe yaw search on the first row.

Every `period` steps it compares the mean farm power of the last period with the one before,
keeps the yaw step if power rose and reverses it otherwise. The C++ harness clips its commands
to the bounds, times every call and compares the run with greedy from the same state.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/custom_yaw_controller.py --duration 3000
"""
import argparse
import os

import numpy as np

import wflab


class PerturbAndObserveYaw:
    def __init__(self, turbines=(0, 1, 2), step_deg=2.0, period=200):
        self.turbines = list(turbines)
        self.step_deg = step_deg
        self.period = period
        self.config = {"turbines": self.turbines, "step_deg": step_deg, "period": period}

    def reset(self, setup):
        self.n = setup.n_turbines
        self.yaw = np.zeros(self.n)
        self.direction = 1.0
        self.acc = 0.0
        self.count = 0
        self.last_mean = None

    def update(self, m):
        self.acc += m.total_power_w
        self.count += 1
        if self.count == self.period:
            mean = self.acc / self.count
            if self.last_mean is not None and mean < self.last_mean:
                self.direction = -self.direction
            self.last_mean = mean
            self.yaw[self.turbines] += self.direction * self.step_deg
            self.acc, self.count = 0.0, 0
        return 2.0, self.yaw


ap = argparse.ArgumentParser()
ap.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..", "cases", "paper_3x3.yaml"))
ap.add_argument("--spinup", type=float, default=1000.0, help="greedy spin-up from uniform flow [s]")
ap.add_argument("--duration", type=float, default=3000.0)
a = ap.parse_args()

case = wflab.Case.from_yaml(a.case)
start = wflab.Simulator(case)
start.run(a.spinup)  # greedy: C'_T 2, yaw 0
res = wflab.run_closed_loop(case, PerturbAndObserveYaw(), a.duration, state=start)
m = res.metrics
print(f"gain over greedy {m['gain_pct']:+.2f} % (mean over the last {m['final_window_steps']} steps); "
      f"final yaw of T1 {res.timeseries['yaw_1_deg'][-1]:.1f} deg; "
      f"median controller call {np.median(res.timeseries['update_s']) * 1e6:.1f} us")
