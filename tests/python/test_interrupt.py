"""Ctrl-C stops every long call within moments, with KeyboardInterrupt, and leaves nothing that
looks like a result (issue 26.4; STYLE §12). Each call runs in a child Python that a helper
thread sends SIGINT once the main thread is inside the call (its frame is on the call's line and
it has released the GIL); on a wflab that never checks for signals the call runs to its end
(hours), so the child is given 120 s and the test fails."""
import os
import subprocess
import sys
import textwrap

import pytest

from conftest import small_case_dict

PRELUDE = textwrap.dedent("""
    import os, signal, sys, threading, time
    import wflab
    case = wflab.Case.from_dict({case!r})
    main = threading.main_thread().ident

    def interrupt_when(inside):
        # SIGINT (as Ctrl-C) once inside(the main thread's current frame) is true, then every
        # 0.2 s until the process ends.
        while True:
            f = sys._current_frames().get(main)
            if f is not None and inside(f):
                break
            time.sleep(0.005)
        while True:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.2)

    lines = open(__file__).read().splitlines()

    def on_line(marker):
        return lambda f: f.f_code.co_filename == __file__ and marker in lines[f.f_lineno - 1]

    def guarded(marker, call):
        threading.Thread(target=interrupt_when, args=(on_line(marker),), daemon=True).start()
        try:
            call()
        except KeyboardInterrupt:
            print("INTERRUPTED", flush=True)
            return True
        print("FINISHED", flush=True)
        return False
""")


def run_child(body, tmp_path):
    script = tmp_path / "child.py"
    script.write_text(PRELUDE.format(case=small_case_dict()) + textwrap.dedent(body))
    try:
        p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    except subprocess.TimeoutExpired:
        pytest.fail("the call did not stop on SIGINT within 120 s")
    return p.stdout + p.stderr


@pytest.mark.parametrize("before, call, after", [
    ("sim.step()", "sim.advance(10**9)", "time_s 1.0"),
    ("", "sim.run(10.0**8)", "time_s 0.0"),
])
def test_ctrl_c_stops_a_simulator_call_and_keeps_the_state(tmp_path, before, call, after):
    out = run_child(f"""
        sim = wflab.Simulator(case)
        {before}
        assert guarded("LONG CALL", lambda: {call})  # LONG CALL
        print("time_s", sim.time_s)
    """, tmp_path)
    assert "INTERRUPTED" in out and after in out, out


def test_ctrl_c_stops_a_steady_solve(tmp_path):
    # A steady state that is never reached (a tolerance below round-off) within a huge budget.
    out = run_child("""
        farm = wflab.SteadyFarm(case)
        assert guarded("LONG CALL", lambda: farm.run(rel_tol=1e-300, max_time_steps=10**9))  # LONG CALL
        print("steps", farm.simulator.step_count)
    """, tmp_path)
    assert "INTERRUPTED" in out and "steps 0" in out, out


def test_ctrl_c_after_the_last_update_of_a_closed_loop_run_writes_nothing(tmp_path):
    # The signal comes once the controller's last update is done: during the last plant step or
    # the greedy baseline. (That the baseline itself stops is shown in tests/unit/harness/
    # test_run_case.cpp: its steps call the same check.)
    out = run_child("""
        class Quick:
            last = False
            def reset(self, setup):
                self.n = 0
            def update(self, m):
                self.n += 1
                Quick.last = self.n == 400
                return 2.0, 0.0
        # once the last update has returned into the C++ loop (the main thread's frame is
        # run_closed_loop's, not update's)
        threading.Thread(target=interrupt_when, args=(lambda f: Quick.last and f.f_code.co_name == "run_closed_loop",),
                         daemon=True).start()
        try:
            wflab.run_closed_loop(case, Quick(), 400, out="run")
            print("FINISHED")
        except KeyboardInterrupt:
            print("INTERRUPTED")
        print("summary", os.path.exists(os.path.join("run", "summary.json")))
    """, tmp_path)
    assert "INTERRUPTED" in out and "summary False" in out, out
