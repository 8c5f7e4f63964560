#include <gtest/gtest.h>

TEST(Placeholder_navmesh_file, ReplacedByTheStageTests) { GTEST_SKIP() << "stage not written yet"; }
