add_library(wflab)
add_library(wflab::wflab ALIAS wflab)
target_include_directories(wflab PUBLIC ${CMAKE_SOURCE_DIR}/src)
# nlohmann_json is public: io/case_json.hpp returns nlohmann::json (yaml-cpp stays private).
target_link_libraries(wflab PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE wflab_warnings
  wflab_suitesparse yaml-cpp NLopt::nlopt Threads::Threads)
target_sources(wflab PRIVATE ${WFLAB_GIT_VERSION_CPP})
add_dependencies(wflab wflab_git_version)
target_compile_definitions(wflab PRIVATE WFLAB_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  WFLAB_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(solver)
add_subdirectory(io)
add_subdirectory(control)
add_subdirectory(optim)
add_subdirectory(estimation)
add_subdirectory(harness)
add_subdirectory(sweep)
