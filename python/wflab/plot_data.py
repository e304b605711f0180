"""wflab's output files as plots.py reads them: CSV columns, JSON records (checked against their
schemas by records.py), u/v field files and a run folder (`Run`). Needs only numpy."""

import csv
import json
import os

import numpy as np

if __package__:  # imported as wflab.plot_data: the package's records
    from . import records  # noqa: E402
    from .plot_common import CONTROLLER_TITLES, note  # noqa: E402
else:  # beside plots.py run as a script (which put this folder on sys.path)
    import records  # noqa: E402
    from plot_common import CONTROLLER_TITLES, note  # noqa: E402


def read_csv(path):
    """A CSV file with a header line as {column: array}; numeric columns as float arrays
    ("nan"/"inf" included), other columns as arrays of str. None if the file is missing."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    header, body = rows[0], [r for r in rows[1:] if r]
    cols = {}
    for c, name in enumerate(header):
        values = [r[c] if c < len(r) else "nan" for r in body]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            cols[name] = np.array(values, dtype=str)
    return cols


def read_json(path, record=None):
    """The parsed file; None if it is missing or not valid JSON (a damaged run: noted, not drawn).
    record ("run-summary", "bench-results"): also checked against its schema (records.py,
    docs/schemas/); one that does not match is noted and ignored as well."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        try:
            doc = json.load(f)
        except ValueError as e:
            note(f"{path} is not valid JSON ({e}); ignored")
            return None
    if record:
        try:
            records.check(doc, record, path)
        except records.RecordError as e:
            note(f"{e}; ignored")
            return None
    return doc


class Field:
    """A u, v field file (i,j,x_m,y_m,u_ms,v_ms): x [nx], y [ny], u and v [ny, nx] in m/s."""

    def __init__(self, path):
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        i = data[:, 0].astype(int)
        j = data[:, 1].astype(int)
        nx, ny = i.max(), j.max()
        self.x = np.zeros(nx)
        self.y = np.zeros(ny)
        self.x[i - 1] = data[:, 2]
        self.y[j - 1] = data[:, 3]
        self.u = np.full((ny, nx), np.nan)
        self.v = np.full((ny, nx), np.nan)
        self.u[j - 1, i - 1] = data[:, 4]
        self.v[j - 1, i - 1] = data[:, 5]


class Run:
    """One `wflab run` output folder. Every attribute may be None when its file is missing."""

    def __init__(self, folder, label=None):
        self.folder = folder
        self.label = label or os.path.basename(os.path.normpath(folder))
        self.summary = read_json(os.path.join(folder, "summary.json"), "run-summary")
        self.ts = read_csv(os.path.join(folder, "timeseries.csv"))
        # A run that stopped with a numerical failure keeps only the steps before it: drawn, marked.
        self.failed = False
        if self.ts is None:
            self.ts = read_csv(os.path.join(folder, "failed_run_steps_before_failure.csv"))
            self.failed = self.ts is not None
        # Snapshots of a complete run, or those a failed run kept on the way to its failure.
        self.snapshot_dir = os.path.join(folder, "snapshots")
        if self.failed and not os.path.isdir(self.snapshot_dir):
            self.snapshot_dir = os.path.join(folder, "failed_run_snapshots_before_failure")
        self.snapshot_index = read_csv(os.path.join(self.snapshot_dir, "index.csv"))
        if self.snapshot_index is not None and "file" not in self.snapshot_index:
            note(f"{folder}/snapshots/index.csv has no 'file' column; snapshots ignored")
            self.snapshot_index = None

    @property
    def fields_path(self):
        p = os.path.join(self.folder, "fields.csv")
        return p if os.path.isfile(p) else None

    def is_empty(self):
        return self.summary is None and self.ts is None and self.fields_path is None

    @property
    def controller(self):
        s = self.summary or {}
        name = s.get("controller", {}).get("name", "")
        if not name and self.failed:  # no summary.json: the bench names a run after its controller
            name = next((c for c in sorted(CONTROLLER_TITLES, key=len, reverse=True)
                         if self.label == c or self.label.startswith(c + "_")), "")
        return name

    @property
    def title(self):
        """The controller's name, plus what a sensitivity run changes (from its folder label)."""
        base = CONTROLLER_TITLES.get(self.controller, self.controller or self.label)
        if self.controller and self.label.startswith(self.controller + "_"):
            return f"{base} ({self.label[len(self.controller) + 1:].replace('_', ' ')})"
        return base

    @property
    def n_turbines(self):
        if self.ts is not None:
            return sum(1 for c in self.ts if c.startswith("CT_"))
        g = self.geometry()
        return len(g["turbines"]) if g else 0

    def geometry(self):
        """Domain lengths, turbine positions [m] and rotor diameter [m] from summary.json."""
        case = (self.summary or {}).get("case")
        if not case:
            return None
        try:
            return {"lx": float(case["domain"]["length_x_m"]), "ly": float(case["domain"]["length_y_m"]),
                    "D": float(case["turbine"]["diameter_m"]),
                    "turbines": [(float(t["x_m"]), float(t["y_m"])) for t in case["farm"]["turbines"]]}
        except (KeyError, TypeError, ValueError):
            return None

    def bounds(self):
        """(ct_min, ct_max, yaw_min_deg, yaw_max_deg) of a closed-loop run, else None (a plain run's
        bounds are only the plant's input ranges)."""
        c = (self.summary or {}).get("controller", {})
        b = c.get("bounds")
        if not b or c.get("name") == "fixed":
            return None
        try:
            return float(b["ct_min"]), float(b["ct_max"]), float(b["yaw_min_deg"]), float(b["yaw_max_deg"])
        except (KeyError, TypeError, ValueError):
            return None

    def start_time(self):
        run = (self.summary or {}).get("run", {})
        if run.get("start_time_s") is not None:
            return float(run["start_time_s"])
        if self.ts is not None and "t_s" in self.ts and len(self.ts["t_s"]):
            return float(self.ts["t_s"][0]) - self.dt()
        return 0.0

    def dt(self):
        try:
            return float(self.summary["case"]["time"]["dt_s"])
        except (KeyError, TypeError, ValueError):
            t = self.ts["t_s"] if self.ts is not None and "t_s" in self.ts else []
            return float(t[1] - t[0]) if len(t) > 1 else 1.0

    def time_since_start(self):
        return self.ts["t_s"] - self.start_time()

    def final_yaw_deg(self, n):
        try:
            y = [float(v) for v in self.summary["final"]["commands"]["yaw_deg"]]
            if len(y) == n:
                return y
        except (KeyError, TypeError, ValueError):
            pass
        if self.ts is not None and all(f"yaw_{t}_deg" in self.ts for t in range(1, n + 1)) and len(self.ts["t_s"]):
            return [float(self.ts[f"yaw_{t}_deg"][-1]) for t in range(1, n + 1)]
        return [0.0] * n

    def realtime_ratio(self):
        """(t_k since the start, R_k) per step, and (R_max, R_final): R_k = (sum of the update times
        of calls 1..k) / (k dt), controllers.md §5. R_max and R_final are the run's metrics from
        summary.json (computed once, by harness::real_time_ratio); the curve between them is the
        same sum over this run's update_s column (tests/python/test_records.py checks they agree).
        For a failed run (no summary) both come from the curve."""
        t = self.time_since_start()
        k = np.arange(1, len(t) + 1)
        r = np.cumsum(self.ts["update_s"]) / (k * self.dt())
        m = (self.summary or {}).get("metrics") or {}
        if m.get("R_max") is not None and m.get("R_final") is not None:
            return t, r, (float(m["R_max"]), float(m["R_final"]))
        return t, r, (float(np.nanmax(r)) if len(r) else float("nan"), float(r[-1]) if len(r) else float("nan"))

    def gain_pct(self):
        m = (self.summary or {}).get("metrics")
        if m and m.get("gain_pct") is not None:
            return float(m["gain_pct"]), int(m.get("final_window_steps", 0) or 0)
        return None
