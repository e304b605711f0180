#!/usr/bin/env bash
# `make bench`: the paper's benchmark ([BENCH] §4, controllers.md §4–§6) through the CLI —
# greedy spin-up of 6000 s from uniform flow, then greedy, SFO, ESC, AMPC-RTI and the sensitivity
# runs one after another from it, results.json + results.md in bench/out/paper/ — then the
# figures (if the plotting script is there) and the plant micro-benchmarks.
#   bash bench/run_bench.sh [BUILD_DIR]    extra `wflab bench` options in BENCH_ARGS, e.g.
#   BENCH_ARGS="--only greedy,sfo,esc" make bench
# Exits with the bench's code (3 if a run failed numerically; the rest still runs).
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

# The short set (the largest grids take minutes: `make bench-micro` runs every benchmark).
echo "== plant micro-benchmarks (Google Benchmark, median of 3; grids up to 200 x 100) =="
"$build/bin/plant_benchmark" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_filter='-(GridScaling_Gmres/400|GridScaling_Klu/200)' \
  --benchmark_out="$out/plant_benchmark.json" --benchmark_out_format=json >"$out/plant_benchmark.txt"
/usr/bin/python3 bench/summarize_plant.py "$out/plant_benchmark.json" "$out/paper/spinup/summary.json" \
  | tee "$out/plant_summary.md"

echo "== make bench: $(( $(date +%s) - start )) s (wflab bench exit code $bench_rc) =="
exit "$bench_rc"
