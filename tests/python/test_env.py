"""FarmEnv: the Gymnasium API contract (with or without gymnasium installed), determinism."""
import numpy as np
import pytest

import wflab
import wflab.env
from wflab.env import FarmEnv


def rollout(env, seed, steps=6):
    obs, info = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        out.append(obs)
        rewards.append(r)
    return np.array(out), np.array(rewards)


def test_the_api_contract(small_case):
    env = FarmEnv(small_case, episode_steps=4, control_period_steps=2)
    n = small_case.n_turbines
    assert env.action_space.shape == (2 * n,) and env.observation_space.shape == (4 * n,)
    obs, info = env.reset(seed=3)
    assert isinstance(info, dict) and obs.shape == (4 * n,) and obs.dtype == np.float64
    assert env.observation_space.contains(obs)
    for k in range(4):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        assert isinstance(reward, float) and reward > 0
        assert terminated is False
        assert truncated is (k == 3)
        assert info["time_s"] == 2.0 * (k + 1)
    # The reward is the mean farm power over the control period [MW].
    sim = env.simulator.copy()
    a = np.r_[np.full(n, 1.5), np.full(n, 5.0)]
    _, reward, *_ = env.step(a)
    p1, _ = sim.step(1.5, 5.0)
    p2, _ = sim.step(1.5, 5.0)
    assert reward == pytest.approx((p1.sum() + p2.sum()) / 2 * 1e-6, rel=1e-12)
    if not wflab.env.HAVE_GYMNASIUM:
        assert isinstance(env.action_space, wflab.env.Box)


def test_deterministic_for_a_seed(small_case):
    env = FarmEnv(small_case, initial_inputs="random")
    o1, r1 = rollout(env, seed=7)
    o2, r2 = rollout(FarmEnv(small_case, initial_inputs="random"), seed=7)
    assert np.array_equal(o1, o2) and np.array_equal(r1, r2)
    o3, _ = rollout(env, seed=8)
    assert not np.array_equal(o1, o3)


def test_actions_are_clipped_and_incremental_actions_accumulate(small_case):
    env = FarmEnv(small_case, action="incremental", max_delta_ct=0.1, max_delta_yaw_deg=1.0)
    n = small_case.n_turbines
    env.reset()
    for _ in range(3):
        obs, *_ = env.step(np.r_[np.full(n, 5.0), np.full(n, -5.0)])  # clipped to +0.1, -1 deg per step
    assert obs[2 * n:3 * n] == pytest.approx(np.full(n, 2.3))
    assert obs[3 * n:] == pytest.approx(np.full(n, -3.0))
    env = FarmEnv(small_case)
    env.reset()
    obs, *_ = env.step(np.r_[np.full(n, 9.0), np.full(n, 60.0)])
    assert obs[2 * n:3 * n] == pytest.approx(np.full(n, 2.5)) and obs[3 * n:] == pytest.approx(np.full(n, 30.0))


def test_episodes_start_from_the_start_state(small_case, tmp_path):
    sim = wflab.Simulator(small_case)
    sim.run(30)
    sim.save_state(str(tmp_path / "s.ckp"))
    for start in (sim, str(tmp_path / "s.ckp")):
        env = FarmEnv(small_case, start_state=start)
        obs, info = env.reset()
        assert info["time_s"] == 30.0
        env.step(env.action_space.sample())
        obs2, info2 = env.reset()
        assert info2["time_s"] == 30.0 and np.array_equal(obs, obs2)


def test_a_numerical_failure_terminates_the_episode(paper_case):
    env = FarmEnv(paper_case, bounds=(0.5, 10.0, -30.0, 30.0), episode_steps=2000)
    env.reset()
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(np.r_[np.full(9, 10.0), np.zeros(9)])
        if terminated:
            break
    assert terminated and reward == 0.0 and "numerical_error" in info


@pytest.mark.parametrize("kwargs, key", [
    ({"episode_steps": 0}, "episode_steps"),
    ({"control_period_steps": 1.5}, "control_period_steps"),
    ({"action": "relative"}, "action"),
    ({"initial_inputs": "best"}, "initial_inputs"),
    ({"bounds": (2.5, 0.5, -30, 30)}, "bounds"),
    ({"start_state": 5}, "start_state"),
])
def test_bad_arguments_are_config_errors(small_case, kwargs, key):
    with pytest.raises(wflab.ConfigError) as e:
        FarmEnv(small_case, **kwargs)
    assert e.value.key == key
    env = FarmEnv(small_case)
    env.reset()
    with pytest.raises(wflab.ConfigError) as e:
        env.step([1.0, 2.0])
    assert e.value.key == "action"
