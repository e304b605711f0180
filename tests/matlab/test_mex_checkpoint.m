function test_mex_checkpoint()
% A checkpoint saved from Octave loads in the CLI, in Python and in Octave, and each continues
% bit-identically to the uninterrupted Octave run; a CLI checkpoint loads in Octave.
src = env_or_fail('WFLAB_SOURCE_DIR');
case_file = fullfile(src, 'cases', 'paper_3x3.yaml');
d = scratch_dir('matlab_checkpoint');
ckpt = fullfile(d, 'octave_50.ckpt');
c = wflab_case(case_file);
n = numel(c.farm.turbines);
ct = 1.5;
yaw = [20 0 -10 0 0 0 0 0 0];

sim = wflab_simulator(c);
wflab_advance(sim, 50, 2, 0);
wflab_save_state(sim, ckpt);
P = zeros(50, n);
U = zeros(50, n);
for k = 1:50
  [p, u] = wflab_step(sim, ct, yaw);
  P(k, :) = p';
  U(k, :) = u';
end

% The CLI continues from the Octave checkpoint.
run_cli(sprintf('run --case "%s" --load-state "%s" --duration 50 --ct 1.5 --yaw=20,0,-10,0,0,0,0,0,0 --out "%s" --save-state "%s" --quiet', ...
                case_file, ckpt, fullfile(d, 'cli'), fullfile(d, 'cli_100.ckpt')));
cli = read_csv(fullfile(d, 'cli', 'timeseries.csv'));
for t = 1:n
  assert_bits(cli.(sprintf('P_%d_W', t)), P(:, t), sprintf('CLI from the Octave checkpoint, P_%d_W', t));
  assert_bits(cli.(sprintf('U_%d_ms', t)), U(:, t), sprintf('CLI from the Octave checkpoint, U_%d_ms', t));
end

% Octave continues from its own checkpoint, and loads the CLI's final one.
again = wflab_load_state(c, ckpt);
for k = 1:50
  [p, u] = wflab_step(again, ct, yaw);
  assert_bits(p', P(k, :), sprintf('Octave from its checkpoint, step %d', k));
end
fa = wflab_fields(again);
fs = wflab_fields(sim);
from_cli = wflab_fields(wflab_load_state(c, fullfile(d, 'cli_100.ckpt')));
for name = {'u', 'v', 'p'}
  assert_bits(fa.(name{1}), fs.(name{1}), ['Octave from its checkpoint, ' name{1}]);
  assert_bits(from_cli.(name{1}), fs.(name{1}), ['the CLI''s final checkpoint in Octave, ' name{1}]);
end
if from_cli.time_s ~= 100 || from_cli.step ~= 100
  error('test:fail', 'the CLI checkpoint reads t = %g s, step %g (expected 100, 100)', from_cli.time_s, from_cli.step);
end

% Python continues from the Octave checkpoint.
pypath = getenv('PYTHONPATH');
if isempty(pypath)
  printf('test_mex_checkpoint: no PYTHONPATH (Python package not built): Python part skipped\n');
else
  out = fullfile(d, 'python.csv');
  script = fullfile(d, 'continue.py');
  fid = fopen(script, 'w');
  fprintf(fid, ['import sys, wflab\n' ...
                's = wflab.Simulator.load_state(wflab.Case.from_yaml(sys.argv[1]), sys.argv[2])\n' ...
                'with open(sys.argv[3], "w") as f:\n' ...
                '    f.write(",".join(["P_%%d_W" %% (t + 1) for t in range(s.n_turbines)]) + "\\n")\n' ...
                '    for k in range(50):\n' ...
                '        p, u = s.step(1.5, [20, 0, -10, 0, 0, 0, 0, 0, 0])\n' ...
                '        f.write(",".join(repr(float(x)) for x in p) + "\\n")\n']);
  fclose(fid);
  [status, msg] = system(sprintf('"%s" "%s" "%s" "%s" "%s" 2>&1', env_or_fail('WFLAB_PYTHON'), script, case_file, ckpt, out));
  if status ~= 0
    error('test:fail', 'Python from the Octave checkpoint exited %d: %s', status, msg);
  end
  py = read_csv(out);
  for t = 1:n
    assert_bits(py.(sprintf('P_%d_W', t)), P(:, t), sprintf('Python from the Octave checkpoint, P_%d_W', t));
  end
end

% wflab_run from the checkpoint with a controller's settings = `wflab run --load-state --set`.
run_cli(sprintf(['run --case "%s" --load-state "%s" --duration 20 --controller sfo --set step_yaw_deg=30 ' ...
                 '--set step_ct=0.25 --out "%s" --quiet'], case_file, ckpt, fullfile(d, 'sfo')));
sfo_cli = read_csv(fullfile(d, 'sfo', 'timeseries.csv'));
ts = wflab_run(c, 'controller', 'sfo', 'duration', 20, 'state', ckpt, 'compare_greedy', false, ...
               'settings', struct('step_yaw_deg', 30, 'step_ct', 0.25));
for name = {'t_s', 'P_total_W', 'CT_1', 'yaw_1_deg', 'yaw_4_deg', 'P_9_W'}
  assert_bits(ts.(name{1}), sfo_cli.(name{1}), ['wflab_run sfo from the checkpoint vs the CLI, ' name{1}]);
end
if ts.yaw_1_deg(end) == 0
  error('test:fail', 'SFO did not move the yaw of turbine 1 in 20 s');
end

% A checkpoint of another case is refused with the CLI's message.
other = c;
other.inflow.u_ms = 9;
expect_error(@() wflab_load_state(other, ckpt), 'wflab:config', 'path', ckpt);
printf('test_mex_checkpoint: Octave checkpoint -> CLI, Python, Octave: 50 further steps bit-identical\n');
end
