function v = env_or_fail(name)
% ENV_OR_FAIL  The environment variable `name` (set by ctest, tests/CMakeLists.txt).
v = getenv(name);
if isempty(v)
  error('test:env', 'environment variable %s is not set (run through ctest)', name);
end
end
