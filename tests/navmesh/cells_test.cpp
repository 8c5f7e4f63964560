#include <gtest/gtest.h>

TEST(Placeholder_cells, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
