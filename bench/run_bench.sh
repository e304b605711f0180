#!/usr/bin/env bash
# `make bench`: the paper case's greedy spin-up (6000 s from uniform flow, the common initial
# state of the paper's controllers) through the CLI, then the plant micro-benchmarks.
# Writes bench/out/; prints a short summary.
set -euo pipefail
build=${1:-build}
out=bench/out
mkdir -p "$out"

echo "== greedy spin-up of the paper case (6000 s) =="
"$build/bin/wflab" run --case cases/paper_3x3.yaml --duration 6000 --out "$out/paper_greedy_spinup" \
  --save-state "$out/paper_greedy_spinup/state.ckp"

echo "== plant micro-benchmarks (Google Benchmark, median of 5) =="
"$build/bin/plant_benchmark" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/plant_benchmark.json" --benchmark_out_format=json >"$out/plant_benchmark.txt"
/usr/bin/python3 bench/summarize_plant.py "$out/plant_benchmark.json" "$out/paper_greedy_spinup/summary.json" \
  | tee "$out/plant_summary.md"
