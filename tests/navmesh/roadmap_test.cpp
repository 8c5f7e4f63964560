#include <gtest/gtest.h>

TEST(Placeholder_roadmap, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
