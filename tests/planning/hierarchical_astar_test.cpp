#include <gtest/gtest.h>

TEST(Placeholder_hierarchical_astar, ReplacedByTheTests) { GTEST_SKIP() << "not written yet"; }
