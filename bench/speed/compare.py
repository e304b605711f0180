#!/usr/bin/env python3
"""Speed of two wflab binaries, side by side, in every regime of issue 28 (docs/performance.md).

    /usr/bin/python3 bench/speed/compare.py --baseline OLD/bin/wflab [--candidate build/bin/wflab]
        [--reps 5] [--out bench/out/speed] [--only plant_steady,...]

Workloads on the paper case (cases/paper_3x3.yaml), each a plain `wflab run` whose own timing is
read from its summary.json ("greedy": C'_T = 2, yaw 0):

  plant_steady       the plant at the developed greedy steady state: 2000 steps from the 6000 s
                     greedy spin-up (--load-state), greedy inputs
  plant_yaw_step     a transient: 680 steps after a yaw step to -20/-10/0 deg (front/middle/back
                     row) from the greedy state
  plant_uniform      the plant from uniform flow, 2000 greedy steps
  plant_ampc_replay  a strong transient: the plant replaying the first 679 s of AMPC-RTI's inputs
                     from the greedy state
  sfo_update         SFO, 600 updates (600 s) from the greedy state
  ampc_update        AMPC-RTI with the bench's settings (the author's rule), 30 updates from the
                     greedy state

Each is timed two ways: the run's median step (median_step_s; update_s_median for the
controllers) and its whole loop (wall_s: every step, the recording and the controller), as a
median step can hide a bimodal distribution (a regime where half the steps iterate). Each row
also gives the largest relative difference of any turbine's power at any step between the two
binaries' runs (both solve to ||r|| <= 1e-13 ||b||, so this is not zero, but should be tiny).

The binaries run alternately (baseline first in odd repetitions, candidate first in even ones)
`--reps` times; the table gives each one's median over the repetitions and the ratio candidate /
baseline, all from this one run (the machine is shared: never compare against a number from
another run). Each binary starts from its own greedy spin-up (6000 s, made anew on every call);
the AMPC inputs to replay are made once with the baseline and kept in OUT/ (delete to remake).
A workload that a binary rejects (exit code 2: an older wflab without its settings, as
ampc_update's against f1e7234) is skipped, and its row says so. Results: OUT/speed.md and OUT/speed.json,
written atomically.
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
YAW_STEP = "-20,-20,-20,-10,-10,-10,0,0,0"  # T1-T3 are the front row (x = 400 m), T7-T9 the back
AUTHOR_RULE = ["step_normalisation=shared", "init_step_ct=4", "dp_norm=0.002", "freeze_rule=author",
               "ct_rate_limit_per_step=0.4", "prediction_first_step_relaxed=true"]


class Unsupported(Exception):
    """The binary rejected the workload's arguments (exit code 2): an older wflab without them."""


def run(binary, args, out_dir):
    cmd = [binary, "run", "--case", CASE, "--out", out_dir, "--quiet"] + args
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode == 2:
        raise Unsupported(r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "exit code 2")
    if r.returncode != 0:
        sys.exit(f"compare.py: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    # Raw JSON, not records.read(): the baseline may be any earlier wflab, whose summary.json has
    # another schema_version or none; only timing and final powers are read from it.
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


def powers(out_dir):
    """Every turbine's power at every step of a run (its timeseries.csv)."""
    with open(os.path.join(out_dir, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = [k for k in rows[0] if k.startswith("P_") and k.endswith("_W") and k[2:-2].isdigit()]
    return [[float(r[k]) for k in cols] for r in rows]


def max_rel_diff(a, b):
    """Largest |a - b| / |b| over steps and turbines (inf if the runs differ in length)."""
    if len(a) != len(b):
        return float("inf")
    return max((abs(x - y) / abs(y) if y != 0 else abs(x) for ra, rb in zip(a, b) for x, y in zip(ra, rb)), default=0.0)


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
    ap.add_argument("--power-check-s", type=float, default=0,
                    help="instead of timing: run each workload once per binary for this many seconds (the replay "
                         "at most its 679 s; not ampc_update), all from the baseline's spin-up, and write the "
                         "largest relative power difference of each to OUT/powers.md")
    a = ap.parse_args()
    for b in (a.baseline, a.candidate):
        if not (os.path.isfile(b) and os.access(b, os.X_OK)):
            sys.exit(f"compare.py: {b}: not an executable wflab binary")
    if a.reps < 1:
        sys.exit(f"compare.py: --reps {a.reps}: need at least 1")
    os.makedirs(a.out, exist_ok=True)
    work = os.path.join(a.out, "work")
    os.makedirs(work, exist_ok=True)

    # Each binary starts from its own greedy spin-up, as a user's run would: the steady state a
    # binary reaches is its own (one whose steps meet the tolerance from the previous solution
    # stays bit-for-bit stationary; one whose initial guess adds noise keeps iterating), so a
    # state made by the other binary would hide the difference. Made anew on every call (seconds).
    spin = {}
    for who, b in (("baseline", a.baseline), ("candidate", a.candidate)):
        spin[who] = os.path.join(work, f"greedy_6000s_{who}.ckp")
        print(f"compare.py: greedy spin-up (6000 s) with the {who} ...", file=sys.stderr)
        run(b, ["--duration", "6000", "--save-state", spin[who]], os.path.join(work, f"spinup_{who}"))
    replay = os.path.join(a.out, "ampc_inputs_679s.csv")
    state = "{state}"  # replaced by the binary's own spin-up
    # name: (arguments, the run's own per-step or per-update metric, what it measures)
    workloads = {
        "plant_steady": (["--duration", "2000", "--load-state", state], "median_step_s",
                         "plant step at the developed greedy steady state (2000 steps from the 6000 s spin-up)"),
        "plant_yaw_step": (["--duration", "680", "--load-state", state, "--yaw", YAW_STEP], "median_step_s",
                           "plant step after a yaw step -20/-10/0 deg from the greedy state (680 steps, transient)"),
        "plant_uniform": (["--duration", "2000"], "median_step_s", "plant step from uniform flow (2000 greedy steps)"),
        "plant_ampc_replay": (["--duration", "679", "--load-state", state, "--inputs", replay], "median_step_s",
                              "plant step replaying AMPC-RTI's first 679 s (strong transient)"),
        "sfo_update": (["--duration", "600", "--load-state", state, "--controller", "sfo"], "update_s_median",
                       "SFO update from the greedy state (600 updates)"),
        "ampc_update": (["--duration", "30", "--load-state", state, "--controller", "ampc_rti"] +
                        sum((["--set", s] for s in AUTHOR_RULE), []), "update_s_median",
                        "AMPC-RTI update, the bench's settings (30 updates)"),
    }
    if a.only:
        unknown = [w for w in a.only.split(",") if w not in workloads]
        if unknown:
            sys.exit(f"compare.py: --only {','.join(unknown)}: not a workload (one of {', '.join(workloads)})")
        workloads = {k: v for k, v in workloads.items() if k in a.only.split(",")}
    if "plant_ampc_replay" in workloads and not os.path.exists(replay):
        print("compare.py: AMPC-RTI 679 s with the baseline, for the replay (a few minutes) ...", file=sys.stderr)
        d = os.path.join(work, "ampc_for_replay")
        run(a.baseline, ["--duration", "679", "--load-state", spin["baseline"], "--controller", "ampc_rti"], d)
        ampc_inputs(os.path.join(d, "timeseries.csv"), replay, 679)

    if a.power_check_s > 0:
        power_check(a, workloads, spin["baseline"], state, work)
        return

    load_start = os.getloadavg()
    times = {w: {who: {"step": [], "wall": [], "mean_step": []} for who in ("baseline", "candidate")} for w in workloads}
    dpower, skipped = {}, {}
    for rep in range(a.reps):
        order = (("baseline", a.baseline), ("candidate", a.candidate))
        for w, (args, key, _) in workloads.items():
            if w in skipped:
                continue
            for who, b in (order if rep % 2 == 0 else order[::-1]):
                d = os.path.join(work, f"{w}_{who}")
                try:
                    s = run(b, [spin[who] if x == state else x for x in args], d)
                except Unsupported as e:
                    skipped[w] = f"the {who} rejects its settings (exit code 2: {e})"
                    print(f"compare.py: {w} skipped: {skipped[w]}", file=sys.stderr)
                    break
                times[w][who]["step"].append(s["timing"][key])
                times[w][who]["wall"].append(s["timing"]["wall_s"])
                times[w][who]["mean_step"].append(s["timing"]["mean_step_s"])
            if rep == 0 and w not in skipped:
                dpower[w] = max_rel_diff(powers(os.path.join(work, f"{w}_candidate")),
                                         powers(os.path.join(work, f"{w}_baseline")))
        print(f"compare.py: repetition {rep + 1}/{a.reps} done", file=sys.stderr)

    rows, doc = [], {"baseline": os.path.abspath(a.baseline), "candidate": os.path.abspath(a.candidate),
                     "reps": a.reps, "cpu": cpu_name(), "load_average_start": load_start,
                     "load_average_end": os.getloadavg(), "workloads": {}}
    for w, (_, key, what) in workloads.items():
        if w in skipped:
            doc["workloads"][w] = {"what": what, "skipped": skipped[w]}
            rows.append(f"| {w} | {what} | skipped: the {skipped[w].split()[1]} rejects its settings | | | | | | |")
            continue
        t = times[w]
        mb, mc = statistics.median(t["baseline"]["step"]), statistics.median(t["candidate"]["step"])
        wb, wc = statistics.median(t["baseline"]["wall"]), statistics.median(t["candidate"]["wall"])
        doc["workloads"][w] = {"what": what, "metric": key, "baseline_s": t["baseline"]["step"],
                               "candidate_s": t["candidate"]["step"], "median_baseline_s": mb,
                               "median_candidate_s": mc, "ratio": mc / mb,
                               "wall_baseline_s": t["baseline"]["wall"], "wall_candidate_s": t["candidate"]["wall"],
                               "mean_step_baseline_s": t["baseline"]["mean_step"],
                               "mean_step_candidate_s": t["candidate"]["mean_step"],
                               "median_wall_baseline_s": wb, "median_wall_candidate_s": wc, "wall_ratio": wc / wb,
                               "max_rel_power_difference": dpower[w]}
        rows.append(f"| {w} | {what} | {1e3 * mb:.4g} ms | {1e3 * mc:.4g} ms | **{mc / mb:.3f}** | "
                    f"{wb:.3g} s | {wc:.3g} s | {wc / wb:.3f} | {dpower[w]:.1e} |")
    md = ["# Speed: candidate against baseline (one run, interleaved)", "",
          f"baseline `{a.baseline}`, candidate `{a.candidate}`, {a.reps} alternating repetitions, "
          f"{cpu_name()}, load average {load_start[0]:.2f} at the start, {os.getloadavg()[0]:.2f} at the end. "
          "Median step: the runs' median_step_s (update_s_median for the controllers); whole run: wall_s, the "
          "closed loop's time; each the median over the repetitions. Max power difference: the largest relative "
          "difference of any turbine's power at any step between the two binaries' runs.", "",
          "| workload | what | baseline median step | candidate median step | ratio | baseline whole run | "
          "candidate whole run | ratio | max power difference |", "|---|---|---|---|---|---|---|---|---|"]
    write_atomic(os.path.join(a.out, "speed.md"), "\n".join(md + rows) + "\n")
    write_atomic(os.path.join(a.out, "speed.json"), json.dumps(doc, indent=2) + "\n")
    print("\n".join(md[4:] + rows))


def power_check(a, workloads, spin, state, work):
    """Powers of the two binaries over a longer run of every workload, from one common state."""
    rows = []
    for w, (args, _, _) in workloads.items():
        if w == "ampc_update":
            continue
        args = [spin if x == state else x for x in args]
        i = args.index("--duration") + 1
        args[i] = repr(min(a.power_check_s, 679.0) if w == "plant_ampc_replay" else a.power_check_s)
        p = {}
        try:
            for who, b in (("baseline", a.baseline), ("candidate", a.candidate)):
                d = os.path.join(work, f"powers_{w}_{who}")
                run(b, args, d)
                p[who] = powers(d)
        except Unsupported as e:
            rows.append(f"| {w} | | skipped: a binary rejects its settings ({e}) |")
            continue
        rows.append(f"| {w} | {args[i]} s | {max_rel_diff(p['candidate'], p['baseline']):.2e} |")
        print(rows[-1], file=sys.stderr)
    md = ["# Powers: candidate against baseline", "",
          f"baseline `{a.baseline}`, candidate `{a.candidate}`, every run from the baseline's 6000 s greedy spin-up "
          "(plant_uniform from uniform flow). The largest relative difference of any turbine's power at any step.", "",
          "| workload | run | max relative power difference |", "|---|---|---|"]
    write_atomic(os.path.join(a.out, "powers.md"), "\n".join(md + rows) + "\n")
    print("\n".join(md[4:] + rows))


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return f"{line.split(':', 1)[1].strip()}, {os.cpu_count()} cores"
    except OSError:
        pass
    return f"{os.cpu_count()} cores"

if __name__ == "__main__":
    main()
