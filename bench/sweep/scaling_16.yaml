# 16 scenarios of equal length (SFO with 1 % power noise, 16 seeds, 3000 s each after one shared
# spin-up) for the sweep's scaling target (bench/sweep/scaling.sh): 2 workers <= 1.1 x serial / 2.
name: scaling_16
base_case: ../../cases/sweeps/small_row.yaml
spinup_s: 300
duration_s: 3000
fixed: {controller: sfo, noise.power_rel_sigma: 0.01}
dimensions:
  noise.seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
