#include <gtest/gtest.h>

TEST(Placeholder_abstraction, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
