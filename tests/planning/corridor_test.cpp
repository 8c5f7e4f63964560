#include <gtest/gtest.h>

TEST(Placeholder_corridor, ReplacedByTheTests) { GTEST_SKIP() << "not written yet"; }
