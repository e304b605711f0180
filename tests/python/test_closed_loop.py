"""The closed loop from Python goes through the C++ harness: a Python controller is one more
controller (same bounds, timing, metrics), built-in ones equal the CLI's runs."""
import json
import os
import traceback

import numpy as np
import pytest

import wflab
from conftest import read_csv, repo, run_cli

TIMING = ("update_s",)


class PyGreedy:
    def __init__(self):
        self.calls = []

    def reset(self, setup):
        self.setup = setup

    def update(self, m):
        self.calls.append((m.k, m.t_s, m.power_w.copy(), m.ct.copy(), m.yaw_deg.copy(), m.total_power_w))
        return 2.0, 0.0


def same_columns(a, b, skip=TIMING):
    assert list(a) == list(b)
    for name in a:
        if name not in skip:
            assert np.array_equal(a[name], b[name]), name


def test_a_python_greedy_equals_the_built_in_greedy(paper_case):
    spun = wflab.Simulator(paper_case)
    spun.run(200)
    ctrl = PyGreedy()
    py = wflab.run_closed_loop(paper_case, ctrl, 60, state=spun)
    cpp = wflab.run_closed_loop(paper_case, "greedy", 60, state=spun)
    same_columns(py.timeseries, cpp.timeseries)
    assert py.metrics["gain_pct"] == 0.0 == cpp.metrics["gain_pct"]
    assert py.summary["controller"]["name"] == "python:PyGreedy"
    # What the controller saw: call k gets the powers of step k-1 and the inputs applied during it.
    assert ctrl.setup.n_turbines == 9 and ctrl.setup.ct_max == 2.5 and ctrl.setup.yaw_max_deg == pytest.approx(30.0)
    assert len(ctrl.calls) == 60
    p_cols = np.stack([py.timeseries[f"P_{t}_W"] for t in range(1, 10)], axis=1)
    for k, t_s, power, ct, yaw, total in ctrl.calls[1:]:
        assert t_s == 200.0 + k
        assert np.array_equal(power, p_cols[k - 1])
        assert total == pytest.approx(power.sum(), rel=1e-15)
        assert np.all(ct == 2.0) and np.all(yaw == 0.0)
    assert np.array_equal(py.final.u, cpp.final.u)
    assert py.final.time_s == 260.0


def test_commands_are_clipped_to_the_bounds_and_counted(small_case):
    class Wild:
        def reset(self, setup):
            pass

        def update(self, m):
            return [5.0, 0.1, 2.0], [40.0, -50.0, 0.0]

    r = wflab.run_closed_loop(small_case, Wild(), 5, compare_greedy=False)
    assert np.all(r.timeseries["CT_1"] == 2.5) and np.all(r.timeseries["CT_2"] == 0.5)
    assert np.all(r.timeseries["yaw_1_deg"] == pytest.approx(30.0)) and np.all(r.timeseries["yaw_2_deg"] == pytest.approx(-30.0))
    assert r.summary["bounds"]["violations_ct"] == 10 and r.summary["bounds"]["violations_yaw"] == 10
    assert r.metrics is None


def test_a_raising_controller_stops_the_run_with_its_traceback_and_writes_nothing(small_case, tmp_path):
    class Broken:
        def reset(self, setup):
            pass

        def update(self, m):
            if m.k == 3:
                raise_here(m.k)
            return 2.0, 0.0

    def raise_here(k):
        raise KeyError(f"controller failed at call {k}")

    out = tmp_path / "out"
    with pytest.raises(KeyError) as e:
        wflab.run_closed_loop(small_case, Broken(), 10, out=str(out))
    assert "call 3" in str(e.value)
    names = [f.name for f in traceback.extract_tb(e.value.__traceback__)]
    assert "raise_here" in names and "update" in names
    assert not any((out / f).exists() for f in ("timeseries.csv", "summary.json", "fields.csv"))


def test_a_controller_returning_garbage_is_named(small_case):
    class Garbage:
        def update(self, m):
            return "full power"

    with pytest.raises(wflab.ConfigError) as e:
        wflab.run_closed_loop(small_case, Garbage(), 3)
    assert "Garbage" in e.value.key


def test_the_flow_estimate_reaches_a_controller_that_asks(small_case):
    class Looker:
        needs_flow_estimate = True

        def reset(self, setup):
            self.seen = []

        def update(self, m):
            self.seen.append((m.t_s, m.flow.time_s, m.flow.u.copy()))
            return 2.0, 0.0

    c = Looker()
    r = wflab.run_closed_loop(small_case, c, 4, compare_greedy=False)
    sim = wflab.Simulator(small_case)
    for t_s, flow_t, u in c.seen:
        assert flow_t == t_s == sim.time_s
        assert np.array_equal(u, sim.u)  # the state at the call: a perfect estimate
        sim.step(2.0, 0.0)
    assert np.array_equal(r.final.u, sim.u)


def test_built_in_sfo_from_python_equals_the_cli(paper_case, tmp_path):
    spun = wflab.Simulator(paper_case)
    spun.run(100)
    spun.save_state(str(tmp_path / "spun.ckp"))
    assert run_cli("run", "--case", repo("cases", "paper_3x3.yaml"), "--controller", "sfo", "--set", "step_yaw_deg=20",
                   "--duration", 30, "--load-state", tmp_path / "spun.ckp", "--out", tmp_path / "cli", "--quiet")[0] == 0
    cli = read_csv(tmp_path / "cli" / "timeseries.csv")
    py = wflab.run_closed_loop(paper_case, "sfo", 30, settings={"step_yaw_deg": 20}, state=str(tmp_path / "spun.ckp"),
                               out=str(tmp_path / "py"))
    same_columns(py.timeseries, cli)
    same_columns(read_csv(tmp_path / "py" / "timeseries.csv"), cli)
    with open(tmp_path / "cli" / "summary.json") as f:
        cli_summary = json.load(f)
    for key in ("final", "bounds"):
        assert py.summary[key] == cli_summary[key]
    assert py.summary["metrics"]["gain_pct"] == cli_summary["metrics"]["gain_pct"]
    assert py.summary["controller"]["config"] == cli_summary["controller"]["config"]
    assert os.path.exists(tmp_path / "py" / "fields.csv")


@pytest.mark.parametrize("kwargs, key", [
    ({"controller": "sfoo"}, "controller"),
    ({"controller": "sfo", "settings": {"step_ctt": 0.3}}, "sfo.step_ctt"),
    ({"controller": "sfo", "settings": {"step_ct": -1}}, "sfo.step_ct"),
    ({"controller": "greedy", "duration_s": 0}, "duration_s"),
    ({"controller": "greedy", "state": 3}, "state"),
    ({"controller": "greedy", "state": "/no/such.ckp"}, "state"),
    ({"controller": "greedy", "estimator": "oracle"}, "estimator"),
    ({"controller": object()}, "controller"),
])
def test_bad_closed_loop_arguments_are_config_errors(small_case, kwargs, key):
    args = {"duration_s": 5, **kwargs}
    with pytest.raises(wflab.ConfigError) as e:
        wflab.run_closed_loop(small_case, **args)
    assert key in [i["key"] for i in e.value.issues] or e.value.key.startswith(key), e.value.issues


def test_measurements_a_controller_keeps_stay_valid_after_the_run(small_case):
    # Issue 26.1: measurements.power_w, ct, yaw_deg were views, with no owner, of buffers of an
    # adapter destroyed when the run returned, refilled at every call: a controller keeping
    # them saw every entry change and, after the run, read freed memory.
    class Keeper:
        def reset(self, setup):
            self.kept = []

        def update(self, m):
            self.kept.append((m.power_w, m.ct, m.yaw_deg))
            return 1.0 + 0.1 * (m.k % 3), 5.0 * (m.k % 2)

    ctrl = Keeper()
    res = wflab.run_closed_loop(small_case, ctrl, 12, compare_greedy=False)
    del res.final
    import gc
    gc.collect()
    p_cols = np.stack([res.timeseries[f"P_{t}_W"] for t in range(1, 4)], axis=1)
    ct_cols = np.stack([res.timeseries[f"CT_{t}"] for t in range(1, 4)], axis=1)
    yaw_cols = np.stack([res.timeseries[f"yaw_{t}_deg"] for t in range(1, 4)], axis=1)
    for k, (power, ct, yaw) in enumerate(ctrl.kept[1:], start=1):
        assert not power.flags.writeable
        assert np.array_equal(power, p_cols[k - 1]), k  # call k: the powers of step k-1
        assert np.array_equal(ct, ct_cols[k - 1]) and np.array_equal(yaw, yaw_cols[k - 1]), k
    for a in ctrl.kept[0]:
        assert a.base is None and a.flags.owndata


def test_a_trip_from_python_holds_the_plants_ct_at_zero_for_its_interval(small_case):
    # Issue 23.5: the plant's C'_T of the tripped turbine is 0 over [from_s, to_s) of the run, the
    # greedy baseline trips too, and summary["faults"] says when.
    res = wflab.run_closed_loop(small_case, "greedy", 10,
                                faults=[{"type": "trip", "turbine": 2, "from_s": 3, "to_s": 7}])
    ct2 = res.timeseries["CT_2"]
    t = res.timeseries["t_s"] - res.timeseries["t_s"][0]  # row k: the step that starts at k dt
    assert np.all(ct2[(t >= 3) & (t < 7)] == 0.0) and np.all(ct2[(t < 3) | (t >= 7)] == 2.0)
    assert np.all(res.timeseries["P_2_W"][(t >= 3) & (t < 7)] == 0.0)
    assert res.summary["faults"][0]["type"] == "trip" and res.summary["faults"][0]["steps_active"] == 4
    assert res.metrics["gain_pct"] == 0.0  # greedy against a greedy baseline that tripped the same
