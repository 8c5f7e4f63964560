#include "throng/navmesh/measure.hpp"

#include <gtest/gtest.h>

namespace throng::navmesh {
namespace {

// Two 5 x 10 m cells side by side: a 10 x 10 m room with a portal at x = 5.
CellMesh square_room() {
  CellMesh m;
  m.vertices = {{0, 0}, {5, 0}, {10, 0}, {10, 10}, {5, 10}, {0, 10}};
  m.level_heights = {0};
  m.cells = {{{0, 1, 4, 5}, {-1, 0, -1, -1}, 0, 50}, {{1, 2, 3, 4}, {-1, -1, -1, 0}, 0, 50}};
  m.portals = {{1, 4, {0, 1}, 10}};
  return m;
}

TEST(Measure, WallSegmentsLeaveOutPortals) {
  const auto walls = wall_segments(square_room());
  EXPECT_EQ(walls.size(), 6u);
  double length = 0;
  for (const auto& w : walls) length += w.length();
  EXPECT_DOUBLE_EQ(length, 40.0);
}

TEST(Measure, ErodedAreaShrinksByTheRadiusButNotAtPortals) {
  const CellMesh room = square_room();
  EXPECT_NEAR(eroded_area(room, 0.0, 0.05), 100.0, 0.5);
  // Eroding a square by r leaves (10 - 2r)^2; the portal between the two
  // cells is not a wall and must not erode.
  EXPECT_NEAR(eroded_area(room, 1.0, 0.05), 64.0, 0.5);
  EXPECT_NEAR(eroded_area(room, 2.5, 0.05), 25.0, 0.5);
  EXPECT_NEAR(eroded_area(room, 6.0, 0.05), 0.0, 1e-9);
}

}  // namespace
}  // namespace throng::navmesh
