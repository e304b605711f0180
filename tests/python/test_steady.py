"""SteadyFarm: the Newton steady state against long time stepping, and its exact gradient
against central differences of steady powers."""
import numpy as np
import pytest

import wflab
from conftest import small_case_dict

CT = [2.0, 1.7, 1.4]
YAW = [8.0, -5.0, 3.0]


@pytest.fixture(scope="module")
def case():
    # A longer time step only reaches the same steady state in fewer steps (F_ss has no time term).
    return wflab.Case.from_dict(small_case_dict(dt_s=5.0))


@pytest.fixture(scope="module")
def farm(case):
    f = wflab.SteadyFarm(case)
    f.set(ct=CT, yaw_deg=YAW)
    f.run()
    return f


def steady_power(case, ct, yaw):
    f = wflab.SteadyFarm(case)
    f.set(ct=ct, yaw_deg=yaw)
    rep = f.run(rel_tol=1e-13)
    assert rep["converged"]
    return f.get_farm_power()


def test_newton_steady_state_equals_long_time_stepping(case, farm):
    sim = wflab.Simulator(case)
    cols = sim.run(20000, inputs=(CT, YAW))  # 4000 steps of 5 s with the inputs held
    p = cols["P_total_W"]
    assert abs(p[-1] - p[-2]) < 1e-9 * p[-1]  # the time stepping has settled
    assert p[-1] == pytest.approx(farm.get_farm_power(), rel=1e-8)
    assert farm.get_turbine_powers() == pytest.approx(
        np.array([cols[f"P_{t}_W"][-1] for t in (1, 2, 3)]), rel=1e-8)


def test_gradient_matches_central_differences_of_steady_powers(case, farm):
    g = farm.get_gradient()
    for t in range(3):
        h = 1e-4
        up, dn = list(CT), list(CT)
        up[t] += h
        dn[t] -= h
        fd = (steady_power(case, up, YAW) - steady_power(case, dn, YAW)) / (2 * h)
        assert g["ct"][t] == pytest.approx(fd, rel=1e-6, abs=1e-6 * abs(farm.get_farm_power()) * 1e-3)
        h = 1e-3  # degrees
        up, dn = list(YAW), list(YAW)
        up[t] += h
        dn[t] -= h
        fd = (steady_power(case, CT, up) - steady_power(case, CT, dn)) / (2 * h)
        assert g["yaw_deg"][t] == pytest.approx(fd, rel=1e-6, abs=1e-6 * abs(farm.get_farm_power()) * 1e-3)


def test_jacobian_and_gradient_agree(farm):
    j = farm.get_jacobian()
    g = farm.get_gradient()
    assert j.shape == (3, 6)
    assert j.sum(axis=0)[:3] == pytest.approx(g["ct"], rel=1e-9)
    assert j.sum(axis=0)[3:] == pytest.approx(g["yaw_deg"], rel=1e-9)


def test_results_need_a_run_after_set(case):
    f = wflab.SteadyFarm(case)
    with pytest.raises(RuntimeError):
        f.get_farm_power()
    f.set(ct=1.5)  # (all at C'_T = 2 the middle rotor's flow reverses and runs away in time, near 9400 s)
    rep = f.run()
    assert rep["converged"] and rep["residual"] < 1e-12
    f.set(yaw_deg=[10.0, 0.0, 0.0])
    with pytest.raises(RuntimeError):
        f.get_gradient()
    assert list(f.ct) == [1.5, 1.5, 1.5] and f.yaw_deg[0] == pytest.approx(10.0)


def test_bad_inputs_are_config_errors(case):
    f = wflab.SteadyFarm(case)
    with pytest.raises(wflab.ConfigError) as e:
        f.set(ct=[2.0, 2.0])
    assert e.value.key == "ct"
    with pytest.raises(wflab.ConfigError) as e:
        f.set(yaw_deg=[0.0, 95.0, 0.0])
    assert e.value.key == "yaw_deg[1]" and e.value.value == "95"


def test_a_tolerance_that_cannot_be_reached_is_refused(case):
    # Issue 26.5: rel_tol=0 ran 40 000 time steps (uninterruptible) before failing.
    f = wflab.SteadyFarm(case)
    for bad in (0.0, -1e-9, float("nan"), 1.0):
        with pytest.raises(wflab.ConfigError) as e:
            f.run(rel_tol=bad)
        assert e.value.key == "rel_tol"
    with pytest.raises(wflab.ConfigError) as e:
        f.run(max_time_steps=-1)
    assert e.value.key == "max_time_steps"
    assert f.simulator.step_count == 0


def test_one_linearization_serves_until_the_inputs_or_the_state_change(case):
    # get_gradient()/get_jacobian() linearize once per solution (issue 26.5: on every call), and
    # a new set() + run() linearizes again: the results are a fresh farm's, never stale.
    f = wflab.SteadyFarm(case)
    f.set(ct=CT, yaw_deg=YAW)
    f.run()
    g1, j1 = f.get_gradient(), f.get_jacobian()
    g2, j2 = f.get_gradient(), f.get_jacobian()
    assert np.array_equal(g1["ct"], g2["ct"]) and np.array_equal(g1["yaw_deg"], g2["yaw_deg"])
    assert np.array_equal(j1, j2)
    f.set(yaw_deg=[4.0, -2.0, 1.0])
    f.run()
    fresh = wflab.SteadyFarm(case)
    fresh.set(ct=CT, yaw_deg=[4.0, -2.0, 1.0])
    fresh.run()
    assert not np.allclose(f.get_gradient()["yaw_deg"], g1["yaw_deg"])
    assert np.allclose(f.get_gradient()["yaw_deg"], fresh.get_gradient()["yaw_deg"], rtol=1e-6, atol=1e-3)
    assert np.allclose(f.get_jacobian(), fresh.get_jacobian(), rtol=1e-6, atol=1e-3)
