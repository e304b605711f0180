#!/usr/bin/env python3
"""A random agent in wflab.env.FarmEnv (the Gymnasium API; gymnasium itself is optional).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_agent.py --episodes 2 --steps 100
"""
import argparse
import os

import numpy as np

import wflab
from wflab.env import FarmEnv

ap = argparse.ArgumentParser()
ap.add_argument("--case", default=os.path.join(os.path.dirname(__file__), "..", "..", "cases", "paper_3x3.yaml"))
ap.add_argument("--episodes", type=int, default=3)
ap.add_argument("--steps", type=int, default=200)
ap.add_argument("--seed", type=int, default=0)
a = ap.parse_args()

case = wflab.Case.from_yaml(a.case)
start = wflab.Simulator(case)
start.run(500)  # a developed greedy flow to start every episode from
env = FarmEnv(case, episode_steps=a.steps, control_period_steps=5, action="incremental", start_state=start)
for ep in range(a.episodes):
    obs, info = env.reset(seed=a.seed + ep)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        done = terminated or truncated
    n = case.n_turbines
    print(f"episode {ep}: mean reward {total / a.steps:.3f} MW, final yaw of T1 {obs[3 * n]:+.1f} deg, t = {info['time_s']:.0f} s")
