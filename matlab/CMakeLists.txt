# The MEX interface for GNU Octave (docs/matlab.md): build/matlab/wflab_mex.mex and the wflab_*.m
# functions beside it, so that `addpath('build/matlab')` in Octave is all a user needs.
#
# Built with Octave's MEX headers (mex.h) from mkoctfile (Debian liboctave-dev); without
# mkoctfile it is skipped with a status line (the rest of wflab builds as before). The same sources
# build against MATLAB with its `mex` command (docs/matlab.md). Not in sanitizer builds: a
# sanitized module cannot be loaded into an unsanitized Octave (as the Python package).
if(WFLAB_SANITIZE)
  message(STATUS "wflab MEX interface: skipped (WFLAB_SANITIZE=${WFLAB_SANITIZE})")
  return()
endif()
find_program(WFLAB_MKOCTFILE mkoctfile)
find_program(WFLAB_OCTAVE_CLI octave-cli)
if(NOT WFLAB_MKOCTFILE)
  message(STATUS "wflab MEX interface: skipped (no mkoctfile; install liboctave-dev to build it)")
  return()
endif()
execute_process(COMMAND ${WFLAB_MKOCTFILE} -p OCTINCLUDEDIR OUTPUT_VARIABLE oct_incdir
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE oct_rc)
if(NOT oct_rc EQUAL 0 OR NOT EXISTS "${oct_incdir}/mex.h")
  message(STATUS "wflab MEX interface: skipped (mkoctfile gives no mex.h: '${oct_incdir}')")
  return()
endif()
message(STATUS "wflab MEX interface: building with ${oct_incdir}/mex.h")

set(WFLAB_MATLAB_DIR ${CMAKE_BINARY_DIR}/matlab)
add_library(wflab_mex MODULE src/wflab_mex.cpp src/handles.cpp src/mx_convert.cpp)
target_include_directories(wflab_mex SYSTEM PRIVATE ${oct_incdir})
target_link_libraries(wflab_mex PRIVATE wflab::wflab wflab_warnings)
# As mkoctfile --mex links: Octave's symbols are resolved when the module is loaded, the module's
# own bind to itself (-Bsymbolic).
target_link_options(wflab_mex PRIVATE -Wl,-Bsymbolic)
set_target_properties(wflab_mex PROPERTIES PREFIX "" SUFFIX ".mex" LIBRARY_OUTPUT_DIRECTORY ${WFLAB_MATLAB_DIR})
# wflab_step is the same library under a second name (a symbolic link: one loaded copy, one handle
# table); matlab/wflab_step.m holds its help text.
add_custom_command(TARGET wflab_mex POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink wflab_mex.mex ${WFLAB_MATLAB_DIR}/wflab_step.mex VERBATIM)

file(GLOB WFLAB_M_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.m)
set(WFLAB_M_COPIES)
foreach(src ${WFLAB_M_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${WFLAB_MATLAB_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${WFLAB_MATLAB_DIR}/${name}
    DEPENDS ${src} COMMENT "matlab/${name}" VERBATIM)
  list(APPEND WFLAB_M_COPIES ${WFLAB_MATLAB_DIR}/${name})
endforeach()
add_custom_target(wflab_matlab_files ALL DEPENDS ${WFLAB_M_COPIES})
add_dependencies(wflab_mex wflab_matlab_files)
set(WFLAB_HAVE_MEX ON PARENT_SCOPE)
