#!/usr/bin/env bash
# `make bench`: the paper's benchmark ([BENCH] §4, controllers.md §4–§6) through the CLI —
# greedy spin-up of 6000 s from uniform flow, then greedy, SFO, ESC, AMPC-RTI and the sensitivity
# runs one after another from it, results.json + results.md in bench/out/paper/ — then the
# figures into bench/out/paper/figures/ (nothing under docs/: `make docs` copies the README's
# pictures from there). The micro-benchmarks: `make bench-micro`.
#   bash bench/run_bench.sh [BUILD_DIR]    extra `wflab bench` options in BENCH_ARGS, e.g.
#   BENCH_ARGS="--only greedy,sfo,esc" make bench
# Exits 0 when the tables and figures were written, also if a run failed numerically (reported). A
# run that diverges by design (ampc_rti_spec_delta) is a documented result: wflab bench exits 0 for
# it and says so in results.md; the note below is for a failure nobody expected.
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
  echo "== figures: python/wflab/plots.py --bench $out/paper --out $out/paper/figures =="
  /usr/bin/python3 python/wflab/plots.py --bench "$out/paper" --out "$out/paper/figures"
fi

echo "== make bench: $(( $(date +%s) - start )) s (wflab bench exit code $bench_rc) =="
if [ "$bench_rc" -eq 3 ]; then
  # A controller run that fails numerically is a result of the benchmark (recorded in results.md
  # with the error and the steps before it), not a failure of `make bench`; wflab bench exits 3
  # only for one that is not expected to.
  echo "NOTE: a run failed numerically that is not expected to; see $out/paper/results.md (wflab bench exit code 3)"
fi
exit 0
