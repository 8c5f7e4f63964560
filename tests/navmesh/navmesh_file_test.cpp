#include <gtest/gtest.h>

TEST(Placeholder, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
