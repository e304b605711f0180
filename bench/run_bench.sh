#!/usr/bin/env bash
# `make bench`: the paper's benchmark ([BENCH] §4, controllers.md §4–§6) through the CLI —
# greedy spin-up of 6000 s from uniform flow, then greedy, SFO, ESC, AMPC-RTI and the sensitivity
# runs one after another from it, results.json + results.md in bench/out/paper/ — then the
# figures into docs/figures/. The micro-benchmarks: `make bench-micro`.
#   bash bench/run_bench.sh [BUILD_DIR]    extra `wflab bench` options in BENCH_ARGS, e.g.
#   BENCH_ARGS="--only greedy,sfo,esc" make bench
# Exits 0 when the tables and figures were written, also if a run failed numerically (reported).
set -euo pipefail
build=${1:-build}
out=bench/out
mkdir -p "$out"
start=$(date +%s)

echo "== the paper's benchmark: wflab bench --case cases/paper_3x3.yaml --out $out/paper ${BENCH_ARGS:-} =="
bench_rc=0
# shellcheck disable=SC2086  # BENCH_ARGS is a list of options
"$build/bin/wflab" bench --case cases/paper_3x3.yaml --out "$out/paper" ${BENCH_ARGS:-} || bench_rc=$?
if [ "$bench_rc" -ne 0 ] && [ "$bench_rc" -ne 3 ]; then exit "$bench_rc"; fi
cat "$out/paper/results.md"

if [ -f python/wflab/plots.py ]; then
  echo "== figures: python/wflab/plots.py --bench $out/paper --out docs/figures =="
  /usr/bin/python3 python/wflab/plots.py --bench "$out/paper" --out docs/figures
fi

echo "== make bench: $(( $(date +%s) - start )) s (wflab bench exit code $bench_rc) =="
if [ "$bench_rc" -eq 3 ]; then
  # A controller run that fails numerically is a result of the benchmark (recorded in results.md
  # with the error and the steps before it), not a failure of `make bench`.
  echo "NOTE: at least one run failed numerically; see $out/paper/results.md (wflab bench exit code 3)"
fi
exit 0
