#include <gtest/gtest.h>

TEST(Placeholder_navigable_area, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
