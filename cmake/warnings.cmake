# Warnings live on one interface target linked by every wflab target (STYLE §11).
add_library(wflab_warnings INTERFACE)
target_compile_options(wflab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(WFLAB_WERROR)
  target_compile_options(wflab_warnings INTERFACE -Werror)
endif()
# Sanitizer builds (WFLAB_SANITIZE, CMakeLists.txt) also keep WFLAB_ASSERT on (core/assert.hpp):
# a check that NDEBUG would remove is exactly what a sanitizer run should exercise.
if(WFLAB_SANITIZE STREQUAL "thread")
  target_compile_options(wflab_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(wflab_warnings INTERFACE -fsanitize=thread)
  target_compile_definitions(wflab_warnings INTERFACE WFLAB_KEEP_ASSERTS)
elseif(WFLAB_SANITIZE)
  target_compile_options(wflab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(wflab_warnings INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(wflab_warnings INTERFACE WFLAB_KEEP_ASSERTS)
endif()
