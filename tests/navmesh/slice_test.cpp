#include <gtest/gtest.h>

TEST(Placeholder_slice, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
