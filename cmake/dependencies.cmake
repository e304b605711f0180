# All dependencies come from Debian's packages (the Makefile installs them if missing).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# NLopt (Debian libnlopt-dev): the bound-constrained optimiser of optim/ (wflab optimize).
find_package(NLopt CONFIG QUIET)
if(NOT NLopt_FOUND)
  message(FATAL_ERROR "NLopt not found: wflab optimize needs it (Debian: apt-get install libnlopt-dev, or scripts/install_deps.sh)")
endif()

# SuiteSparse 5.x on Debian ships no CMake config: locate KLU and its companions directly.
find_path(SUITESPARSE_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib klu umfpack cholmod amd colamd btf suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
add_library(wflab_suitesparse INTERFACE)
target_include_directories(wflab_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(wflab_suitesparse INTERFACE ${SUITESPARSE_LIBRARIES})

if(WFLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(WFLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# MPI for `mpirun -np N wflab sweep` (OpenMPI from Debian). Only apps/ sees it (STYLE §12a): the
# library and `wflab sweep --jobs N` work without it. Default ON when MPI is found.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (the project enables no C compiler)
find_package(MPI COMPONENTS CXX QUIET)
option(WFLAB_WITH_MPI "Build wflab sweep with MPI (mpirun -np N wflab sweep ...)" ${MPI_CXX_FOUND})
if(WFLAB_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "WFLAB_WITH_MPI=ON but no MPI was found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
endif()
