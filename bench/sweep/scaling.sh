#!/usr/bin/env bash
# The sweep's scaling and overhead targets (issue 13): wall time of bench/sweep/scaling_16.yaml
# serial, with --jobs 2 and under mpirun -np 3 (2 worker ranks), and the coordinator's overhead
# per scenario from bench/sweep/overhead_64.yaml. Usage: bash bench/sweep/scaling.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
out=bench/out/sweep_scaling
rm -rf "$out"
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
t() { local s=$(date +%s.%N); "$@" > /dev/null 2> "$out/last.log" || [ $? -eq 3 ]; echo "$(date +%s.%N) - $s" | bc; }
# The spin-up is shared: make it once so that every timing below is the 16 scenarios only.
"$build/bin/wflab" sweep bench/sweep/scaling_16.yaml --out "$out/warm" --quiet --no-figures
for mode in serial jobs2 mpi3; do
  rm -rf "$out/$mode"; mkdir -p "$out/$mode"; cp -r "$out/warm/spinups" "$out/warm/sweep.json" "$out/$mode/"
done
ts=$(t "$build/bin/wflab" sweep bench/sweep/scaling_16.yaml --out "$out/serial" --no-figures)
tj=$(t "$build/bin/wflab" sweep bench/sweep/scaling_16.yaml --out "$out/jobs2" --jobs 2 --no-figures)
cj=$(grep -o 'coordinator [0-9.]* ms' "$out/last.log" || true)
tm=$(t mpirun -np 3 --oversubscribe "$build/bin/wflab" sweep bench/sweep/scaling_16.yaml --out "$out/mpi3" --no-figures)
cm=$(grep -o 'coordinator [0-9.]* ms' "$out/last.log" || true)
to=$(t "$build/bin/wflab" sweep bench/sweep/overhead_64.yaml --out "$out/overhead1" --no-figures)
toj=$(t "$build/bin/wflab" sweep bench/sweep/overhead_64.yaml --out "$out/overhead2" --jobs 2 --no-figures)
coj=$(grep -o 'coordinator [0-9.]* ms' "$out/last.log" || true)
# The machine's own floor for N = 2: one plain `wflab run` of a scenario alone, then two of them
# side by side (no sweep, no coordinator), five times interleaved; the median ratio of the pair's
# wall time to the single run's. Two cores that slow each other down (shared caches, memory, other
# tenants) put the sweep's ratio at least this high whatever the scheduler does.
ck=$(ls "$out"/warm/spinups/*/state.ckp | head -1)
one() { "$build/bin/wflab" run --case cases/sweeps/small_row.yaml --controller sfo --duration 3000 --load-state "$ck" --out "$out/floor_$1" --quiet; }
ratios=()
for i in 1 2 3 4 5; do
  a=$(t one a)
  b=$(t bash -c "$(declare -f one); build='$build' ck='$ck' out='$out'; one b & one c; wait")
  ratios+=("$(echo "scale=4; $b / $a" | bc)")
done
floor=$(printf '%s\n' "${ratios[@]}" | sort -n | sed -n 3p)
# Workers kept busy: the scenarios' own wall times summed, over (workers x the sweep's wall time).
busy() { /usr/bin/python3 -c "import json; d = json.load(open('$out/$1/results.json')); print(round(sum(r['wall_s'] for r in d['rows']), 2))"; }
bs=$(busy serial); bj=$(busy jobs2); bm=$(busy mpi3)
same=$(for m in serial jobs2 mpi3; do cut -d, -f1-12 "$out/$m/results.csv" | md5sum; done | sort -u | wc -l)
{
  echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "scaling_16 (16 x SFO 3000 s): serial $ts s, --jobs 2 $tj s (ratio to serial/2: $(echo "scale=3; $tj / ($ts / 2)" | bc); $cj per result), mpirun -np 3 $tm s (ratio $(echo "scale=3; $tm / ($ts / 2)" | bc); $cm per result)"
  echo "sum of the scenarios' own wall times: serial $bs s, --jobs 2 $bj s (workers busy $(echo "scale=3; $bj / (2 * $tj)" | bc) of the time), mpirun $bm s (busy $(echo "scale=3; $bm / (2 * $tm)" | bc))"
  echo "machine floor: two plain wflab runs side by side take $floor x one alone (median of 5: ${ratios[*]}); sweep ratio over floor: --jobs 2 $(echo "scale=3; $tj / ($ts / 2) / $floor" | bc), mpirun $(echo "scale=3; $tm / ($ts / 2) / $floor" | bc)"
  echo "overhead_64 (64 one-step runs): serial $to s ($(echo "scale=1; 1000 * $to / 64" | bc) ms per scenario, everything included), --jobs 2 $toj s ($coj per result)"
  echo "results.csv metrics identical across serial, --jobs 2, mpirun: $([ "$same" = 1 ] && echo yes || echo NO)"
} | tee "$out/scaling.txt"
