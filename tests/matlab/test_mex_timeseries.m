function test_mex_timeseries()
% 100 steps from uniform flow from Octave (wflab_step, wflab_advance, wflab_run) equal the CLI's
% timeseries.csv and fields.csv bit for bit, on the paper case.
case_file = fullfile(env_or_fail('WFLAB_SOURCE_DIR'), 'cases', 'paper_3x3.yaml');
d = scratch_dir('matlab_timeseries');
run_cli(sprintf('run --case "%s" --duration 100 --out "%s" --quiet', case_file, fullfile(d, 'open')));
run_cli(sprintf('run --case "%s" --duration 100 --controller greedy --out "%s" --quiet', case_file, fullfile(d, 'greedy')));
cli = read_csv(fullfile(d, 'open', 'timeseries.csv'));
c = wflab_case(case_file);
n = numel(c.farm.turbines);
if n ~= 9 || numel(cli.t_s) ~= 100
  error('test:fail', 'paper case: %d turbines, %d CLI rows (expected 9, 100)', n, numel(cli.t_s));
end

sim = wflab_simulator(c);
P = zeros(100, n);
U = zeros(100, n);
for k = 1:100
  [p, u] = wflab_step(sim, 2, zeros(n, 1));
  if ~isequal(size(p), [n 1]) || ~isequal(size(u), [n 1])
    error('test:fail', 'wflab_step returns %s and %s, expected %d x 1 columns', mat2str(size(p)), mat2str(size(u)), n);
  end
  P(k, :) = p';
  U(k, :) = u';
end
for t = 1:n
  assert_bits(P(:, t), cli.(sprintf('P_%d_W', t)), sprintf('wflab_step P_%d_W vs the CLI', t));
  assert_bits(U(:, t), cli.(sprintf('U_%d_ms', t)), sprintf('wflab_step U_%d_ms vs the CLI', t));
end

% The final fields in WFSim's orientation (x along the first index) against fields.csv.
f = wflab_fields(sim);
if f.time_s ~= 100 || f.step ~= 100 || ~isequal(size(f.u), [c.domain.nx c.domain.ny])
  error('test:fail', 'fields: t = %g s, step %g, u %s (expected 100, 100, %d x %d)', f.time_s, f.step, ...
        mat2str(size(f.u)), c.domain.nx, c.domain.ny);
end
fc = read_csv(fullfile(d, 'open', 'fields.csv'));
idx = sub2ind(size(f.u), fc.i, fc.j);
assert_bits(f.u(idx), fc.u_ms, 'wflab_fields u vs fields.csv');
assert_bits(f.v(idx), fc.v_ms, 'wflab_fields v vs fields.csv');
assert_bits(f.x_m(fc.i), fc.x_m, 'wflab_fields x_m vs fields.csv');
assert_bits(f.y_m(fc.j), fc.y_m, 'wflab_fields y_m vs fields.csv');

% wflab_advance: the same state as the step loop.
sim2 = wflab_simulator(c);
[p100, u100] = wflab_advance(sim2, 100, 2, 0);
assert_bits(p100, P(end, :)', 'wflab_advance last powers');
assert_bits(u100, U(end, :)', 'wflab_advance last rotor velocities');
f2 = wflab_fields(sim2);
assert_bits(f2.u, f.u, 'wflab_advance u');
assert_bits(f2.p, f.p, 'wflab_advance p');

% wflab_run with greedy: harness::run_case, every column of the CLI's run but the timing.
[ts, summary, final] = wflab_run(c, 'controller', 'greedy', 'duration', 100);
g = read_csv(fullfile(d, 'greedy', 'timeseries.csv'));
names = fieldnames(g);
if ~isequal(sort(fieldnames(ts)), sort(names))
  error('test:fail', 'wflab_run columns %s, the CLI''s %s', strjoin(fieldnames(ts)', ','), strjoin(names', ','));
end
for k = 1:numel(names)
  if ~strcmp(names{k}, 'update_s')
    assert_bits(ts.(names{k}), g.(names{k}), ['wflab_run ' names{k} ' vs the CLI']);
  end
end
assert_bits(ts.P_5_W, P(:, 5), 'wflab_run greedy vs wflab_step');
if ~strcmp(summary.controller.name, 'greedy')
  error('test:fail', 'summary.controller.name = %s', summary.controller.name);
end
ff = wflab_fields(final);
assert_bits(ff.u, f.u, 'wflab_run final state u');
printf('test_mex_timeseries: 100 steps, %d turbines: wflab_step, wflab_advance, wflab_run = CLI bit for bit\n', n);
end
