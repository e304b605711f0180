# One line per test file (STYLE §11). Labels: quick (default) and long (excluded from the
# sanitizer build).
wflab_add_test(unit/model test_grid)
wflab_add_test(unit/core test_atomic_file)
wflab_add_test(unit/io test_checkpoint)
wflab_add_test(unit/io test_output)
