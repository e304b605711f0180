function test_mex_help()
% Every function of the interface has help text (its H1 line names it), and wflab_step runs as
% the MEX function, not its help-only .m file.
names = {'wflab_case', 'wflab_case_from_wp', 'wflab_fingerprint', 'wflab_simulator', 'wflab_step', 'wflab_advance', ...
         'wflab_fields', 'wflab_save_state', 'wflab_load_state', 'wflab_run', 'wflab_steady', 'wflab_steady_solve', ...
         'wflab_controller_names', 'wflab_handle'};
for k = 1:numel(names)
  text = evalc(sprintf('help %s', names{k}));
  if isempty(strfind(text, upper(names{k}))) || numel(strsplit(strtrim(text), "\n")) < 2
    error('test:fail', 'help %s has no help text naming it: %s', names{k}, text);
  end
end
where = which('wflab_step');
if isempty(regexp(where, '\.mex$', 'once'))
  error('test:fail', 'wflab_step resolves to %s, not the MEX file', where);
end
printf('test_mex_help: %d functions documented; wflab_step is %s\n', numel(names), where);
end
