#!/usr/bin/env bash
# ESC on the paper case (controllers.md §3.2, §4): greedy spin-up 6000 s, then ESC with the
# paper's gains for 40 000 s and with gain_yaw x10 for 20 000 s, each with its greedy baseline
# (the harness runs it); prints the summary of bench/paper/esc_summary.py.
#   bash bench/paper/esc_runs.sh [BUILD_DIR]      (about a minute of CPU)
set -euo pipefail
build=${1:-build}
out=bench/out/esc
mkdir -p "$out"
wflab="$build/bin/wflab"
"$wflab" run --case cases/paper_3x3.yaml --duration 6000 --out "$out/spinup" --save-state "$out/spinup/state.ckp" --quiet
"$wflab" run --case cases/paper_3x3.yaml --load-state "$out/spinup/state.ckp" --controller esc \
  --controller-config cases/controllers/esc.yaml --duration 40000 --out "$out/paper_gains" --quiet
"$wflab" run --case cases/paper_3x3.yaml --load-state "$out/spinup/state.ckp" --controller esc \
  --controller-config cases/controllers/esc.yaml --set gain_yaw=0.05 --duration 20000 --out "$out/gain_yaw_x10" --quiet
/usr/bin/python3 bench/paper/esc_summary.py "$out/paper_gains" "$out/gain_yaw_x10" | tee "$out/summary.md"
