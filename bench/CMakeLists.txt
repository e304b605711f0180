add_executable(plant_benchmark micro/plant_benchmark.cpp)
target_link_libraries(plant_benchmark PRIVATE wflab::wflab wflab_warnings benchmark::benchmark)
target_include_directories(plant_benchmark PRIVATE ${CMAKE_SOURCE_DIR}/tests)
