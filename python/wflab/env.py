"""A reinforcement-learning environment on wflab's plant, with the Gymnasium API.

    env = wflab.env.FarmEnv(wflab.Case.from_yaml("cases/paper_3x3.yaml"), start_state="greedy.ckp")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

When gymnasium is importable FarmEnv subclasses gymnasium.Env and its spaces are
gymnasium.spaces.Box; otherwise it has the same API with the small Box below (Gymnasium is not a
Debian 12 package). Observations and actions are float64 vectors in physical units:

    observation = [P_1..P_N [MW], U_1..U_N [m/s], C'_T 1..N, yaw_1..N [deg]]
                  (powers and rotor-mean u of the last plant step, the inputs applied)
    action      = [C'_T 1..N, yaw_1..N [deg]]               (action="absolute")
                  [ΔC'_T 1..N, Δyaw_1..N [deg]] per period   (action="incremental")

Actions are clipped to the bounds (the paper's: C'_T in [0.5, 2.5], yaw in [-30, 30] deg) and
held for `control_period_steps` plant steps; the reward is the mean farm power over them [MW].
An action with a NaN or infinite entry is refused (wflab.ConfigError) and changes nothing.
A numerical failure of the plant ends the episode (terminated, reward 0, info["numerical_error"]).

info, from reset() and step() alike: time_s (the plant's time [s]), farm_power_w (the farm power
of the last plant step [W]; at reset, of the start state with the initial inputs) and
numerical_error (None, or the message of the plant's numerical failure that ended the episode).
"""
import math

import numpy as np

from . import _wflab
from .errors import ConfigError, NumericalError

try:  # optional: Gymnasium is not a Debian 12 package
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
    HAVE_GYMNASIUM = True
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _spaces = None
    HAVE_GYMNASIUM = False


class Box:
    """A box in R^n with gymnasium.spaces.Box's attributes and methods (low, high, shape, dtype,
    sample(), contains(), seed()), used when gymnasium is not installed."""

    def __init__(self, low, high, dtype=np.float64, seed=None):
        self.low = np.asarray(low, dtype=dtype)
        self.high = np.asarray(high, dtype=dtype)
        if self.low.shape != self.high.shape:
            raise ValueError("Box: low and high must have the same shape")
        self.shape = self.low.shape
        self.dtype = np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        return self._rng.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        # As gymnasium's Box: one number where every dimension has the same bound, else the array.
        def bound(b):
            return str(b.flat[0]) if b.size and np.all(b == b.flat[0]) else np.array2string(b, separator=", ")
        return f"Box({bound(self.low)}, {bound(self.high)}, {self.shape}, {self.dtype})"


def _box(low, high):
    if HAVE_GYMNASIUM:
        return _spaces.Box(low=np.asarray(low, np.float64), high=np.asarray(high, np.float64), dtype=np.float64)
    return Box(low, high)


_Base = _gym.Env if HAVE_GYMNASIUM else object


def _same_case(a, b):
    """Equal cases up to their names (a renamed copy of a case is the same plant)."""
    da, db = a.to_dict(), b.to_dict()
    da.pop("name", None)
    db.pop("name", None)
    return da == db


class FarmEnv(_Base):
    """The plant of `case` as an episodic control task (see the module docstring).

    case: a wflab.Case. episode_steps: actions per episode (truncated after them).
    control_period_steps: plant steps per action (>= 1). action: "absolute" or "incremental";
    max_delta_ct, max_delta_yaw_deg: the incremental action's bounds per period.
    start_state: where every episode starts: None (uniform flow), a checkpoint path, or a
        wflab.Simulator of this case (copied). initial_inputs: "greedy" (C'_T 2, yaw 0) or
        "random" (drawn from the bounds with the episode's seed); the inputs held before the
        first action. reset(seed) also seeds action_space, from another stream of that seed.
    bounds: (ct_min, ct_max, yaw_min_deg, yaw_max_deg).
    """

    metadata = {"render_modes": []}

    def __init__(self, case, episode_steps=200, control_period_steps=1, action="absolute",
                 max_delta_ct=0.1, max_delta_yaw_deg=1.0, start_state=None, initial_inputs="greedy",
                 bounds=(0.5, 2.5, -30.0, 30.0)):
        problems = []
        if not isinstance(episode_steps, (int, np.integer)) or episode_steps < 1:
            problems.append({"key": "episode_steps", "value": repr(episode_steps), "allowed": "an integer >= 1"})
        if not isinstance(control_period_steps, (int, np.integer)) or control_period_steps < 1:
            problems.append({"key": "control_period_steps", "value": repr(control_period_steps),
                             "allowed": "an integer >= 1 (plant steps per action)"})
        if action not in ("absolute", "incremental"):
            problems.append({"key": "action", "value": repr(action), "allowed": "'absolute' or 'incremental'"})
        if initial_inputs not in ("greedy", "random"):
            problems.append({"key": "initial_inputs", "value": repr(initial_inputs), "allowed": "'greedy' or 'random'"})
        if not (max_delta_ct > 0 and max_delta_yaw_deg > 0):
            problems.append({"key": "max_delta_ct/max_delta_yaw_deg", "value": f"{max_delta_ct}/{max_delta_yaw_deg}",
                             "allowed": "positive numbers"})
        ct_min, ct_max, yaw_min, yaw_max = (float(b) for b in bounds)
        if not (0 <= ct_min < ct_max <= 10 and -90 < yaw_min < yaw_max < 90):
            problems.append({"key": "bounds", "value": repr(bounds),
                             "allowed": "(ct_min, ct_max, yaw_min_deg, yaw_max_deg), 0 <= ct_min < ct_max <= 10, "
                                        "-90 < yaw_min < yaw_max < 90"})
        if problems:
            raise ConfigError("; ".join(f"{p['key']} = {p['value']}: {p['allowed']}" for p in problems), problems)
        self.case = case
        self.n = case.n_turbines
        if self.n < 1:
            raise ConfigError("case: a case with at least one turbine", [{"key": "case", "value": case.name,
                                                                        "allowed": "a case with at least one turbine"}])
        self.episode_steps = int(episode_steps)
        self.control_period_steps = int(control_period_steps)
        self.incremental = action == "incremental"
        self.initial_inputs = initial_inputs
        n = self.n
        self._lo = np.concatenate([np.full(n, ct_min), np.full(n, yaw_min)])
        self._hi = np.concatenate([np.full(n, ct_max), np.full(n, yaw_max)])
        if self.incremental:
            d = np.concatenate([np.full(n, float(max_delta_ct)), np.full(n, float(max_delta_yaw_deg))])
            self.action_space = _box(-d, d)
        else:
            self.action_space = _box(self._lo, self._hi)
        u_max = 3.0 * case.u_inf_ms  # the plant's divergence bound (WindFarmModel::kDivergenceSpeedFactor)
        p_max = 1e3  # MW: far above any turbine of this model
        self.observation_space = _box(
            np.concatenate([np.zeros(n), np.full(n, -u_max), np.full(n, ct_min), np.full(n, yaw_min)]),
            np.concatenate([np.full(n, p_max), np.full(n, u_max), np.full(n, ct_max), np.full(n, yaw_max)]))
        if isinstance(start_state, str):
            self._start = _wflab.Simulator.load_state(case, start_state)
        elif isinstance(start_state, _wflab.Simulator):
            if not _same_case(start_state.case, case):
                raise ConfigError(f"start_state = a Simulator of case '{start_state.case.name}': a Simulator of this "
                                  f"case ('{case.name}'; the same domain, inflow, turbines and solver)",
                                  [{"key": "start_state", "value": f"a Simulator of case '{start_state.case.name}'",
                                    "allowed": f"a Simulator of this case ('{case.name}')"}])
            self._start = start_state.copy()
        elif start_state is None:
            self._start = _wflab.Simulator(case)
        else:
            raise ConfigError(f"start_state = {start_state!r}: None, a checkpoint path or a Simulator",
                              [{"key": "start_state", "value": repr(start_state),
                                "allowed": "None, a checkpoint path or a Simulator"}])
        self._sim = None
        self._q = np.empty(2 * n)
        self._ct, self._yaw = self._q[:n], self._q[n:]  # views: the commands handed to the plant
        self._da = np.empty(2 * n)
        self._last_obs = np.zeros(4 * n)
        self._last_power_w = 0.0
        self._k = 0
        self.np_random = np.random.default_rng()

    def _observe(self, power_w, rotor_u):
        return np.concatenate((power_w * 1e-6, rotor_u, self._q))

    def reset(self, seed=None, options=None):
        """Starts an episode at start_state; returns (observation, info). `seed` seeds the
        episode's random draws (initial_inputs="random") and action_space.sample()."""
        if HAVE_GYMNASIUM:
            super().reset(seed=seed)
        elif seed is not None:
            self.np_random = np.random.default_rng(seed)
        if seed is not None:
            # Not the episode's own stream: with initial_inputs="random" the first sample() would
            # repeat the initial inputs.
            self.action_space.seed(int(np.random.SeedSequence([int(seed), 1]).generate_state(1)[0]))
        self._sim = self._start.copy()
        n = self.n
        if self.initial_inputs == "random":
            self._q[:] = self.np_random.uniform(self._lo, self._hi)
        else:
            self._q[:n] = np.clip(2.0, self._lo[:n], self._hi[:n])
            self._q[n:] = np.clip(0.0, self._lo[n:], self._hi[n:])
        self._k = 0
        power_w, rotor_u = self._sim.outputs(self._ct, self._yaw)
        self._last_obs = self._observe(power_w, rotor_u)
        self._last_power_w = math.fsum(power_w)
        return self._last_obs.copy(), self._info(None)

    def _info(self, numerical_error):
        return {"time_s": self._sim.time_s, "farm_power_w": self._last_power_w, "numerical_error": numerical_error}

    def step(self, action):
        """Applies `action` (clipped to the bounds) for control_period_steps plant steps; returns
        (observation, reward [MW], terminated, truncated, info)."""
        if self._sim is None:
            raise RuntimeError("FarmEnv.step() before reset()")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2 * self.n,):
            raise ConfigError(f"action: shape {a.shape}, expected ({2 * self.n},)",
                              [{"key": "action", "value": f"shape {a.shape}", "allowed": f"shape ({2 * self.n},)"}])
        if not np.all(np.isfinite(a)):
            bad = [int(i) for i in np.flatnonzero(~np.isfinite(a))]
            raise ConfigError(f"action: non-finite entries at {bad}: finite numbers only (the action changes nothing)",
                              [{"key": f"action[{bad[0]}]", "value": repr(float(a[bad[0]])), "allowed": "a finite number"}])
        q = self._q
        if self.incremental:  # np.minimum/maximum with out=: a fifth of np.clip's time on short vectors
            d = np.minimum(np.maximum(a, self.action_space.low, out=self._da), self.action_space.high, out=self._da)
            q += d
        else:
            q[:] = a
        np.minimum(np.maximum(q, self._lo, out=q), self._hi, out=q)
        n = self.n
        ct, yaw = self._ct, self._yaw
        step = self._sim.step
        try:
            if self.control_period_steps == 1:
                power_w, rotor_u = step(ct, yaw)
                last = total = math.fsum(power_w)
            else:
                total = 0.0
                for _ in range(self.control_period_steps):
                    power_w, rotor_u = step(ct, yaw)
                    last = math.fsum(power_w)
                    total += last
                total /= self.control_period_steps
        except NumericalError as e:
            self._k += 1
            return self._last_obs.copy(), 0.0, True, False, self._info(str(e))
        self._k += 1
        obs = self._observe(power_w, rotor_u)
        self._last_obs = obs
        self._last_power_w = last
        return obs, total * 1e-6, False, self._k >= self.episode_steps, self._info(None)

    @property
    def simulator(self):
        """The episode's Simulator (its u, v fields, time_s); None before reset()."""
        return self._sim

    def render(self):
        return None

    def close(self):
        self._sim = None
