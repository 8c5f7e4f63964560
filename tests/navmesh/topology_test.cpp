#include <gtest/gtest.h>

TEST(Placeholder_topology, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
