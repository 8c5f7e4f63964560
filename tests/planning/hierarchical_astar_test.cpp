// Hierarchical planning (L&D 2004 §3.3) against the flat reference: the same
// reachability, never shorter, within a few percent, valid corridors; on
// hand-made grids and on the baked scene models.
#include "baked_models.hpp"
#include "throng/core/timer.hpp"
#include "throng/planning/flat_astar.hpp"
#include "throng/planning/hierarchical_astar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

namespace throng::test {

using planning::FlatPlanner;
using planning::HierarchicalPlanner;
using planning::PathRequest;
using planning::PathResult;

// Defined in flat_astar_test.cpp, linked into the same test program.
struct GridDoor {
  std::uint32_t x = 0, y = 0;
  bool east = true;
  double width = 0.5;
};
navmesh::NavMesh grid_navmesh(const std::vector<std::string>& rows, const std::vector<GridDoor>& doors = {},
                              int keys_per_portal = 1, int max_node_boundary_keys = 32);
Vec2 cell_centre(const navmesh::NavMesh& navmesh, std::uint32_t cell);
PathRequest centre_request(const navmesh::NavMesh& navmesh, std::uint32_t start_cell, std::uint32_t goal_cell,
                           double radius);
std::string path_error(const navmesh::NavMesh& navmesh, const PathRequest& request, const PathResult& result);
std::uint32_t grid_cell(const std::vector<std::string>& rows, int x, int y);
CellPoint grid_point(const navmesh::NavMesh& navmesh, Rng& rng);

namespace {

constexpr double kTolerance = 1e-9;

TEST(HierarchicalPlanner, SameCellIsTheStraightSegment) {
  const auto navmesh = grid_navmesh({"....", "...."});
  HierarchicalPlanner planner(navmesh);
  const PathRequest request{{1.2, 0.2}, {1.7, 0.9}, 1, 1, 0.25};
  const PathResult result = planner.find_path(request);
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.cells, (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(result.portals.empty());
  EXPECT_NEAR(result.roadmap_length, (request.goal - request.start).norm(), 1e-12);
}

TEST(HierarchicalPlanner, TwoComponentsAreUnreachableForBoth) {
  const std::vector<std::string> rows{"...#...", "...#...", "...#..."};
  const auto navmesh = grid_navmesh(rows);
  FlatPlanner flat(navmesh);
  HierarchicalPlanner hierarchical(navmesh);
  const PathRequest request = centre_request(navmesh, grid_cell(rows, 0, 0), grid_cell(rows, 6, 2), 0.25);
  EXPECT_FALSE(flat.find_path(request).found);
  const PathResult result = hierarchical.find_path(request);
  EXPECT_FALSE(result.found);
  EXPECT_TRUE(result.cells.empty());
  // Within one part it does find its way.
  EXPECT_TRUE(hierarchical.find_path(centre_request(navmesh, grid_cell(rows, 0, 0), grid_cell(rows, 2, 2), 0.25)).found);
}

// A room split by a wall: the short way along the bottom row passes a 0.5 m
// door, the long way goes around through the top row's 1 m gaps.
TEST(HierarchicalPlanner, NarrowDoorSendsAWideAgentTheLongWay) {
  const std::vector<std::string> rows{".....", "..#..", "..#..", "..#..", "....."};
  const auto navmesh = grid_navmesh(rows, {{1, 0, true, 0.5}});
  FlatPlanner flat(navmesh);
  HierarchicalPlanner hierarchical(navmesh);
  const std::uint32_t start = grid_cell(rows, 0, 0), goal = grid_cell(rows, 4, 0);
  for (const double radius : {0.2, 0.3}) {
    const PathRequest request = centre_request(navmesh, start, goal, radius);
    const PathResult expected = flat.find_path(request), result = hierarchical.find_path(request);
    ASSERT_TRUE(expected.found);
    ASSERT_TRUE(result.found) << "radius " << radius;
    EXPECT_NEAR(result.roadmap_length, expected.roadmap_length, kTolerance) << "radius " << radius;
    EXPECT_EQ(path_error(navmesh, request, result), "") << "radius " << radius;
    if (radius < 0.25) EXPECT_NEAR(result.roadmap_length, 4.0, kTolerance);
    else EXPECT_GT(result.roadmap_length, 8.0);
  }
  EXPECT_FALSE(hierarchical.find_path(centre_request(navmesh, start, goal, 0.51)).found);
}

// A long dead-end corridor with a narrow door far inside: the stored
// traversals of the abstract cells around it cross the door, so a wide agent
// is only served when those cells are split (or the search leaves C_top).
TEST(HierarchicalPlanner, WideAgentFindsTheWideLoopAroundANarrowCorridor) {
  const std::vector<std::string> rows{
      "...........",
      ".#########.",
      ".#########.",
      "...........",
  };
  // Doors on the bottom row only: the top row stays wide.
  const auto navmesh = grid_navmesh(rows, {{3, 0, true, 0.4}, {6, 0, true, 0.4}});
  FlatPlanner flat(navmesh);
  HierarchicalPlanner hierarchical(navmesh);
  const std::uint32_t start = grid_cell(rows, 1, 0), goal = grid_cell(rows, 9, 0);
  const PathRequest request = centre_request(navmesh, start, goal, 0.25);
  const PathResult expected = flat.find_path(request), result = hierarchical.find_path(request);
  ASSERT_TRUE(expected.found);
  ASSERT_TRUE(result.found);
  EXPECT_NEAR(result.roadmap_length, expected.roadmap_length, kTolerance);
  EXPECT_EQ(path_error(navmesh, request, result), "");
  EXPECT_GT(result.roadmap_length, 12.0);  // up, along the top row, down
}

// Random grids with random doors, several radii, one and two key points per
// portal, and nodes that store no paths (a small max_node_boundary_keys):
// the hierarchical answer agrees with the flat one on reachability, is never
// shorter and is a valid corridor.
TEST(HierarchicalPlanner, AgreesWithFlatOnRandomGrids) {
  Rng rng(424242);
  int found = 0, unreachable = 0, equal = 0, queries = 0;
  for (int grid = 0; grid < 24; ++grid) {
    std::vector<std::string> rows(12, std::string(16, '.'));
    for (auto& row : rows)
      for (char& c : row)
        if (rng.uniform() < 0.28) c = '#';
    std::vector<GridDoor> doors;
    for (int d = 0; d < 25; ++d)
      doors.push_back({static_cast<std::uint32_t>(rng.below(15)), static_cast<std::uint32_t>(rng.below(11)),
                       rng.uniform() < 0.5, rng.uniform(0.3, 0.9)});
    std::sort(doors.begin(), doors.end(),
              [](const GridDoor& a, const GridDoor& b) { return std::tie(a.x, a.y, a.east) < std::tie(b.x, b.y, b.east); });
    doors.erase(std::unique(doors.begin(), doors.end(),
                            [](const GridDoor& a, const GridDoor& b) {
                              return a.x == b.x && a.y == b.y && a.east == b.east;
                            }),
                doors.end());
    const int keys = 1 + grid % 2;
    const int max_boundary_keys = grid % 3 == 0 ? 6 : 1 << 20;
    const auto navmesh = grid_navmesh(rows, doors, keys, max_boundary_keys);
    if (navmesh.cells.cells.size() < 2) continue;
    FlatPlanner flat(navmesh);
    HierarchicalPlanner hierarchical(navmesh);
    for (int q = 0; q < 80; ++q, ++queries) {
      const CellPoint a = grid_point(navmesh, rng), b = grid_point(navmesh, rng);
      const PathRequest request{a.point, b.point, a.cell, b.cell, rng.uniform(0.1, 0.4)};
      const PathResult expected = flat.find_path(request), result = hierarchical.find_path(request);
      ASSERT_EQ(result.found, expected.found) << "grid " << grid << " query " << q;
      if (!result.found) {
        ++unreachable;
        continue;
      }
      ++found;
      EXPECT_GE(result.roadmap_length, expected.roadmap_length - kTolerance) << "grid " << grid << " query " << q;
      if (result.roadmap_length <= expected.roadmap_length + kTolerance) ++equal;
      EXPECT_EQ(path_error(navmesh, request, result), "") << "grid " << grid << " query " << q;
    }
  }
  std::printf("random grids: %d queries, %d found, %d unreachable, %d as short as flat\n", queries, found,
              unreachable, equal);
  EXPECT_GT(unreachable, 0);
  EXPECT_GT(found, queries / 3);
}

TEST(HierarchicalPlanner, SameAnswerTwiceAndFromAFreshPlanner) {
  const navmesh::NavMesh& navmesh = baked("building");
  HierarchicalPlanner planner(navmesh);
  Rng rng(3);
  std::vector<PathRequest> requests;
  std::vector<PathResult> results;
  for (int q = 0; q < 100; ++q) {
    const CellPoint a = random_cell_point(navmesh, rng), b = random_cell_point(navmesh, rng);
    requests.push_back({a.point, b.point, a.cell, b.cell, q % 3 ? 0.25 : 0.6});
    results.push_back(planner.find_path(requests.back()));
  }
  HierarchicalPlanner fresh(navmesh);
  for (std::size_t q = requests.size(); q-- > 0;) {  // other order: no state leaks between queries
    const PathResult again = fresh.find_path(requests[q]);
    EXPECT_EQ(again.found, results[q].found);
    EXPECT_EQ(again.portals, results[q].portals);
    EXPECT_EQ(again.waypoints, results[q].waypoints);
    EXPECT_EQ(again.expanded_nodes, results[q].expanded_nodes);
  }
}

// The figures of one model: random queries, both planners.
struct Comparison {
  int queries = 0, compared = 0, found = 0, disagreements = 0, shorter = 0, invalid = 0;
  double ratio_sum = 0, worst_ratio = 1;
  double flat_expanded = 0, hierarchical_expanded = 0;
  double flat_us = 0, hierarchical_us = 0;
  std::string first_problem;
};

// `queries` hierarchical queries; the first `flat_queries` also run the flat
// reference and are compared with it.
Comparison compare_planners(const navmesh::NavMesh& navmesh, int queries, int flat_queries, double radius,
                            std::uint64_t seed) {
  FlatPlanner flat(navmesh);
  HierarchicalPlanner hierarchical(navmesh);
  Rng rng(seed);
  Comparison c;
  c.queries = queries;
  for (int q = 0; q < queries; ++q) {
    const CellPoint a = random_cell_point(navmesh, rng), b = random_cell_point(navmesh, rng);
    const PathRequest request{a.point, b.point, a.cell, b.cell, radius};
    Stopwatch watch;
    const PathResult result = hierarchical.find_path(request);
    c.hierarchical_us += watch.seconds() * 1e6;
    c.hierarchical_expanded += static_cast<double>(result.expanded_nodes);
    if (result.found) {
      if (const std::string error = path_error(navmesh, request, result); !error.empty()) {
        ++c.invalid;
        if (c.first_problem.empty()) c.first_problem = "query " + std::to_string(q) + ": " + error;
      }
    }
    if (q >= flat_queries) continue;
    ++c.compared;
    watch.restart();
    const PathResult expected = flat.find_path(request);
    c.flat_us += watch.seconds() * 1e6;
    c.flat_expanded += static_cast<double>(expected.expanded_nodes);
    if (expected.found != result.found) {
      ++c.disagreements;
      if (c.first_problem.empty())
        c.first_problem = "query " + std::to_string(q) + ": flat found " + std::to_string(expected.found);
      continue;
    }
    if (!expected.found) continue;
    if (const std::string error = path_error(navmesh, request, expected); !error.empty()) ++c.invalid;
    ++c.found;
    if (result.roadmap_length < expected.roadmap_length - kTolerance) ++c.shorter;
    const double ratio = expected.roadmap_length > 0 ? result.roadmap_length / expected.roadmap_length : 1.0;
    c.ratio_sum += ratio;
    c.worst_ratio = std::max(c.worst_ratio, ratio);
  }
  return c;
}

void report(const std::string& name, double radius, const Comparison& c) {
  std::printf(
      "%-9s r=%.2f: %d queries (%d against flat), %d found, agreement %.2f %%, mean ratio %.5f, worst %.4f\n"
      "          expanded flat %.1f / hierarchical %.1f; us per query flat %.1f / hierarchical %.1f"
      " (printed only: wall clock on a shared machine)\n",
      name.c_str(), radius, c.queries, c.compared, c.found,
      100.0 * (c.compared - c.disagreements) / std::max(1, c.compared), c.ratio_sum / std::max(1, c.found),
      c.worst_ratio, c.flat_expanded / std::max(1, c.compared), c.hierarchical_expanded / std::max(1, c.queries),
      c.flat_us / std::max(1, c.compared), c.hierarchical_us / std::max(1, c.queries));
}

void expect_quality(const Comparison& c) {
  EXPECT_EQ(c.disagreements, 0) << c.first_problem;
  EXPECT_EQ(c.shorter, 0);
  EXPECT_EQ(c.invalid, 0) << c.first_problem;
  ASSERT_GT(c.found, 0);
  EXPECT_LE(c.ratio_sum / c.found, 1.02);
}

TEST(HierarchicalPlanner, MatchesFlatOnTheBuilding) {
  const Comparison c = compare_planners(baked("building"), 10000, 10000, 0.25, 1001);
  report("building", 0.25, c);
  expect_quality(c);
}

// 0.6 m agents: the building's 0.9 m doors close for them, so many rooms
// become unreachable; both planners must say so for the same queries.
TEST(HierarchicalPlanner, MatchesFlatOnTheBuildingForWideAgents) {
  const Comparison c = compare_planners(baked("building"), 2000, 2000, 0.6, 1002);
  report("building", 0.6, c);
  expect_quality(c);
}

TEST(HierarchicalPlanner, MatchesFlatOnTheStadium) {
  const Comparison c = compare_planners(baked("stadium"), 10000, 10000, 0.25, 1003);
  report("stadium", 0.25, c);
  expect_quality(c);
}

// All 10,000 city queries are compared with the flat reference (about 0.2 ms
// each in a release build).
TEST(HierarchicalPlanner, MatchesFlatOnTheCity) {
  const Comparison c = compare_planners(baked("city"), 10000, 10000, 0.25, 1004);
  report("city", 0.25, c);
  expect_quality(c);
}

TEST(HierarchicalPlanner, MatchesFlatOnNavTest) {
  const Comparison c = compare_planners(baked("nav_test"), 2000, 2000, 0.25, 1005);
  report("nav_test", 0.25, c);
  expect_quality(c);
}

}  // namespace
}  // namespace throng::test
