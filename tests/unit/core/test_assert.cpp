// The invariant checks of core/assert.hpp: WFLAB_DEMAND is always on; WFLAB_ASSERT is on in
// debug builds and in both sanitizer builds (issue 16: NDEBUG used to remove it there).
#include <gtest/gtest.h>

#include "wflab/core/assert.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
static_assert(WFLAB_ASSERT_ENABLED == 1, "a sanitizer build must keep WFLAB_ASSERT (CMake: WFLAB_KEEP_ASSERTS)");
#endif

TEST(AssertDeathTest, DemandAbortsWithTheConditionInEveryBuild) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(WFLAB_DEMAND(1 + 1 == 3), "internal invariant failed: 1 \\+ 1 == 3");
}

TEST(AssertDeathTest, AssertAbortsWhereItIsEnabled) {
#if WFLAB_ASSERT_ENABLED
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(WFLAB_ASSERT(2 < 1), "internal invariant failed: 2 < 1");
#else
  int evaluated = 0;
  WFLAB_ASSERT(++evaluated > 0);  // removed: the condition is not even evaluated
  EXPECT_EQ(evaluated, 0);
  GTEST_SKIP() << "WFLAB_ASSERT is compiled out in this build (NDEBUG without WFLAB_KEEP_ASSERTS)";
#endif
}
