# The estimation study of issue 23 (docs/estimation.md, "The study"; `make bench-estimation`, not
# part of `make bench`): SFO and AMPC-RTI on the plant's state (`perfect`, the paper's setting)
# against the EnKF on power alone (enkf_power) and on power plus the nacelle anemometers
# (enkf_power_u), and ESC (model-free) for reference, after a 6000 s greedy spin-up, in four
# situations:
#   (a) the paper case;
#   (b) model mismatch: the plant on 100 x 50 with c_f 10 % high; the controller on the paper grid;
#   (c) the direction_swing scenario;
#   (d) the trip_t5 scenario;
# Run lengths: SFO and ESC 3000 s (the scenario's 2400 s in (c)), AMPC-RTI 1000 s (the bench's
# length for it: its update costs about 100 times SFO's). AMPC-RTI runs the bench's main row's
# settings (the author's rule, controllers.md §2.3a). Every estimator other than perfect runs
# with wind_preview: persistence (no forecast of the wind). Each row's gain is against greedy
# from the same state under the same wind and the same trip. 28 runs; see docs/estimation.md for
# the time it takes.
name: estimation_study
description: SFO, AMPC-RTI on perfect vs EnKF state (power; power + rotor u), ESC; paper, mismatch, direction swing, T5 trip
base_case: ../paper_3x3.yaml
spinup_s: 6000
scenarios:
  # (a) the paper case
  - {controller: {name: sfo, label: sfo_perfect}, estimator: perfect, duration_s: 3000}
  - {controller: {name: sfo, label: sfo_enkf_power}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 3000}
  - {controller: {name: sfo, label: sfo_enkf_power_u}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 3000}
  - {controller: {name: ampc_rti, label: ampc_perfect, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: perfect, duration_s: 1000}
  - {controller: {name: ampc_rti, label: ampc_enkf_power, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 1000}
  - {controller: {name: ampc_rti, label: ampc_enkf_power_u, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 1000}
  - {controller: {name: esc, label: esc}, estimator: perfect, duration_s: 3000}
  # (b) model mismatch: the plant on 100 x 50 with c_f 10 % high; the controller on the paper grid
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: sfo, label: sfo_perfect}, estimator: perfect, duration_s: 3000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: sfo, label: sfo_enkf_power}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 3000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: sfo, label: sfo_enkf_power_u}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 3000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: ampc_rti, label: ampc_perfect, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: perfect, duration_s: 1000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: ampc_rti, label: ampc_enkf_power, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 1000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: ampc_rti, label: ampc_enkf_power_u, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 1000}
  - {domain.nx: 100, domain.ny: 50, turbine.force_scale: 2.09, mismatch.case: ../paper_3x3.yaml, controller: {name: esc, label: esc}, estimator: perfect, duration_s: 3000}
  # (c) the direction_swing scenario
  - {scenario: direction_swing, controller: {name: sfo, label: sfo_perfect}, estimator: perfect, duration_s: 2400}
  - {scenario: direction_swing, controller: {name: sfo, label: sfo_enkf_power}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 2400}
  - {scenario: direction_swing, controller: {name: sfo, label: sfo_enkf_power_u}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 2400}
  - {scenario: direction_swing, controller: {name: ampc_rti, label: ampc_perfect, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: perfect, duration_s: 1000}
  - {scenario: direction_swing, controller: {name: ampc_rti, label: ampc_enkf_power, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 1000}
  - {scenario: direction_swing, controller: {name: ampc_rti, label: ampc_enkf_power_u, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 1000}
  - {scenario: direction_swing, controller: {name: esc, label: esc}, estimator: perfect, duration_s: 2400}
  # (d) the trip_t5 scenario
  - {scenario: trip_t5, controller: {name: sfo, label: sfo_perfect}, estimator: perfect, duration_s: 3000}
  - {scenario: trip_t5, controller: {name: sfo, label: sfo_enkf_power}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 3000}
  - {scenario: trip_t5, controller: {name: sfo, label: sfo_enkf_power_u}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 3000}
  - {scenario: trip_t5, controller: {name: ampc_rti, label: ampc_perfect, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: perfect, duration_s: 1000}
  - {scenario: trip_t5, controller: {name: ampc_rti, label: ampc_enkf_power, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power.yaml, duration_s: 1000}
  - {scenario: trip_t5, controller: {name: ampc_rti, label: ampc_enkf_power_u, settings: {step_normalisation: shared, init_step_ct: 4, dp_norm: 0.002, freeze_rule: author, ct_rate_limit_per_step: 0.4, prediction_first_step_relaxed: true}}, estimator: enkf, estimator_config: ../estimators/enkf_power_rotor_u.yaml, duration_s: 1000}
  - {scenario: trip_t5, controller: {name: esc, label: esc}, estimator: perfect, duration_s: 3000}
