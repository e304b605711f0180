# One line per test file (STYLE §11). Labels: quick (default) and long (excluded from the
# sanitizer build).
wflab_add_test(unit/core test_atomic_file)
wflab_add_test(unit/model test_grid)
wflab_add_test(unit/model test_turbine)
wflab_add_test(unit/model test_wind_farm_model)
wflab_add_test(unit/solver test_klu_solver)
wflab_add_test(unit/io test_case_config)
wflab_add_test(unit/io test_checkpoint)
wflab_add_test(unit/io test_output)
wflab_add_test(unit/io test_suggest)
wflab_add_test(physics test_flow_physics)
wflab_add_test(regression test_paper_early_steps)
wflab_add_test(regression test_paper_spin_up LABELS long)
