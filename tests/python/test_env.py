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


def test_a_start_state_of_another_case_is_refused(small_case, paper_case):
    # Issue 26.5: FarmEnv(start_state=sim) took a simulator of another case.
    with pytest.raises(wflab.ConfigError) as e:
        FarmEnv(small_case, start_state=wflab.Simulator(paper_case))
    assert e.value.key == "start_state" and paper_case.name in e.value.value
    renamed = wflab.Case.from_dict({**small_case.to_dict(), "name": "another_name"})
    FarmEnv(small_case, start_state=wflab.Simulator(renamed))  # the same plant under another name


def test_the_first_sample_does_not_repeat_the_random_initial_inputs(small_case):
    # Issue 26.5: action_space was seeded with the episode's seed, so with initial_inputs="random"
    # its first sample() was the initial inputs again.
    n = small_case.n_turbines
    for seed in (0, 7, 123):
        env = FarmEnv(small_case, initial_inputs="random")
        obs, _ = env.reset(seed=seed)
        assert not np.allclose(env.action_space.sample(), obs[2 * n:])
        env2 = FarmEnv(small_case, initial_inputs="random")
        env2.reset(seed=seed)
        env.reset(seed=seed)
        assert np.array_equal(env.action_space.sample(), env2.action_space.sample())  # still seeded


@pytest.mark.parametrize("action", ["absolute", "incremental"])
def test_a_non_finite_action_is_refused_and_changes_nothing(small_case, action):
    # Issue 26.5: a NaN action in incremental mode poisoned every later step.
    n = small_case.n_turbines
    env = FarmEnv(small_case, action=action)
    obs0, _ = env.reset()
    bad = np.zeros(2 * n) if action == "incremental" else np.r_[np.full(n, 2.0), np.zeros(n)]
    bad[1] = np.nan
    with pytest.raises(wflab.ConfigError) as e:
        env.step(bad)
    assert e.value.key == "action[1]"
    good = np.zeros(2 * n) if action == "incremental" else np.r_[np.full(n, 2.0), np.zeros(n)]
    obs, reward, terminated, *_ = env.step(good)
    assert np.all(np.isfinite(obs)) and np.isfinite(reward) and not terminated
    assert np.array_equal(obs[2 * n:], obs0[2 * n:])


def test_info_has_the_same_keys_from_reset_and_step(small_case):
    # Issue 29.13: reset's info had farm_power_w, step's only time_s.
    env = FarmEnv(small_case, control_period_steps=2)
    _, info0 = env.reset()
    before = env.simulator.copy()
    _, _, _, _, info1 = env.step(env.action_space.sample())
    assert set(info0) == set(info1) == {"time_s", "farm_power_w", "numerical_error"}
    assert info1["numerical_error"] is None and info1["time_s"] == 2.0
    # The power of the last plant step: the same two steps with the inputs the env applied.
    ct, yaw = env.simulator.ct.copy(), env.simulator.yaw_deg.copy()
    before.step(ct=ct, yaw_deg=yaw)
    last, _ = before.step(ct=ct, yaw_deg=yaw)
    assert info1["farm_power_w"] == pytest.approx(last.sum(), rel=1e-12)
    assert info0["farm_power_w"] > 0


@pytest.mark.skipif(wflab.env.HAVE_GYMNASIUM, reason="gymnasium's own Box prints itself")
def test_the_box_without_gymnasium_prints_its_bounds_per_dimension(small_case):
    # Issue 29.13: Box(-30.0, 1000.0, (12,), float64) hid the per-dimension bounds.
    env = FarmEnv(small_case)
    r = repr(env.observation_space)
    assert r.startswith("Box([") and "(12,), float64)" in r, r
    low = np.array(eval(r[len("Box("):r.index("]") + 1]))
    assert np.array_equal(low, env.observation_space.low)
    assert repr(wflab.env.Box(np.zeros(3), np.ones(3))) == "Box(0.0, 1.0, (3,), float64)"


def test_farm_env_is_exported():
    assert wflab.FarmEnv is FarmEnv and "FarmEnv" in wflab.__all__
