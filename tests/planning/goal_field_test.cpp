#include "baked_models.hpp"

#include "throng/core/timer.hpp"
#include "throng/planning/flat_astar.hpp"
#include "throng/planning/goal_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace throng::planning {
namespace {

using test::baked;
using test::random_cell_point;

void expect_consistent(const navmesh::NavMesh& n, const PathResult& path, std::uint32_t start_cell,
                       std::uint32_t goal_cell, double radius) {
  ASSERT_TRUE(path.found);
  ASSERT_EQ(path.cells.front(), start_cell);
  ASSERT_EQ(path.cells.back(), goal_cell);
  ASSERT_EQ(path.portals.size() + 1, path.cells.size());
  for (std::size_t i = 0; i < path.portals.size(); ++i) {
    const auto& portal = n.cells.portals[path.portals[i]];
    const bool joins = (portal.cells[0] == path.cells[i] && portal.cells[1] == path.cells[i + 1]) ||
                       (portal.cells[1] == path.cells[i] && portal.cells[0] == path.cells[i + 1]);
    ASSERT_TRUE(joins) << "portal " << path.portals[i] << " does not join the cells around it";
    ASSERT_GE(portal.width, 2 * radius);
  }
}

// The field's paths are the flat planner's optimum: the same graph, the same costs.
void compare_with_flat(const std::string& model, int agents, std::uint64_t seed) {
  const navmesh::NavMesh& n = baked(model);
  Rng rng(seed);
  const double radius = 0.25;
  const test::CellPoint goal = random_cell_point(n, rng);
  Stopwatch build_watch;
  const GoalField field(n, goal.point, goal.cell, radius);
  const double build_s = build_watch.seconds();
  FlatPlanner flat(n);
  double field_s = 0, flat_s = 0;
  int reachable = 0;
  for (int i = 0; i < agents; ++i) {
    const test::CellPoint start = random_cell_point(n, rng);
    Stopwatch w;
    const PathResult from_field = field.path_from(start.point, start.cell);
    field_s += w.seconds();
    w.restart();
    const PathResult from_flat = flat.find_path({start.point, goal.point, start.cell, goal.cell, radius});
    flat_s += w.seconds();
    ASSERT_EQ(from_field.found, from_flat.found) << model << " agent " << i;
    if (!from_field.found) continue;
    ++reachable;
    expect_consistent(n, from_field, start.cell, goal.cell, radius);
    EXPECT_NEAR(from_field.roadmap_length, from_flat.roadmap_length, 1e-6 * std::max(1.0, from_flat.roadmap_length));
    EXPECT_NEAR(field.distance_from(start.point, start.cell), from_field.roadmap_length, 1e-6 * std::max(1.0, from_field.roadmap_length));
  }
  EXPECT_GT(reachable, agents / 2);
  std::cout << model << ": " << agents << " agents to one goal: field build " << build_s * 1e3 << " ms + "
            << field_s / agents * 1e6 << " us per agent; flat A* " << flat_s / agents * 1e6 << " us per agent; "
            << "ratio (field build + paths) / (A* per agent) = " << (build_s + field_s) / flat_s << "\n";
}

TEST(GoalField, PathsEqualTheFlatOptimumOnTheBuilding) { compare_with_flat("building", 2000, 11); }
TEST(GoalField, PathsEqualTheFlatOptimumOnTheStadium) { compare_with_flat("stadium", 500, 12); }
TEST(GoalField, PathsEqualTheFlatOptimumOnTheCity) { compare_with_flat("city", 300, 13); }

TEST(GoalField, StartInTheGoalCellWalksStraight) {
  const navmesh::NavMesh& n = baked("building");
  Rng rng(3);
  const test::CellPoint goal = random_cell_point(n, rng);
  const GoalField field(n, goal.point, goal.cell, 0.25);
  const Vec2 start = goal.point;
  const PathResult path = field.path_from(start, goal.cell);
  ASSERT_TRUE(path.found);
  EXPECT_TRUE(path.portals.empty());
  EXPECT_NEAR(path.roadmap_length, 0, 1e-12);
}

TEST(GoalField, WideAgentsFindNoWayThroughNarrowDoors) {
  // The building's office doors are 0.9-1.2 m: an agent of radius 0.7 fits
  // through none of them, so most of the floor cannot reach a goal in a corridor.
  const navmesh::NavMesh& n = baked("building");
  Rng rng(5);
  const test::CellPoint goal = random_cell_point(n, rng);
  const GoalField narrow(n, goal.point, goal.cell, 0.25), wide(n, goal.point, goal.cell, 0.7);
  int narrow_reach = 0, wide_reach = 0;
  for (int i = 0; i < 500; ++i) {
    const test::CellPoint s = random_cell_point(n, rng);
    narrow_reach += narrow.path_from(s.point, s.cell).found;
    wide_reach += wide.path_from(s.point, s.cell).found;
  }
  EXPECT_GT(narrow_reach, wide_reach);
  EXPECT_LE(wide.settled_key_points(), narrow.settled_key_points());
}

}  // namespace
}  // namespace throng::planning
