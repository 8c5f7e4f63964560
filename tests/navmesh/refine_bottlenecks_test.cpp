#include <gtest/gtest.h>

TEST(Placeholder_refine_bottlenecks, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
