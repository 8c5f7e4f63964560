#include <gtest/gtest.h>

TEST(Placeholder_flat_astar, ReplacedByTheTests) { GTEST_SKIP() << "not written yet"; }
