# The git commit of the source tree, refreshed at every build (written into run summaries).
set(WFLAB_GIT_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/git_version.cpp)
add_custom_target(wflab_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${WFLAB_GIT_VERSION_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_git_version.cmake
  BYPRODUCTS ${WFLAB_GIT_VERSION_CPP}
  COMMENT "" VERBATIM)
