add_executable(wflab_cli wflab/main.cpp wflab/run_command.cpp wflab/check_config_command.cpp
  wflab/progress.cpp wflab/bench_command.cpp wflab/bench_report.cpp wflab/bench_ampc_design.cpp wflab/steady_optimiser.cpp wflab/scenario_bench.cpp wflab/scenario_optimum.cpp wflab/plot_command.cpp wflab/optimize_command.cpp wflab/commands_file.cpp wflab/bench_optimum.cpp
  wflab/reference_command.cpp wflab/sweep_command.cpp wflab/sweep_workers.cpp)
set_target_properties(wflab_cli PROPERTIES OUTPUT_NAME wflab)
target_link_libraries(wflab_cli PRIVATE wflab::wflab wflab_warnings CLI11::CLI11)
# plots.py and the sweep's figures (python/wflab/sweep_plots.py) run with the package's Python (matplotlib only).
target_compile_definitions(wflab_cli PRIVATE WFLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" WFLAB_PYTHON="${WFLAB_PYTHON}"
  WFLAB_SWEEP_PLOTS="${CMAKE_SOURCE_DIR}/python/wflab/sweep_plots.py" WFLAB_PLOT_PYTHON="${WFLAB_PYTHON}")
if(WFLAB_WITH_MPI)
  target_sources(wflab_cli PRIVATE wflab/sweep_mpi.cpp)
  target_link_libraries(wflab_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(wflab_cli PRIVATE WFLAB_HAVE_MPI=1)
endif()
