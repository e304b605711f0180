# One line per test file (STYLE §11). Labels: quick (default) and long (excluded from the
# sanitizer build).
wflab_add_test(unit/model test_grid)
wflab_add_test(unit/io test_case_config)
wflab_add_test(unit/io test_suggest)
