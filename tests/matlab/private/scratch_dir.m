function d = scratch_dir(name)
% SCRATCH_DIR  A new empty folder under TMPDIR (the build's test-tmp), named for the test.
d = fullfile(env_or_fail('TMPDIR'), name);
if exist(d, 'dir')
  confirm_recursive_rmdir(false, 'local');
  rmdir(d, 's');
end
mkdir(d);
end
