# One line per test file (STYLE §11). One label each: quick (the default), long (excluded from the
# sanitizer builds) or smoke: a quick test that checks a tool runs end to end and writes parseable
# output (the bench, the figures), not a fact about the results (`ctest -L smoke`; ctest's -LE long
# and plain runs include it). One label: gtest_discover_tests (CMake 3.25) cannot pass a list.
# Every test's scratch files go under this build's own temporary folder (TMPDIR), so test runs of
# two checkouts on one machine never share a folder (the tests name theirs by test name).
set(WFLAB_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${WFLAB_TEST_TMPDIR})
wflab_add_test(unit/core test_atomic_file)
wflab_add_test(unit/core test_assert)
wflab_add_test(unit/model test_grid)
wflab_add_test(unit/model test_turbine)
wflab_add_test(unit/model test_wind_farm_model)
wflab_add_test(unit/model test_horizon_warm_start)
wflab_add_test(unit/solver test_klu_solver)
wflab_add_test(unit/solver test_ilu0)
wflab_add_test(unit/solver test_amg)
wflab_add_test(unit/solver test_cholmod_factor)
wflab_add_test(unit/control test_sfo)
wflab_add_test(unit/io test_case_config)
wflab_add_test(unit/io test_checkpoint)
wflab_add_test(unit/io test_output)
wflab_add_test(unit/io test_csv)
wflab_add_test(unit/core test_suggest)
wflab_add_test(unit/core test_number)
wflab_add_test(unit/io test_case_layout)
wflab_add_test(unit/io test_yaml_tree)
wflab_add_test(unit/control test_esc)
wflab_add_test(unit/control test_yaw_actuator)
wflab_add_test(physics test_flow_physics)
wflab_add_test(physics test_linearization)
wflab_add_test(physics test_own_rotors)
wflab_add_test(physics test_steady_residual LABELS long)
wflab_add_test(physics test_sfo_sensitivity LABELS long)
wflab_add_test(regression test_paper_early_steps)
wflab_add_test(regression test_paper_spin_up LABELS long)
wflab_add_test(regression test_sfo_paper_case LABELS long)
wflab_add_test(physics test_restart_and_solvers LABELS long)
wflab_add_test(physics test_esc_closed_loop LABELS long)
wflab_add_test(cli test_cli)
wflab_add_test(cli test_plots LABELS smoke)
wflab_add_test(cli test_bench LABELS smoke)
wflab_add_test(cli test_bench_ampc_design LABELS long)
wflab_add_test(cli test_optimize)
wflab_add_test(cli test_ampc_initial_guess LABELS long)
wflab_add_test(cli test_first_use)
wflab_add_test(unit/harness test_closed_loop)
wflab_add_test(unit/harness test_perturbations)
wflab_add_test(unit/harness test_run_summary)
wflab_add_test(unit/harness test_run_case)
wflab_add_test(unit/harness test_loads)
wflab_add_test(unit/harness test_faults)
wflab_add_test(physics test_thrust)
wflab_add_test(cli test_sweep)
wflab_add_test(cli test_sweep_workers)  # the scheduler of apps/wflab, compiled in
target_sources(cli_test_sweep_workers PRIVATE ${CMAKE_SOURCE_DIR}/apps/wflab/sweep_workers.cpp)
target_include_directories(cli_test_sweep_workers PRIVATE ${CMAKE_SOURCE_DIR}/apps/wflab)
wflab_add_test(cli test_sweep_mpi LABELS long)
wflab_add_test(unit/sweep test_sweep_plan)
wflab_add_test(unit/solver test_linear_solvers)
wflab_add_test(physics test_horizon_gradient)
wflab_add_test(unit/control test_ampc_rti)
wflab_add_test(physics test_ampc_terminal)
wflab_add_test(physics test_inflow_schedule)
wflab_add_test(physics test_steady_optimum LABELS long)
wflab_add_test(physics test_wfsim_linear)
wflab_add_test(unit/optim test_steady_optimizer)
wflab_add_test(unit/optim test_moving_optimum)
wflab_add_test(physics test_moving_optimum LABELS long)
wflab_add_test(unit/estimation test_analysis)
wflab_add_test(unit/estimation test_enkf)
wflab_add_test(cli test_estimation)
wflab_add_test(physics test_enkf_twin LABELS long)

# The Python package's tests (pytest from Debian's python3-pytest, for WFLAB_PYTHON), one ctest
# per file; not in the sanitizer build (WFLAB_BUILD_PYTHON=OFF there).
if(WFLAB_BUILD_PYTHON)
  foreach(name test_case test_simulator test_closed_loop test_steady test_env test_examples test_records test_interrupt test_first_use)
    add_test(NAME python_${name}
      COMMAND ${WFLAB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${name}.py)
    set_tests_properties(python_${name} PROPERTIES LABELS quick TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WFLAB_CLI=$<TARGET_FILE:wflab_cli>;WFLAB_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;TMPDIR=${WFLAB_TEST_TMPDIR}")
  endforeach()
endif()

# The MEX interface's checks through octave-cli (docs/matlab.md), one ctest per file of
# tests/matlab/; only when the MEX file is built (matlab/CMakeLists.txt: mkoctfile found, no sanitizer).
if(WFLAB_HAVE_MEX AND WFLAB_OCTAVE_CLI)
  set(mex_env "WFLAB_CLI=$<TARGET_FILE:wflab_cli>;WFLAB_SOURCE_DIR=${CMAKE_SOURCE_DIR};TMPDIR=${WFLAB_TEST_TMPDIR}")
  if(WFLAB_BUILD_PYTHON)
    string(APPEND mex_env ";WFLAB_PYTHON=${WFLAB_PYTHON};PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  endif()
  foreach(name test_mex_timeseries test_mex_checkpoint test_mex_wp test_mex_handles test_mex_memory test_mex_help test_mex_steady test_mex_estimation)
    add_test(NAME matlab_${name} COMMAND ${WFLAB_OCTAVE_CLI} --no-gui --norc --quiet --eval
      "addpath('${CMAKE_BINARY_DIR}/matlab'); addpath('${CMAKE_CURRENT_SOURCE_DIR}/matlab'); ${name}")
    set_tests_properties(matlab_${name} PROPERTIES LABELS quick TIMEOUT 300 ENVIRONMENT "${mex_env}")
  endforeach()
  # The example of docs/matlab.md runs as written (200 s of the paper case).
  add_test(NAME matlab_example_wfsim_style_loop COMMAND ${WFLAB_OCTAVE_CLI} --no-gui --norc --quiet --eval
    "addpath('${CMAKE_BINARY_DIR}/matlab'); addpath('${CMAKE_SOURCE_DIR}/examples/matlab'); wfsim_style_loop(200)")
  set_tests_properties(matlab_example_wfsim_style_loop PROPERTIES LABELS quick TIMEOUT 300)
elseif(WFLAB_HAVE_MEX)
  message(STATUS "wflab MEX tests: skipped (no octave-cli)")
endif()

# The layering of docs/architecture.md: an include against it fails this test.
add_test(NAME architecture_layers COMMAND ${WFLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(architecture_layers PROPERTIES LABELS quick)

# docs/cases.md and docs/controllers.md are generated from the code (make docs): stale ones fail.
add_test(NAME docs_reference_up_to_date
  COMMAND ${WFLAB_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/make_reference_docs.py $<TARGET_FILE:wflab_cli> --check)
set_tests_properties(docs_reference_up_to_date PROPERTIES LABELS quick)

# Every relative link of README.md and docs/ resolves.
add_test(NAME docs_links COMMAND ${WFLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS quick)
if(WFLAB_BUILD_PYTHON)
  # The command blocks of README.md and docs/ marked <!-- runnable --> run as written.
  add_test(NAME docs_runnable_blocks
    COMMAND ${WFLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_blocks.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${WFLAB_PYTHON})
  set_tests_properties(docs_runnable_blocks PROPERTIES LABELS quick TIMEOUT 900)
endif()
# The sweep's MPI check runs the CLI under mpiexec when wflab is built with MPI.
if(WFLAB_WITH_MPI)
  target_compile_definitions(cli_test_sweep PRIVATE WFLAB_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  target_compile_definitions(cli_test_sweep_mpi PRIVATE WFLAB_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
