"""Fixtures of the Python package's tests (run by ctest with PYTHONPATH=<build>/python,
WFLAB_CLI=<the CLI binary> and WFLAB_SOURCE_DIR=<the repository>)."""
import csv
import os
import subprocess

import numpy as np
import pytest

import wflab

ROOT = os.environ.get("WFLAB_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("WFLAB_CLI", os.path.join(ROOT, "build", "bin", "wflab"))


def repo(*parts):
    return os.path.join(ROOT, *parts)


def run_cli(*args):
    """Runs the CLI; returns (exit code, stdout + stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def read_csv(path):
    """A CSV as {column: numpy array}; numbers are parsed with float() (the CLI writes the
    shortest text that reads back to the same double, so equality is bit for bit)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(header)}


def small_case_dict(dt_s=1.0, turbines=((500.0, 760.0), (1300.0, 860.0), (1300.0, 400.0))):
    """Three turbines with interacting wakes on a 30 x 16 grid (the case of
    tests/physics/test_sfo_sensitivity.cpp)."""
    return {
        "name": "small_three",
        "domain": {"length_x_m": 2900.0, "length_y_m": 1500.0, "nx": 30, "ny": 16},
        "time": {"dt_s": dt_s},
        "inflow": {"u_ms": 8.0},
        "turbine": {"diameter_m": 250.0},
        "solver": {"linear_solver": "klu"},
        "farm": {"turbines": [{"x_m": x, "y_m": y} for x, y in turbines]},
    }


@pytest.fixture(scope="session")
def paper_case():
    return wflab.Case.from_yaml(repo("cases", "paper_3x3.yaml"))


@pytest.fixture(scope="session")
def small_case():
    return wflab.Case.from_dict(small_case_dict())
