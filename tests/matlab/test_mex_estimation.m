function test_mex_estimation()
% wflab_run with 'estimator_config' and 'faults' given as structs equals `wflab run
% --estimator-config FILE --faults FILE` with the same settings, bit for bit (SFO on an EnKF with a
% warm-up, a trip of T5 and a drop-out of T2's sensors), and bad settings are the CLI's errors.
case_file = fullfile(env_or_fail('WFLAB_SOURCE_DIR'), 'cases', 'paper_3x3.yaml');
d = scratch_dir('matlab_estimation');
est_file = fullfile(d, 'est.yaml');
fid = fopen(est_file, 'w');
fprintf(fid, 'warmup_s: 5\nenkf: {members: 4, initial_inflow_u_ms: 7.5, seed: 3}\nmeasurements:\n  power: {sigma_w: 2.0e4}\n');
fclose(fid);
faults_file = fullfile(d, 'faults.yaml');
fid = fopen(faults_file, 'w');
fprintf(fid, 'faults:\n  - {type: trip, turbine: 5, from_s: 10, to_s: 20}\n  - {type: dropout, turbine: 2, from_s: 0, to_s: 15}\n');
fclose(fid);
run_cli(sprintf(['run --case "%s" --duration 30 --controller sfo --estimator enkf --estimator-config "%s" ' ...
                 '--faults "%s" --out "%s" --quiet'], case_file, est_file, faults_file, fullfile(d, 'cli')));
cli = read_csv(fullfile(d, 'cli', 'timeseries.csv'));

est = struct('warmup_s', 5, 'enkf', struct('members', 4, 'initial_inflow_u_ms', 7.5, 'seed', 3), ...
             'measurements', struct('power', struct('sigma_w', 2e4)));
faults = struct('type', {'trip', 'dropout'}, 'turbine', {5, 2}, 'from_s', {10, 0}, 'to_s', {20, 15});
[ts, summary] = wflab_run(case_file, 'controller', 'sfo', 'duration', 30, 'estimator', 'enkf', ...
                          'estimator_config', est, 'faults', faults);
for name = {'P_total_W', 'P_5_W', 'CT_5', 'CT_1', 'yaw_1_deg', 'est_rmse_u_ms', 'est_inflow_u_ms', 'faults_active'}
  assert_bits(ts.(name{1}), cli.(name{1}), ['wflab_run ' name{1} ' vs the CLI']);
end
if numel(summary.faults) ~= 2 || summary.estimation.settings.warmup_s ~= 5
  error('test:fail', 'summary: %d faults, warmup_s %g (expected 2, 5)', numel(summary.faults), summary.estimation.settings.warmup_s);
end
% The file names work as the CLI's flags do.
ts2 = wflab_run(case_file, 'controller', 'sfo', 'duration', 30, 'estimator', 'enkf', ...
                'estimator_config', est_file, 'faults', faults_file);
assert_bits(ts2.P_total_W, cli.P_total_W, 'wflab_run with the files vs the CLI');
% One fault as a 1x1 struct.
ts3 = wflab_run(case_file, 'duration', 30, 'faults', struct('type', 'trip', 'turbine', 5, 'from_s', 10, 'to_s', 20));
if ts3.CT_5(15) ~= 0 || ts3.CT_5(5) == 0
  error('test:fail', 'a 1x1 trip struct: CT_5 %g at 15 s and %g at 5 s (expected 0 and not 0)', ts3.CT_5(15), ts3.CT_5(5));
end

expect_error(@() wflab_run(case_file, 'duration', 10, 'estimator', 'enkf', 'estimator_config', struct('enkf', struct('members', 1))), ...
             'wflab:config', 'enkf.members', 'N >= 2');
expect_error(@() wflab_run(case_file, 'duration', 10, 'faults', struct('type', 'trip', 'turbine', 12, 'from_s', 0, 'to_s', 5)), ...
             'wflab:config', 'turbine', '12');
expect_error(@() wflab_run(case_file, 'duration', 10, 'faults', 3), 'wflab:config', 'faults', 'struct array');
end
