#include <gtest/gtest.h>

TEST(Placeholder_cell_locator, ReplacedByTheTests) { GTEST_SKIP() << "not written yet"; }
