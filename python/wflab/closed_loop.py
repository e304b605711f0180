"""The closed loop from Python: a registered controller or your own, through the C++ harness."""
from dataclasses import dataclass

from . import _wflab


@dataclass
class RunResult:
    """One complete closed-loop run.

    timeseries: the columns of timeseries.csv (t_s, P_total_W, P_i_W, U_i_ms, CT_i, yaw_i_deg,
        F_i_N, M_i_Nm, update_s, the controller's signals) as numpy arrays, one entry per step.
    summary: the document of summary.json (metrics against greedy, timing, bounds, final state,
        loads).
    final: a Simulator at the state the run ended in (continue from it, or save_state()).
    """
    timeseries: dict
    summary: dict
    final: object

    @property
    def metrics(self):
        """The metrics against greedy (controllers.md §5), or None if no baseline was run."""
        return self.summary.get("metrics")


def run_closed_loop(case, controller, duration_s, settings=None, state=None, out=None,
                    estimator="perfect", snapshot_every=0, compare_greedy=True, estimator_config=None,
                    faults=None):
    """Runs `controller` on the plant of `case` for `duration_s` seconds and returns a RunResult.

    controller: a registered name ("greedy", "sfo", "esc", "ampc_rti", "fixed"; see
        wflab.controller_names()) with `settings` a dict of its keys (those of
        cases/controllers/<name>.yaml), or any object with
          reset(setup)              setup: n_turbines, dt_s, start_time_s, ct_min, ct_max,
                                    yaw_min_deg, yaw_max_deg, initial_ct, initial_yaw_deg
          update(measurements)      -> (ct, yaw_deg): a number or one per turbine
        measurements: k, t_s, power_w (the turbine powers of the step just completed [W]),
        total_power_w, ct and yaw_deg (the inputs applied during it): new read-only numpy arrays
        at every call, which a controller may keep. If the object has
        `needs_flow_estimate = True`, measurements.flow has u, v (copies) and time_s.
        The harness clips the commands to the bounds and counts violations, as for C++ ones.
    state: None (uniform flow), a Simulator, or a checkpoint path (e.g. a greedy spin-up).
    out: a folder to write the CLI's result files into (timeseries.csv, fields.csv,
        summary.json), written only after a complete run.
    compare_greedy: also run greedy from the same state for the metrics (doubles the plant time).
    estimator: "perfect" (the plant's state, as in the paper), "open_loop" or "enkf"
        (docs/estimation.md); estimator_config: a dict of the shape of an --estimator-config
        file, e.g. {"enkf": {"members": 50}, "measurements": {"rotor_u": True}}.
    faults: a list of dicts as a --faults file's faults: list (docs/estimation.md, Faults), e.g.
        [{"type": "trip", "turbine": 5, "from_s": 600, "to_s": 1200}]; times from the run's start.

    An exception raised by a Python controller stops the run and propagates with its traceback;
    nothing is written. A numerical failure raises wflab.NumericalError. Ctrl-C stops the run (or
    its greedy baseline) within moments with KeyboardInterrupt, and nothing is written.
    """
    cols, summary, final = _wflab._run_closed_loop(case, controller, settings, float(duration_s), state,
                                                   None if out is None else str(out), estimator,
                                                   estimator_config, int(snapshot_every), bool(compare_greedy),
                                                   faults)
    return RunResult(cols, summary, final)
