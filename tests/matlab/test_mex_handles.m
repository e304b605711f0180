function test_mex_handles()
% Handles own their C++ objects: a stale or wrong handle is the error wflab:handle, never a
% crash; bad input is wflab:config / wflab:io with the CLI's message.
src = env_or_fail('WFLAB_SOURCE_DIR');
case_file = fullfile(src, 'cases', 'single_turbine_small.yaml');
c = wflab_case(case_file);
base = wflab_mex('live');

sim = wflab_simulator(c);
copy = sim;                      % a second reference to the same object
clear sim
wflab_step(copy, 2, 0);          % still alive: copy holds it
if wflab_mex('live') ~= base + 1
  error('test:fail', '%d live objects, expected %d', wflab_mex('live'), base + 1);
end
delete(copy);                    % freed now; the variable is a stale handle
expect_error(@() wflab_step(copy, 2, 0), 'wflab:handle', 'stale');
expect_error(@() wflab_fields(copy), 'wflab:handle', 'stale');
expect_error(@() wflab_save_state(copy, 'x.ckpt'), 'wflab:handle', 'stale');
if wflab_mex('live') ~= base
  error('test:fail', '%d live objects after delete, expected %d', wflab_mex('live'), base);
end
clear copy                       % its delete() runs again on a freed object: nothing happens

% Going out of scope frees the object.
make_and_drop(c);
if wflab_mex('live') ~= base
  error('test:fail', 'a simulator made inside a function outlives it (%d live)', wflab_mex('live'));
end

% Not a handle, another kind of handle, a made-up id.
expect_error(@() wflab_step(42, 2, 0), 'wflab:handle', 'not a wflab handle');
expect_error(@() wflab_step(uint64(12345), 2, 0), 'wflab:handle', 'stale');
st = wflab_steady(c);
expect_error(@() wflab_step(st, 2, 0), 'wflab:handle', 'steady');
sim = wflab_simulator(c);
expect_error(@() wflab_steady_solve(sim, 2, 0), 'wflab:handle', 'simulator');

% Clearing the MEX file frees every object: the handles made before are stale, not dangling.
held = sim;
clear wflab_mex
expect_error(@() wflab_step(held, 2, 0), 'wflab:handle', 'stale');
expect_error(@() wflab_steady_solve(st, 2, 0), 'wflab:handle', 'stale');
if wflab_mex('live') ~= 0
  error('test:fail', '%d live objects after clear wflab_mex', wflab_mex('live'));
end
clear held sim st
% The same for clearing wflab_step (the second name of the same MEX library).
sim = wflab_simulator(c);
wflab_step(sim);
clear wflab_step
expect_error(@() wflab_step(sim), 'wflab:handle', 'stale');
clear sim

% Errors with identifiers and the CLI's messages.
sim = wflab_simulator(c);
expect_error(@() wflab_step(sim, [2 2], 0), 'wflab:config', 'ct', 'one per turbine');
expect_error(@() wflab_step(sim, 20, 0), 'wflab:config', 'ct[0] = 20', 'C''_T in [0, 10]');
expect_error(@() wflab_step(sim, 2, 95), 'wflab:config', 'yaw_deg[0] = 95');
expect_error(@() wflab_step(sim, 'two', 0), 'wflab:config', 'ct', '''two''');
expect_error(@() wflab_run(c, 'duration', 10, 'controller', 'nope'), 'wflab:config', 'nope', 'greedy', 'sfo');
expect_error(@() wflab_run(c, 'duraton', 10), 'wflab:config', 'duraton', 'did you mean ''duration''');
expect_error(@() wflab_run(c, 'duration', 10.5), 'wflab:config', 'duration');
expect_error(@() wflab_run(c, 'duration', 10, 'estimator', 'oracle'), 'wflab:config', 'oracle');
expect_error(@() wflab_save_state(sim, fullfile(src, 'no_such_folder', 'x', 'y.ckpt')), 'wflab:io', 'no_such_folder');
expect_error(@() wflab_load_state(c, fullfile(src, 'README.md')), 'wflab:config', 'README.md');
expect_error(@() wflab_mex('no_such_command'), 'wflab:config', 'no_such_command', 'step');
expect_error(@() wflab_mex('step'), 'wflab:handle', 'not a wflab handle');

% A bad case: the same message as the CLI's (wflab check-config), with the identifier.
d = scratch_dir('matlab_handles');
bad_file = fullfile(d, 'bad.yaml');
text = strrep(fileread(case_file), 'nx:', 'nxx:');
fid = fopen(bad_file, 'w');
fprintf(fid, '%s', text);
fclose(fid);
[status, cli_out] = system(sprintf('"%s" check-config "%s" 2>&1', env_or_fail('WFLAB_CLI'), bad_file));
if status ~= 2
  error('test:fail', 'wflab check-config of a bad case exited %d (expected 2): %s', status, cli_out);
end
err = expect_error(@() wflab_case(bad_file), 'wflab:config', 'nxx');
if ~strcmp(['wflab: error: ' err.message], strtrim(cli_out))
  error('test:fail', 'message differs from the CLI''s:\n  octave: %s\n  cli:    %s', err.message, strtrim(cli_out));
end
% A numerical failure: wflab:numerical with the CLI's message; the simulator keeps its state.
div_file = fullfile(d, 'diverges.yaml');
text = strrep(strrep(fileread(case_file), 'u_ms: 8.0', 'u_ms: 1.0e6'), 'dt_s: 1.0', 'dt_s: 100.0');
fid = fopen(div_file, 'w');
fprintf(fid, '%s', text);
fclose(fid);
[status, cli_out] = system(sprintf('"%s" run --case "%s" --duration 100 --ct 10 --out "%s" --quiet 2>&1', ...
                                   env_or_fail('WFLAB_CLI'), div_file, fullfile(d, 'div_run')));
cli_lines = strsplit(strtrim(cli_out), "\n");
if status ~= 3
  error('test:fail', 'wflab run of a diverging case exited %d (expected 3): %s', status, cli_out);
end
div = wflab_simulator(div_file);
err = expect_error(@() wflab_step(div, 10, 0), 'wflab:numerical', 'numerical failure at step 1', 'diverged');
if ~strcmp(['wflab: ' err.message], cli_lines{1})
  error('test:fail', 'numerical message differs from the CLI''s:\n  octave: %s\n  cli:    %s', err.message, cli_lines{1});
end
fd = wflab_fields(div);
if fd.step ~= 0 || fd.time_s ~= 0
  error('test:fail', 'after a failed step the simulator is at step %g, t = %g s (expected 0, 0)', fd.step, fd.time_s);
end
printf('test_mex_handles: stale, wrong and foreign handles -> wflab:handle; errors carry identifiers\n');
end

function make_and_drop(c)
sim = wflab_simulator(c);
wflab_step(sim);
end
