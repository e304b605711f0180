#pragma once
/// @file Invariant checks (STYLE §6): WFLAB_DEMAND always on, WFLAB_ASSERT in debug builds and
/// in the sanitizer builds (WFLAB_KEEP_ASSERTS, set by CMake for WFLAB_SANITIZE).
#include <cstdio>
#include <cstdlib>

#define WFLAB_DEMAND(cond)                                                                 \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "wflab: internal invariant failed: %s (%s:%d)\n", #cond, __FILE__, \
                   __LINE__);                                                              \
      std::abort();                                                                        \
    }                                                                                      \
  } while (false)

#if defined(NDEBUG) && !defined(WFLAB_KEEP_ASSERTS)
#define WFLAB_ASSERT_ENABLED 0
#define WFLAB_ASSERT(cond) ((void)0)
#else
#define WFLAB_ASSERT_ENABLED 1
#define WFLAB_ASSERT(cond) WFLAB_DEMAND(cond)
#endif
