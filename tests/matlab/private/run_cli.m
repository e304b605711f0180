function out = run_cli(args)
% RUN_CLI  Runs the wflab CLI (WFLAB_CLI) with `args`; fails the test unless it exits 0.
cmd = sprintf('"%s" %s 2>&1', env_or_fail('WFLAB_CLI'), args);
[status, out] = system(cmd);
if status ~= 0
  error('test:cli', 'wflab %s exited %d: %s', args, status, out);
end
end
