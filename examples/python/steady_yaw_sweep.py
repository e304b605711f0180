#!/usr/bin/env python3
"""A steady yaw sweep with exact gradients (FLORIS-style API): farm power against the first
turbine's yaw, with dP/dyaw from SFO's steady sensitivity drawn as tangents.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/steady_yaw_sweep.py --out /tmp/wflab_example
"""
import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import wflab

ap = argparse.ArgumentParser()
ap.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..", "cases", "paper_3x3.yaml"))
ap.add_argument("--yaws", type=int, default=13, help="number of yaw angles in [-30, 30] deg")
ap.add_argument("--out", default=".")
a = ap.parse_args()

case = wflab.Case.from_yaml(a.case)
farm = wflab.SteadyFarm(case)
yaws = np.linspace(-30, 30, a.yaws)
powers, slopes = [], []
for y in yaws:
    farm.set(ct=2.0, yaw_deg=[y] + [0.0] * (case.n_turbines - 1))
    rep = farm.run()
    powers.append(farm.get_farm_power() / 1e6)
    slopes.append(farm.get_gradient()["yaw_deg"][0] / 1e6)
    print(f"yaw_1 {y:+6.1f} deg: {powers[-1]:.4f} MW, dP/dyaw_1 {slopes[-1] * 1e3:+8.3f} kW/deg "
          f"({rep['newton_iterations']} Newton iterations, residual {rep['residual']:.1e})")

fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(yaws, powers, "o-", label="steady farm power")
half = (yaws[1] - yaws[0]) / 2.5
for y, p, s in zip(yaws, powers, slopes):
    ax.plot([y - half, y + half], [p - s * half, p + s * half], "r-", lw=1.5)
ax.plot([], [], "r-", label="exact gradient (tangent)")
ax.set_xlabel("yaw of T1 [deg]")
ax.set_ylabel("farm power [MW]")
ax.legend()
fig.tight_layout()
os.makedirs(a.out, exist_ok=True)
path = os.path.join(a.out, "steady_yaw_sweep.png")
fig.savefig(path, dpi=100)
best = int(np.argmax(powers))
print(f"best yaw of T1 on this grid: {yaws[best]:+.1f} deg ({powers[best]:.4f} MW); figure {path}")
