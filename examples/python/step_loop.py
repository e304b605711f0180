#!/usr/bin/env python3
"""Step the plant from Python and plot the farm power and the u field.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/step_loop.py --out /tmp/wflab_example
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
ap.add_argument("--steps", type=int, default=600)
ap.add_argument("--out", default=".")
a = ap.parse_args()

case = wflab.Case.from_yaml(a.case)
sim = wflab.Simulator(case)
t, p = [], []
for k in range(a.steps):
    yaw = 25.0 if k >= a.steps // 2 else 0.0  # yaw the first row halfway through
    power_w, rotor_u = sim.step(ct=2.0, yaw_deg=[yaw, yaw, yaw] + [0.0] * (case.n_turbines - 3))
    t.append(sim.time_s)
    p.append(power_w.sum() / 1e6)

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7))
ax1.plot(t, p)
ax1.set_xlabel("t [s]")
ax1.set_ylabel("farm power [MW]")
ax1.axvline(t[a.steps // 2], color="k", lw=0.5)
im = ax2.pcolormesh(sim.x_m, sim.y_m, sim.u.T, shading="auto", cmap="viridis")
fig.colorbar(im, ax=ax2, label="u [m/s]")
ax2.set_aspect("equal")
ax2.set_xlabel("x [m]")
ax2.set_ylabel("y [m]")
fig.tight_layout()
os.makedirs(a.out, exist_ok=True)
path = os.path.join(a.out, "step_loop.png")
fig.savefig(path, dpi=100)
print(f"{a.steps} steps, final farm power {p[-1]:.3f} MW, figure {path}")
