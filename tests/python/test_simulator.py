"""The plant from Python against the CLI (bit for bit), and against physical facts."""
import os
import threading

import numpy as np
import pytest

import wflab
from conftest import read_csv, repo, run_cli


def step_columns(sim, steps, ct, yaw_deg):
    """timeseries.csv's turbine columns from Simulator.step."""
    p, u = [], []
    for _ in range(steps):
        pw, uu = sim.step(ct, yaw_deg)
        p.append(pw)
        u.append(uu)
    return np.array(p), np.array(u)


def test_100_steps_from_uniform_flow_equal_the_cli_bit_for_bit(paper_case, tmp_path):
    code, out = run_cli("run", "--case", repo("cases", "paper_3x3.yaml"), "--duration", 100, "--ct", "2,1.5,2,2,2,2,1,2,2",
                        "--yaw", "10,0,-5,0,0,0,0,0,0", "--out", tmp_path / "cli", "--quiet")
    assert code == 0, out
    cli = read_csv(tmp_path / "cli" / "timeseries.csv")
    sim = wflab.Simulator(paper_case)
    ct = [2, 1.5, 2, 2, 2, 2, 1, 2, 2]
    yaw = [10, 0, -5, 0, 0, 0, 0, 0, 0]
    p, u = step_columns(sim, 100, ct, yaw)
    for t in range(9):
        # Same operations in the same order (WindFarmModel::step): equal, not close.
        assert np.array_equal(p[:, t], cli[f"P_{t + 1}_W"])
        assert np.array_equal(u[:, t], cli[f"U_{t + 1}_ms"])
    assert sim.time_s == 100.0 and sim.step_count == 100
    fields = read_csv(tmp_path / "cli" / "fields.csv")
    assert np.array_equal(sim.u.ravel(), fields["u_ms"])  # i outer, j inner in both
    assert np.array_equal(sim.v.ravel(), fields["v_ms"])
    assert np.array_equal(np.repeat(sim.x_m, paper_case.ny), fields["x_m"])
    assert np.array_equal(np.tile(sim.y_m, paper_case.nx), fields["y_m"])


def test_run_equals_the_cli_with_the_same_schedule(paper_case, tmp_path):
    sched = tmp_path / "inputs.csv"
    header = "t_s," + ",".join(f"CT_{t}" for t in range(1, 10)) + "," + ",".join(f"yaw_{t}_deg" for t in range(1, 10))
    sched.write_text(header + "\n0," + ",".join(["2"] * 9) + "," + ",".join(["0"] * 9) + "\n"
                     "20," + ",".join(["1.5"] * 9) + ",20," + ",".join(["0"] * 8) + "\n")
    assert run_cli("run", "--case", repo("cases", "paper_3x3.yaml"), "--duration", 40, "--inputs", sched,
                   "--out", tmp_path / "cli", "--quiet")[0] == 0
    cli = read_csv(tmp_path / "cli" / "timeseries.csv")
    for inputs in (str(sched), {"t_s": [0, 20], "ct": [[2] * 9, [1.5] * 9], "yaw_deg": [[0] * 9, [20] + [0] * 8]}):
        cols = wflab.Simulator(paper_case).run(40, inputs=inputs)
        assert list(cols) == list(cli)
        for name in cli:
            if name != "update_s":
                assert np.array_equal(cols[name], cli[name]), name


def test_a_saved_state_loads_in_the_cli_and_the_other_way_round(paper_case, tmp_path):
    a = wflab.Simulator(paper_case)
    step_columns(a, 30, 2.0, 0.0)
    a.save_state(str(tmp_path / "py.ckp"))
    # Python -> CLI: the CLI continues from the Python state exactly as Python does.
    assert run_cli("run", "--case", repo("cases", "paper_3x3.yaml"), "--duration", 20, "--load-state", tmp_path / "py.ckp",
                   "--yaw", 15, "--out", tmp_path / "cont", "--save-state", tmp_path / "cli.ckp", "--quiet")[0] == 0
    cli = read_csv(tmp_path / "cont" / "timeseries.csv")
    p, _ = step_columns(a, 20, 2.0, 15.0)
    # TurbineOutputs::total_power's sum, left to right from 0 (numpy's pairwise sum rounds otherwise):
    # the same operations in the same order, so bit for bit.
    assert np.array_equal([sum(row.tolist()) for row in p], cli["P_total_W"])
    for t in range(9):
        assert np.array_equal(p[:, t], cli[f"P_{t + 1}_W"])
    assert np.array_equal(cli["t_s"], np.arange(31.0, 51.0))
    # CLI -> Python: the CLI's checkpoint is the state Python reached.
    b = wflab.Simulator.load_state(paper_case, str(tmp_path / "cli.ckp"))
    assert b.time_s == a.time_s == 50.0 and b.step_count == 50
    assert np.array_equal(b.u, a.u) and np.array_equal(b.v, a.v) and np.array_equal(b.p, a.p)
    assert np.array_equal(b.step(1.0, 0.0)[0], a.step(1.0, 0.0)[0])


def test_load_state_refuses_another_case(paper_case, small_case, tmp_path):
    wflab.Simulator(small_case).save_state(str(tmp_path / "s.ckp"))
    with pytest.raises(wflab.ConfigError) as e:
        wflab.Simulator.load_state(paper_case, str(tmp_path / "s.ckp"))
    assert e.value.key == "path" and e.value.value == str(tmp_path / "s.ckp")


def test_copy_is_independent(small_case):
    a = wflab.Simulator(small_case)
    a.step(2.0, 0.0)
    b = a.copy()
    pa, _ = a.step(1.0, 10.0)
    pb, _ = b.step(1.0, 10.0)
    assert np.array_equal(pa, pb)
    a.step(2.0, 0.0)
    assert a.time_s == 3.0 and b.time_s == 2.0
    assert not np.array_equal(a.u, b.u)


def test_free_stream_is_preserved_with_no_turbines():
    case = wflab.Case.from_yaml(repo("cases", "no_turbines.yaml"))
    sim = wflab.Simulator(case)
    assert case.n_turbines == 0
    for _ in range(50):
        sim.step([], [])
    # Interior and boundary values alike: nothing disturbs a uniform flow (spec §5.1).
    assert np.abs(sim.u - case.u_inf_ms).max() < 1e-10
    assert np.abs(sim.v).max() < 1e-10


def test_fields_are_read_only_arrays_with_the_documented_shape(paper_case):
    sim = wflab.Simulator(paper_case)
    sim.step(2.0, 0.0)
    u = sim.u
    assert u.shape == (paper_case.nx, paper_case.ny) and not u.flags.writeable
    with pytest.raises(ValueError):
        u[3, 3] = 0.0
    # Index [i-1, j-1] is the spec's u[i][j]: the inflow column i = 1 holds u_inf.
    assert np.all(u[0, :] == paper_case.u_inf_ms)
    assert sim.x_m[0] == 0.0 and sim.x_m[-1] == pytest.approx(paper_case.length_x_m)
    assert sim.y_m[-1] == pytest.approx(paper_case.length_y_m)


def test_a_numerical_failure_carries_step_time_and_cell(paper_case):
    sim = wflab.Simulator(paper_case)
    # C'_T = 10 reverses the flow through the rotors, which then runs away (as in tests/cli).
    with pytest.raises(wflab.NumericalError) as e:
        sim.run(1000, inputs=(10.0, 0.0))
    err = e.value
    assert 100 < err.step < 1000
    assert err.time_s == float(err.step)
    assert "u[" in err.where
    assert sim.time_s == 0.0  # a failed run leaves the simulator where it was
    with pytest.raises(wflab.NumericalError) as e2:
        for _ in range(1000):
            sim.step(10.0, 0.0)
    assert e2.value.step == err.step and e2.value.where == err.where
    assert sim.step_count == err.step - 1  # the failed step left the state unchanged


@pytest.mark.parametrize("kwargs, key", [
    ({"ct": [2.0, 2.0]}, "ct"),
    ({"ct": 11.0}, "ct[0]"),
    ({"yaw_deg": 95.0}, "yaw_deg[0]"),
    ({"ct": "two"}, "ct"),
    ({"ct": float("nan")}, "ct[0]"),
])
def test_bad_step_inputs_are_config_errors_naming_key_and_value(paper_case, kwargs, key):
    sim = wflab.Simulator(paper_case)
    with pytest.raises(wflab.ConfigError) as e:
        sim.step(**kwargs)
    assert e.value.key == key
    assert e.value.value != ""
    assert sim.time_s == 0.0


def test_bad_run_arguments_are_config_errors(paper_case):
    sim = wflab.Simulator(paper_case)
    with pytest.raises(wflab.ConfigError) as e:
        sim.run(10.5)
    assert e.value.key == "duration_s" and e.value.value == "10.5"
    with pytest.raises(wflab.ConfigError) as e:
        sim.run(10, inputs={"t_s": [0, 5, 5], "ct": [[2] * 9] * 3, "yaw_deg": [[0] * 9] * 3})
    assert e.value.key == "inputs row 2 t_s" and e.value.value == "5"
    with pytest.raises(wflab.ConfigError) as e:
        sim.run(10, inputs={"t_s": [3], "ct": [[2] * 9], "yaw_deg": [[0] * 9]})
    assert "start time" in e.value.allowed
    with pytest.raises(wflab.ConfigError) as e:
        sim.run(10, inputs=(2.0, [0.0] * 9 + [1.0]))
    assert e.value.key == "inputs[1] (yaw_deg)"
    with pytest.raises(wflab.ConfigError) as e:
        sim.run(10, inputs=os.path.join(os.sep, "no", "such.csv"))
    assert e.value.key == "--inputs"


def test_advance_equals_stepping(small_case):
    a, b = wflab.Simulator(small_case), wflab.Simulator(small_case)
    last = a.advance(25, 1.8, [5.0, 0.0, -5.0])
    for _ in range(25):
        pb = b.step(1.8, [5.0, 0.0, -5.0])
    assert np.array_equal(last[0], pb[0]) and np.array_equal(a.u, b.u) and a.time_s == b.time_s == 25.0
    assert list(a.yaw_deg) == pytest.approx([5.0, 0.0, -5.0])
    with pytest.raises(wflab.ConfigError) as e:
        a.advance(0)
    assert e.value.key == "steps"


def test_an_output_that_cannot_be_written_is_an_io_error(small_case):
    with pytest.raises(wflab.IoError) as e:
        wflab.Simulator(small_case).save_state("/proc/wflab_cannot_write.ckp")
    assert e.value.path == "/proc/wflab_cannot_write.ckp" and isinstance(e.value, OSError)
    with pytest.raises(wflab.IoError):
        wflab.run_closed_loop(small_case, "greedy", 2, out="/proc/wflab_cannot_write")


def test_a_field_taken_earlier_keeps_its_values_when_the_simulator_steps_on_and_is_deleted(small_case):
    # Issue 26.1: u/v/p were views of the state buffer, which step() swaps with the model's
    # scratch and advance()/run() replace: a field kept in a list showed another step's values
    # or freed memory. Each is now an array of its own.
    sim = wflab.Simulator(small_case)
    frames, expected = [], []
    for k in range(6):
        sim.step(1.5, [10.0, 0.0, 0.0])
        f = sim.u
        frames.append(f)
        expected.append(np.array(f, copy=True))
    sim.advance(5)
    sim.run(3.0)
    last = (sim.u, sim.v, sim.p)
    del sim
    for k, (f, e) in enumerate(zip(frames, expected)):
        assert np.array_equal(f, e), f"frame {k} changed after the simulator stepped on"
    assert not np.array_equal(frames[0], frames[-1])
    for a in last:
        assert a.base is None and a.flags.owndata  # owns its memory: nothing to outlive


def test_a_refused_step_changes_nothing(small_case):
    # Issue 26.2: step() wrote the inputs before checking them.
    sim = wflab.Simulator(small_case)
    sim.step(1.5, [10.0, 0.0, 0.0])
    for bad in ({"ct": [1.0, 20.0, 1.0]}, {"ct": 1.0, "yaw_deg": [0.0, 95.0, 0.0]}, {"ct": "x"}):
        with pytest.raises(wflab.ConfigError):
            sim.step(**bad)
        assert list(sim.ct) == [1.5, 1.5, 1.5] and list(sim.yaw_deg) == pytest.approx([10.0, 0.0, 0.0])
        assert sim.step_count == 1
    ref = wflab.Simulator(small_case)
    ref.step(1.5, [10.0, 0.0, 0.0])
    assert np.array_equal(sim.run(3.0)["P_total_W"], ref.run(3.0, inputs=(1.5, [10.0, 0.0, 0.0]))["P_total_W"])


def test_step_advance_and_outputs_hold_the_last_inputs_as_run_does(small_case):
    # Issue 26.5: step() defaulted to C'_T 2, yaw 0 while run(None) held the last inputs.
    a = wflab.Simulator(small_case)
    a.step(1.2, [20.0, 0.0, -10.0])
    assert np.array_equal(a.outputs()[0], a.outputs(1.2, [20.0, 0.0, -10.0])[0])
    pa = [a.step()[0] for _ in range(3)]
    a.advance(2)
    assert list(a.ct) == [1.2] * 3 and list(a.yaw_deg) == pytest.approx([20.0, 0.0, -10.0])
    c = wflab.Simulator(small_case)
    c.step(1.2, [20.0, 0.0, -10.0])
    pc = [c.step(1.2, [20.0, 0.0, -10.0])[0] for _ in range(3)]
    assert all(np.array_equal(x, y) for x, y in zip(pa, pc))
    assert a.step(yaw_deg=0.0)[0].shape == (3,) and list(a.ct) == [1.2] * 3


def test_one_simulator_used_from_two_threads_is_serialised(small_case):
    # Issue 26.3: step() releases the GIL, so two threads stepping one Simulator raced on its
    # state and the model's scratch. They now take turns: every step happens, one at a time,
    # so the result is that of 2 x 40 steps in a row (the inputs are the same in every step).
    sim = wflab.Simulator(small_case)
    errors = []

    def work():
        try:
            for _ in range(40):
                sim.step(1.5, [10.0, 0.0, -5.0])
                _ = sim.u, sim.time_s  # readers too
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    ref = wflab.Simulator(small_case)
    ref.advance(80, 1.5, [10.0, 0.0, -5.0])
    assert sim.step_count == 80 and sim.time_s == ref.time_s
    assert np.array_equal(sim.u, ref.u) and np.array_equal(sim.v, ref.v) and np.array_equal(sim.p, ref.p)


def test_simulator_and_steady_farm_have_a_repr(small_case):
    sim = wflab.Simulator(small_case)
    sim.step()
    assert repr(sim) == "<wflab.Simulator 'small_three': 30 x 16 grid, 3 turbines, t = 1 s, step 1>"
    assert repr(wflab.SteadyFarm(small_case)).startswith("<wflab.SteadyFarm 'small_three': 30 x 16 grid, 3 turbines")
