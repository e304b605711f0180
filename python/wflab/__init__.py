"""wflab: dynamic wind-farm flow simulation (the WFSim model) and closed-loop control, from Python.

    import wflab
    case = wflab.Case.from_yaml("cases/paper_3x3.yaml")
    sim = wflab.Simulator(case)
    power_w, rotor_u_ms = sim.step(ct=2.0, yaw_deg=0.0)

The compiled core (_wflab, pybind11) holds the plant, the controllers and the harness; this
package adds the closed loop from Python (closed_loop.py), a reinforcement-learning environment
(env.py) and the figures (plots.py). Exceptions: wflab.ConfigError (a ValueError: bad input,
naming key, value and what is allowed) and wflab.NumericalError (step, time_s, where).
"""
from .errors import ConfigError, IoError, NumericalError
from ._wflab import Case, Simulator, SteadyFarm, controller_names, __version__, git_commit, build_type
from .closed_loop import RunResult, run_closed_loop
from .env import FarmEnv

__all__ = ["Case", "Simulator", "SteadyFarm", "FarmEnv", "run_closed_loop", "RunResult", "controller_names",
           "ConfigError", "IoError", "NumericalError", "__version__"]
