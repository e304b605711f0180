"""Every example in examples/python runs (with short settings) and says what it did."""
import os
import subprocess
import sys

import pytest

from conftest import repo

EXAMPLES = {
    "step_loop.py": ["--steps", "120"],
    "custom_yaw_controller.py": ["--spinup", "100", "--duration", "400"],
    "random_agent.py": ["--episodes", "2", "--steps", "20"],
    "steady_yaw_sweep.py": ["--yaws", "5"],
}


def test_every_example_is_tested():
    assert sorted(EXAMPLES) == sorted(f for f in os.listdir(repo("examples", "python")) if f.endswith(".py"))


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_example_runs(name, tmp_path):
    args = EXAMPLES[name] + (["--out", str(tmp_path)] if name in ("step_loop.py", "steady_yaw_sweep.py") else [])
    p = subprocess.run([sys.executable, repo("examples", "python", name), *args], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"), timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.strip()
    if "--out" in args:
        pngs = [f for f in os.listdir(tmp_path) if f.endswith(".png")]
        assert len(pngs) == 1 and os.path.getsize(tmp_path / pngs[0]) > 10000
