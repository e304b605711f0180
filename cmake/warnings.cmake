# Warnings live on one interface target linked by every wflab target (STYLE §11).
add_library(wflab_warnings INTERFACE)
target_compile_options(wflab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(WFLAB_WERROR)
  target_compile_options(wflab_warnings INTERFACE -Werror)
endif()
if(WFLAB_SANITIZE)
  target_compile_options(wflab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(wflab_warnings INTERFACE -fsanitize=address,undefined)
endif()
