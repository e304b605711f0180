#pragma once
/// @file Invariant checks (STYLE §6): WFLAB_DEMAND always on, WFLAB_ASSERT in debug builds.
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

#ifdef NDEBUG
#define WFLAB_ASSERT(cond) ((void)0)
#else
#define WFLAB_ASSERT(cond) WFLAB_DEMAND(cond)
#endif
