add_executable(wflab_cli wflab/main.cpp wflab/run_command.cpp wflab/check_config_command.cpp
  wflab/progress.cpp wflab/bench_command.cpp wflab/bench_report.cpp wflab/scenario_bench.cpp wflab/plot_command.cpp wflab/reference_command.cpp)
set_target_properties(wflab_cli PROPERTIES OUTPUT_NAME wflab)
target_link_libraries(wflab_cli PRIVATE wflab::wflab wflab_warnings CLI11::CLI11)
target_compile_definitions(wflab_cli PRIVATE WFLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" WFLAB_PYTHON="${WFLAB_PYTHON}")
