function test_mex_memory()
% 1000 create/step/clear cycles leave the process's memory flat: the resident set (VmRSS of
% /proc/self/status) after them is within 4 MB of the one after 100 warm-up cycles (one leaked
% simulator of this case per cycle would add about 0.3 MB, 1000 times: 1000 simulators kept alive
% added 300 MB of VmRSS here).
case_file = fullfile(env_or_fail('WFLAB_SOURCE_DIR'), 'cases', 'single_turbine_small.yaml');
c = wflab_case(case_file);
base = wflab_mex('live');
cycle(c, 100);
rss0 = rss_kb();
tic;
cycle(c, 1000);
seconds = toc;
rss1 = rss_kb();
growth_mb = (rss1 - rss0) / 1024;
printf('test_mex_memory: VmRSS %.1f MB after 100 warm-up cycles, %.1f MB after 1000 more (%+.2f MB, %.1f s)\n', ...
       rss0 / 1024, rss1 / 1024, growth_mb, seconds);
if wflab_mex('live') ~= base
  error('test:fail', '%d live objects after the cycles, expected %d', wflab_mex('live'), base);
end
if growth_mb > 4
  error('test:fail', 'memory grew by %.2f MB over 1000 create/step/clear cycles', growth_mb);
end
end

function cycle(c, n)
for k = 1:n
  sim = wflab_simulator(c);
  wflab_step(sim, 2, 0);
  clear sim
end
end

function kb = rss_kb()
s = fileread('/proc/self/status');
t = regexp(s, 'VmRSS:\s*(\d+)\s*kB', 'tokens', 'once');
kb = str2double(t{1});
end
