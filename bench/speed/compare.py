#!/usr/bin/env python3
"""Speed of two wflab binaries, side by side (issue 17; docs/performance.md "Comparing two builds").

    /usr/bin/python3 bench/speed/compare.py --baseline OLD/bin/wflab [--candidate build/bin/wflab]
        [--reps 5] [--out bench/out/speed]

Workloads on the paper case (cases/paper_3x3.yaml), each a plain `wflab run` whose own timing is
read from its summary.json:

  plant_uniform    the plant, 300 steps from uniform flow (C'_T = 2, yaw = 0): median step time
  plant_transient  the plant replaying the first 679 s of AMPC-RTI's inputs from the greedy
                   state (the strong transient of the paper's AMPC run): median step time
  sfo_update       SFO, 300 updates from the greedy state: median update time
  ampc_update      AMPC-RTI with the bench's settings (the author's rule), 30 updates from the
                   greedy state: median update time

The binaries run alternately (baseline, candidate, baseline, ...) `--reps` times; the table gives
each one's median over the repetitions and the ratio candidate / baseline, all from this one run
(the machine is shared: never compare against a number from another run). The greedy spin-up
(6000 s) and the AMPC inputs to replay are made once with the baseline and kept in OUT/ (delete
them to remake). Results: OUT/speed.md and OUT/speed.json, written atomically.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

CASE = "cases/paper_3x3.yaml"
AUTHOR_RULE = ["step_normalisation=shared", "init_step_ct=4", "dp_norm=0.002", "freeze_rule=author",
               "ct_rate_limit_per_step=0.4", "prediction_first_step_relaxed=true"]


def run(binary, args, out_dir):
    cmd = [binary, "run", "--case", CASE, "--out", out_dir, "--quiet"] + args
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"compare.py: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    # Raw JSON, not records.read(): the baseline may be any earlier wflab, whose summary.json has
    # another schema_version or none; only timing and final powers are read from it.
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


def write_atomic(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp_")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def ampc_inputs(timeseries, path, n):
    """The applied inputs of a closed-loop run as a `wflab run --inputs` schedule."""
    with open(timeseries) as f:
        rows = list(csv.DictReader(f))
    cts = sorted((k for k in rows[0] if k.startswith("CT_") and k[3:].isdigit()), key=lambda k: int(k[3:]))
    yaws = sorted((k for k in rows[0] if k.startswith("yaw_") and k.endswith("_deg")), key=lambda k: int(k[4:-4]))
    dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
    lines = ["t_s," + ",".join(f"CT_{i + 1}" for i in range(len(cts))) + "," +
             ",".join(f"yaw_{i + 1}_deg" for i in range(len(yaws)))]
    for r in rows[:n]:
        # Row k holds the inputs applied in step k, from its start t_s - dt (simulation time, as the
        # fixed controller reads it; the run continues the checkpoint's time).
        t = float(r["t_s"]) - dt
        lines.append(",".join([repr(t)] + [r[k] for k in cts] + [r[k] for k in yaws]))
    write_atomic(path, "\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", required=True, help="the wflab binary to compare against")
    ap.add_argument("--candidate", default="build/bin/wflab", help="the wflab binary under test (default build/bin/wflab)")
    ap.add_argument("--reps", type=int, default=5, help="alternating repetitions of every workload (default 5)")
    ap.add_argument("--out", default="bench/out/speed", help="output folder (default bench/out/speed)")
    ap.add_argument("--only", default="", help="comma list of workloads (default all)")
    a = ap.parse_args()
    for b in (a.baseline, a.candidate):
        if not (os.path.isfile(b) and os.access(b, os.X_OK)):
            sys.exit(f"compare.py: {b}: not an executable wflab binary")
    if a.reps < 1:
        sys.exit(f"compare.py: --reps {a.reps}: need at least 1")
    os.makedirs(a.out, exist_ok=True)
    work = os.path.join(a.out, "work")
    os.makedirs(work, exist_ok=True)

    spin = os.path.join(a.out, "greedy_6000s.ckp")
    if not os.path.exists(spin):
        print("compare.py: greedy spin-up (6000 s) with the baseline ...", file=sys.stderr)
        run(a.baseline, ["--duration", "6000", "--save-state", spin], os.path.join(work, "spinup"))
    replay = os.path.join(a.out, "ampc_inputs_679s.csv")
    if not os.path.exists(replay):
        print("compare.py: AMPC-RTI 679 s with the baseline, for the replay (a few minutes) ...", file=sys.stderr)
        d = os.path.join(work, "ampc_for_replay")
        run(a.baseline, ["--duration", "679", "--load-state", spin, "--controller", "ampc_rti"], d)
        ampc_inputs(os.path.join(d, "timeseries.csv"), replay, 679)

    workloads = {
        "plant_uniform": (["--duration", "300"], "median_step_s", "plant step from uniform flow (300 steps)"),
        "plant_transient": (["--duration", "679", "--load-state", spin, "--inputs", replay], "median_step_s",
                            "plant step replaying AMPC-RTI's first 679 s (transient)"),
        "sfo_update": (["--duration", "300", "--load-state", spin, "--controller", "sfo"], "update_s_median",
                       "SFO update at the greedy state (300 updates)"),
        "ampc_update": (["--duration", "30", "--load-state", spin, "--controller", "ampc_rti"] +
                        sum((["--set", s] for s in AUTHOR_RULE), []), "update_s_median",
                        "AMPC-RTI update, the bench's settings (30 updates)"),
    }
    if a.only:
        unknown = [w for w in a.only.split(",") if w not in workloads]
        if unknown:
            sys.exit(f"compare.py: --only {','.join(unknown)}: not a workload (one of {', '.join(workloads)})")
        workloads = {k: v for k, v in workloads.items() if k in a.only.split(",")}

    times = {w: {"baseline": [], "candidate": []} for w in workloads}
    for rep in range(a.reps):
        for w, (args, key, _) in workloads.items():
            for who, b in (("baseline", a.baseline), ("candidate", a.candidate)):
                s = run(b, args, os.path.join(work, f"{w}_{who}"))
                times[w][who].append(s["timing"][key])
        print(f"compare.py: repetition {rep + 1}/{a.reps} done", file=sys.stderr)

    rows, doc = [], {"baseline": os.path.abspath(a.baseline), "candidate": os.path.abspath(a.candidate),
                     "reps": a.reps, "load_average": os.getloadavg(), "workloads": {}}
    for w, (_, key, what) in workloads.items():
        mb, mc = statistics.median(times[w]["baseline"]), statistics.median(times[w]["candidate"])
        doc["workloads"][w] = {"what": what, "metric": key, "baseline_s": times[w]["baseline"],
                               "candidate_s": times[w]["candidate"], "median_baseline_s": mb,
                               "median_candidate_s": mc, "ratio": mc / mb}
        rows.append(f"| {w} | {what} | {1e3 * mb:.4g} ms | {1e3 * mc:.4g} ms | {mc / mb:.3f} |")
    md = ["# Speed: candidate against baseline (one run, interleaved)", "",
          f"baseline `{a.baseline}`, candidate `{a.candidate}`, {a.reps} alternating repetitions, "
          f"load average at the end {os.getloadavg()[0]:.2f}.", "",
          "| workload | what | baseline (median) | candidate (median) | candidate / baseline |", "|---|---|---|---|---|"]
    write_atomic(os.path.join(a.out, "speed.md"), "\n".join(md + rows) + "\n")
    write_atomic(os.path.join(a.out, "speed.json"), json.dumps(doc, indent=2) + "\n")
    print("\n".join(md[4:] + rows))


if __name__ == "__main__":
    main()
