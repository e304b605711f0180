function mex_step_overhead(case_file, out_dir, spinup_s, steps, reps)
% MEX_STEP_OVERHEAD  The overhead of a plant step from Octave over the C++ step (issue 27 target:
% <= 10 %), at the greedy steady state of the paper case.
%
%   octave-cli --eval "addpath('build/matlab'); addpath('bench/matlab'); mex_step_overhead()"
%   mex_step_overhead(case_file, out_dir, spinup_s, steps, reps)
%
% The greedy state: `spinup_s` seconds of greedy inputs from uniform flow (default 6000, the
% paper's spin-up), saved as a checkpoint. Each repetition, interleaved, from that same state
% (so every variant does the same plant work):
%   cpp   wflab_advance(sim, steps, 2, 0): the plant stepped in one C++ loop (no Octave per step)
%   mex   `steps` calls of wflab_mex('step', id, 2, 0): the gateway alone
%   step  `steps` calls of wflab_step(sim, 2, 0): what a user calls (the MEX function, reading the
%         handle object's id with mxGetProperty)
%   step_id  `steps` calls of wflab_step(id, 2, 0) with id = sim.id (no property read per call)
% Reports the median time per step of each over the repetitions and the ratios to cpp, into
% out_dir/step_overhead.md and .json (default bench/out/matlab).
if nargin < 1 || isempty(case_file), case_file = 'cases/paper_3x3.yaml'; end
if nargin < 2 || isempty(out_dir), out_dir = fullfile('bench', 'out', 'matlab'); end
if nargin < 3 || isempty(spinup_s), spinup_s = 6000; end
if nargin < 4 || isempty(steps), steps = 400; end
if nargin < 5 || isempty(reps), reps = 7; end
if ~exist(out_dir, 'dir'), mkdir(out_dir); end

c = wflab_case(case_file);
ckpt = fullfile(out_dir, 'greedy_state.ckpt');
sim = wflab_simulator(c);
tic;
wflab_advance(sim, round(spinup_s / c.time.dt_s), 2, 0);
fprintf('greedy spin-up %g s: %.1f s wall\n', spinup_s, toc);
wflab_save_state(sim, ckpt);
clear sim

names = {'cpp', 'mex', 'step', 'step_id'};
t = zeros(reps, numel(names));
for r = 1:reps
  for v = 1:numel(names)
    sim = wflab_load_state(c, ckpt);
    id = sim.id;
    switch names{v}
      case 'cpp'
        tic;
        wflab_advance(sim, steps, 2, 0);
        t(r, v) = toc / steps;
      case 'mex'
        tic;
        for k = 1:steps
          wflab_mex('step', id, 2, 0);
        end
        t(r, v) = toc / steps;
      case 'step'
        tic;
        for k = 1:steps
          wflab_step(sim, 2, 0);
        end
        t(r, v) = toc / steps;
      case 'step_id'
        tic;
        for k = 1:steps
          wflab_step(id, 2, 0);
        end
        t(r, v) = toc / steps;
    end
    clear sim
  end
end
med = median(t, 1);
[~, host] = system('uname -srm');
[~, cpu] = system('grep -m1 "model name" /proc/cpuinfo | cut -d: -f2');
load_avg = fileread('/proc/loadavg');
lines = {sprintf('# Octave step overhead at the greedy state (%s)', c.name), '', ...
         sprintf('Machine: %s, %s; Octave %s; %d steps x %d interleaved repetitions from the state after %g s of greedy inputs.', ...
                 strtrim(cpu), strtrim(host), version(), steps, reps, spinup_s), '', ...
         sprintf('Load average at the end: %s (the ratios compare variants of the same run).', strtrim(load_avg)), '', ...
         '| variant | median per step [ms] | vs cpp | overhead per call [us] |', '|---|---|---|---|'};
for v = 1:numel(names)
  lines{end + 1} = sprintf('| %s | %.4f | %+.1f %% | %.1f |', names{v}, 1e3 * med(v), 100 * (med(v) / med(1) - 1), ...
                           1e6 * (med(v) - med(1)));
end
lines{end + 1} = '';
lines{end + 1} = sprintf('Target (issue 27): step <= 10 %% over cpp: %s.', ...
                         ifelse_text(med(3) / med(1) - 1 <= 0.10, 'met', 'NOT met'));
text = strjoin(lines, sprintf('\n'));
fprintf('%s\n', text);
fid = fopen(fullfile(out_dir, 'step_overhead.md'), 'w');
fprintf(fid, '%s\n', text);
fclose(fid);
res = struct('case', c.name, 'steps', steps, 'reps', reps, 'spinup_s', spinup_s, 'cpu', strtrim(cpu), ...
             'host', strtrim(host), 'load_average', strtrim(load_avg), 'octave', version(), 'median_step_s', struct('cpp', med(1), 'mex', med(2), 'step', med(3), 'step_id', med(4)), ...
             'overhead_step_vs_cpp', med(3) / med(1) - 1, 'overhead_mex_vs_cpp', med(2) / med(1) - 1, 'all_s', t);
fid = fopen(fullfile(out_dir, 'step_overhead.json'), 'w');
fprintf(fid, '%s\n', jsonencode(res));
fclose(fid);
delete(ckpt);
end

function s = ifelse_text(cond, a, b)
if cond
  s = a;
else
  s = b;
end
end
