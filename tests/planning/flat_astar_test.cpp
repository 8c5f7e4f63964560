// The reference planner (L&D 2004 §3.3, flat roadmap): hand-made grids
// whose answers are known, an independent Dijkstra as the optimum, and
// corridor validity on the baked models. Also defines the grid builder and
// the validity check that hierarchical_astar_test.cpp shares.
#include "baked_models.hpp"
#include "throng/navmesh/topology.hpp"
#include "throng/planning/flat_astar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace throng::test {

using planning::PathRequest;
using planning::PathResult;

// Shared with hierarchical_astar_test.cpp, which repeats these declarations.
// A door narrows the east (or north) edge of grid cell (x, y) to `width`
// metres around its middle; the rest of that edge is wall.
struct GridDoor {
  std::uint32_t x = 0, y = 0;
  bool east = true;
  double width = 0.5;
};
// Unit square cells; rows[0] is the top row, '.' is free and '#' an obstacle;
// cells are numbered row by row from the bottom. Baked with the navmesh
// stages themselves (topology, abstraction tree, roadmap).
navmesh::NavMesh grid_navmesh(const std::vector<std::string>& rows, const std::vector<GridDoor>& doors = {},
                              int keys_per_portal = 1, int max_node_boundary_keys = 32);
Vec2 cell_centre(const navmesh::NavMesh& navmesh, std::uint32_t cell);
PathRequest centre_request(const navmesh::NavMesh& navmesh, std::uint32_t start_cell, std::uint32_t goal_cell,
                           double radius);
std::string path_error(const navmesh::NavMesh& navmesh, const PathRequest& request, const PathResult& result);
std::uint32_t grid_cell(const std::vector<std::string>& rows, int x, int y);
// A random point inside a random cell of a grid_navmesh. (random_cell_point
// caches its table by the navmesh's address, which grids made one after the
// other in a loop share.)
CellPoint grid_point(const navmesh::NavMesh& navmesh, Rng& rng);

namespace {

// One edge of a grid cell's loop, cut where a door narrows it.
struct GridEdge {
  std::uint32_t from = 0, to = 0;
  bool shared = false;  // may become a portal (the neighbour is free; the door's span when there is one)
};

bool free_at(const std::vector<std::string>& rows, int x, int y) {
  const int height = static_cast<int>(rows.size()), width = static_cast<int>(rows.front().size());
  if (x < 0 || y < 0 || x >= width || y >= height) return false;
  return rows[static_cast<std::size_t>(height - 1 - y)][static_cast<std::size_t>(x)] == '.';
}

class GridBuilder {
 public:
  GridBuilder(const std::vector<std::string>& rows, const std::vector<GridDoor>& doors) : rows_(rows) {
    width_ = static_cast<std::uint32_t>(rows.front().size());
    height_ = static_cast<std::uint32_t>(rows.size());
    mesh_.level_heights = {0.0};
    for (std::uint32_t y = 0; y <= height_; ++y)
      for (std::uint32_t x = 0; x <= width_; ++x) mesh_.vertices.emplace_back(x, y);
    for (const GridDoor& door : doors) add_door(door);
  }

  navmesh::CellMesh build() {
    for (std::uint32_t y = 0; y < height_; ++y)
      for (std::uint32_t x = 0; x < width_; ++x)
        if (free_at(rows_, static_cast<int>(x), static_cast<int>(y))) add_cell(x, y);
    return std::move(mesh_);
  }

 private:
  std::uint32_t corner(std::uint32_t x, std::uint32_t y) const { return y * (width_ + 1) + x; }

  // A door on the edge between corners u and v: two vertices around its middle.
  void add_door(const GridDoor& door) {
    const std::uint32_t u = corner(door.x + (door.east ? 1 : 0), door.y + (door.east ? 0 : 1));
    const std::uint32_t v = corner(door.x + 1, door.y + 1);
    const Vec2 middle = (mesh_.vertices[u] + mesh_.vertices[v]) / 2;
    const Vec2 along = (mesh_.vertices[v] - mesh_.vertices[u]).normalized();
    const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
    mesh_.vertices.push_back(middle - along * door.width / 2);
    mesh_.vertices.push_back(middle + along * door.width / 2);
    doors_[std::minmax(u, v)] = {first, first + 1};
  }

  // The edge u -> v of a loop, cut at a door's vertices, in walking order.
  void append_edge(std::uint32_t u, std::uint32_t v, bool neighbour_free, std::vector<GridEdge>& out) const {
    const auto door = doors_.find(std::minmax(u, v));
    if (door == doors_.end()) {
      out.push_back({u, v, neighbour_free});
      return;
    }
    auto [near, far] = door->second;
    if (u > v) std::swap(near, far);
    out.push_back({u, near, false});
    out.push_back({near, far, neighbour_free});
    out.push_back({far, v, false});
  }

  void add_cell(std::uint32_t x, std::uint32_t y) {
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    std::vector<GridEdge> edges;
    append_edge(corner(x, y), corner(x + 1, y), free_at(rows_, ix, iy - 1), edges);
    append_edge(corner(x + 1, y), corner(x + 1, y + 1), free_at(rows_, ix + 1, iy), edges);
    append_edge(corner(x + 1, y + 1), corner(x, y + 1), free_at(rows_, ix, iy + 1), edges);
    append_edge(corner(x, y + 1), corner(x, y), free_at(rows_, ix - 1, iy), edges);
    navmesh::ConvexCell cell;
    cell.area = 1;
    const auto c = static_cast<std::uint32_t>(mesh_.cells.size());
    for (const GridEdge& edge : edges) {
      cell.vertices.push_back(edge.from);
      cell.edge_portal.push_back(edge.shared ? share(edge, c) : navmesh::CellMesh::kNoPortal);
    }
    mesh_.cells.push_back(std::move(cell));
  }

  // The portal of a shared edge: made by the first of its two cells,
  // completed by the second.
  std::int32_t share(const GridEdge& edge, std::uint32_t cell) {
    const auto key = std::minmax(edge.from, edge.to);
    const auto found = pending_.find(key);
    if (found == pending_.end()) {
      navmesh::Portal portal;
      portal.a = edge.from;
      portal.b = edge.to;
      portal.cells = {cell, cell};
      portal.width = (mesh_.vertices[edge.to] - mesh_.vertices[edge.from]).norm();
      const auto index = static_cast<std::int32_t>(mesh_.portals.size());
      mesh_.portals.push_back(portal);
      pending_[key] = index;
      return index;
    }
    mesh_.portals[static_cast<std::size_t>(found->second)].cells[1] = cell;
    return found->second;
  }

  const std::vector<std::string>& rows_;
  std::uint32_t width_ = 0, height_ = 0;
  navmesh::CellMesh mesh_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, std::uint32_t>> doors_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::int32_t> pending_;
};

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool cell_contains(const navmesh::CellMesh& mesh, std::uint32_t cell, const Vec2& p) {
  const navmesh::ConvexCell& c = mesh.cells[cell];
  for (std::size_t i = 0; i < c.vertices.size(); ++i) {
    const Vec2& a = mesh.vertices[c.vertices[i]];
    const Vec2& b = mesh.vertices[c.vertices[(i + 1) % c.vertices.size()]];
    if (cross(b - a, p - a) < -1e-7 * (b - a).norm()) return false;
  }
  return true;
}

bool on_portal(const navmesh::CellMesh& mesh, std::uint32_t portal, const Vec2& p) {
  const navmesh::Portal& q = mesh.portals[portal];
  return distance_to_segment(p, mesh.vertices[q.a], mesh.vertices[q.b]) < 1e-7;
}

}  // namespace

// Cells of a grid are numbered row by row from the bottom, free cells only.
std::uint32_t grid_cell(const std::vector<std::string>& rows, int x, int y) {
  std::uint32_t index = 0;
  for (int yy = 0; yy < static_cast<int>(rows.size()); ++yy)
    for (int xx = 0; xx < static_cast<int>(rows.front().size()); ++xx) {
      if (!free_at(rows, xx, yy)) continue;
      if (xx == x && yy == y) return index;
      ++index;
    }
  throw std::invalid_argument("grid_cell: not a free cell");
}

CellPoint grid_point(const navmesh::NavMesh& navmesh, Rng& rng) {
  const auto cell = static_cast<std::uint32_t>(rng.below(navmesh.cells.cells.size()));
  const Vec2& corner = navmesh.cells.vertices[navmesh.cells.cells[cell].vertices[0]];  // its lower left
  return {corner + Vec2(rng.uniform(0.01, 0.99), rng.uniform(0.01, 0.99)), cell};
}

navmesh::NavMesh grid_navmesh(const std::vector<std::string>& rows, const std::vector<GridDoor>& doors,
                              int keys_per_portal, int max_node_boundary_keys) {
  navmesh::NavMesh navmesh;
  navmesh.cells = GridBuilder(rows, doors).build();
  navmesh.params.key_points = keys_per_portal;
  navmesh.params.max_node_boundary_keys = max_node_boundary_keys;
  const navmesh::Topology topology = navmesh::build_topology(navmesh.cells);
  navmesh.tree = navmesh::build_abstraction(navmesh.cells, topology);
  navmesh.roadmap = navmesh::build_roadmap(navmesh.cells, navmesh.tree, navmesh.params);
  return navmesh;
}

Vec2 cell_centre(const navmesh::NavMesh& navmesh, std::uint32_t cell) {
  Vec2 sum = Vec2::Zero();
  const auto& loop = navmesh.cells.cells[cell].vertices;
  for (std::uint32_t v : loop) sum += navmesh.cells.vertices[v];
  return sum / static_cast<double>(loop.size());
}

PathRequest centre_request(const navmesh::NavMesh& navmesh, std::uint32_t start_cell, std::uint32_t goal_cell,
                           double radius) {
  return {cell_centre(navmesh, start_cell), cell_centre(navmesh, goal_cell), start_cell, goal_cell, radius};
}

// Empty when the result is a valid corridor for the request; else what is wrong.
std::string path_error(const navmesh::NavMesh& navmesh, const PathRequest& request, const PathResult& result) {
  const navmesh::CellMesh& mesh = navmesh.cells;
  std::ostringstream error;
  if (!result.found) return "not found";
  if (result.cells.empty() || result.cells.front() != request.start_cell || result.cells.back() != request.goal_cell)
    return "cells do not run from the start cell to the goal cell";
  if (result.portals.size() + 1 != result.cells.size()) return "portals and cells do not alternate";
  for (std::size_t i = 0; i < result.portals.size(); ++i) {
    const navmesh::Portal& portal = mesh.portals[result.portals[i]];
    const std::uint32_t a = result.cells[i], b = result.cells[i + 1];
    if (!((portal.cells[0] == a && portal.cells[1] == b) || (portal.cells[0] == b && portal.cells[1] == a)))
      error << "portal " << result.portals[i] << " does not join cells " << a << " and " << b << "; ";
    if (portal.width < 2 * request.radius) error << "portal " << result.portals[i] << " is too narrow; ";
  }
  const auto& points = result.waypoints;
  if (points.size() < 2 || points.front() != request.start || points.back() != request.goal)
    return "waypoints do not run from start to goal";
  // Every listed portal is met, in order, by a waypoint lying on it.
  std::size_t next = 1;
  for (std::uint32_t portal : result.portals) {
    while (next + 1 < points.size() && !on_portal(mesh, portal, points[next])) ++next;
    if (next + 1 >= points.size()) {
      error << "no waypoint on portal " << portal << "; ";
      break;
    }
    ++next;
  }
  // Every leg lies inside one listed cell (convex: both ends inside), the
  // cells taken in order.
  std::size_t cell = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    while (cell < result.cells.size() && !(cell_contains(mesh, result.cells[cell], points[i - 1]) &&
                                            cell_contains(mesh, result.cells[cell], points[i])))
      ++cell;
    if (cell == result.cells.size()) {
      error << "leg " << i << " lies in no listed cell; ";
      break;
    }
  }
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  if (std::abs(length - result.roadmap_length) > 1e-9 * std::max(1.0, length)) error << "roadmap_length is off; ";
  return error.str();
}

namespace {

using planning::FlatPlanner;

// The optimum by plain Dijkstra over the leaf roadmap, written apart from
// the planners: start and goal joined to their cells' open key points.
double reference_length(const navmesh::NavMesh& navmesh, const PathRequest& request) {
  if (request.start_cell == request.goal_cell) return (request.goal - request.start).norm();
  const navmesh::Roadmap& roadmap = navmesh.roadmap;
  const auto keys = roadmap.key_points.size();
  const auto open = [&](std::uint32_t key) {
    return navmesh.cells.portals[roadmap.key_points[key].portal].width >= 2 * request.radius;
  };
  std::vector<std::vector<std::pair<std::size_t, double>>> arcs(keys + 2);
  const auto join = [&](std::size_t a, std::size_t b, double length) {
    arcs[a].push_back({b, length});
    arcs[b].push_back({a, length});
  };
  for (std::uint32_t cell = 0; cell < navmesh.tree.leaf_count; ++cell)
    for (std::uint32_t i = roadmap.node_first_path[cell]; i < roadmap.node_first_path[cell + 1]; ++i)
      if (open(roadmap.paths[i].from) && open(roadmap.paths[i].to))
        join(roadmap.paths[i].from, roadmap.paths[i].to, roadmap.paths[i].length);
  for (std::uint32_t key = 0; key < keys; ++key) {
    if (!open(key)) continue;
    const auto& cells = navmesh.cells.portals[roadmap.key_points[key].portal].cells;
    const Vec2& p = roadmap.key_points[key].position;
    if (cells[0] == request.start_cell || cells[1] == request.start_cell) join(keys, key, (p - request.start).norm());
    if (cells[0] == request.goal_cell || cells[1] == request.goal_cell) join(key, keys + 1, (p - request.goal).norm());
  }
  std::vector<double> distance(keys + 2, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  distance[keys] = 0;
  queue.push({0.0, keys});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (const auto& [to, length] : arcs[v])
      if (d + length < distance[to]) queue.push({distance[to] = d + length, to});
  }
  return distance[keys + 1];
}

TEST(FlatPlanner, SameCellIsTheStraightSegment) {
  const auto navmesh = grid_navmesh({"...", "..."});
  FlatPlanner planner(navmesh);
  const PathRequest request{{0.2, 0.2}, {0.7, 0.9}, 0, 0, 0.25};
  const PathResult result = planner.find_path(request);
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.cells, (std::vector<std::uint32_t>{0}));
  EXPECT_TRUE(result.portals.empty());
  EXPECT_NEAR(result.roadmap_length, (request.goal - request.start).norm(), 1e-12);
  EXPECT_EQ(path_error(navmesh, request, result), "");
}

TEST(FlatPlanner, CorridorCrossesEveryPortalMiddle) {
  const std::vector<std::string> rows{"......"};
  const auto navmesh = grid_navmesh(rows);
  FlatPlanner planner(navmesh);
  const PathRequest request = centre_request(navmesh, 0, 5, 0.25);
  const PathResult result = planner.find_path(request);
  ASSERT_TRUE(result.found);
  EXPECT_EQ(result.cells, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(result.portals.size(), 5u);
  EXPECT_EQ(result.waypoints.size(), 7u);  // start, five portal middles, goal
  EXPECT_NEAR(result.roadmap_length, 5.0, 1e-12);
  EXPECT_EQ(path_error(navmesh, request, result), "");
}

TEST(FlatPlanner, TwoComponentsAreUnreachable) {
  const std::vector<std::string> rows{"..#..", "..#.."};
  const auto navmesh = grid_navmesh(rows);
  FlatPlanner planner(navmesh);
  const PathResult result = planner.find_path(centre_request(navmesh, grid_cell(rows, 0, 0), grid_cell(rows, 4, 1), 0.25));
  EXPECT_FALSE(result.found);
  EXPECT_TRUE(result.cells.empty());
  EXPECT_GT(result.expanded_nodes, 0u);
}

// Two ways between the halves of a room split by a wall: along the bottom
// row through a 0.5 m door (between (1, 0) and (2, 0)), or around through
// the 1 m gaps of the top row. A 0.3 m agent needs 0.6 m: only the long way.
const std::vector<std::string> kDoorRows{
    ".....",
    "..#..",
    "..#..",
    "..#..",
    ".....",
};

TEST(FlatPlanner, NarrowDoorClosesForAWideAgent) {
  const auto navmesh = grid_navmesh(kDoorRows, {{1, 0, true, 0.5}});
  FlatPlanner planner(navmesh);
  const std::uint32_t start = grid_cell(kDoorRows, 0, 0), goal = grid_cell(kDoorRows, 4, 0);
  const PathResult narrow = planner.find_path(centre_request(navmesh, start, goal, 0.2));
  const PathResult wide = planner.find_path(centre_request(navmesh, start, goal, 0.3));
  ASSERT_TRUE(narrow.found);
  ASSERT_TRUE(wide.found);
  EXPECT_NEAR(narrow.roadmap_length, 4.0, 1e-9);  // straight along the bottom row, through both doors
  EXPECT_GT(wide.roadmap_length, 8.0);            // up the left, across the top, down the right
  EXPECT_EQ(path_error(navmesh, centre_request(navmesh, start, goal, 0.2), narrow), "");
  EXPECT_EQ(path_error(navmesh, centre_request(navmesh, start, goal, 0.3), wide), "");
  for (std::uint32_t portal : wide.portals) EXPECT_GE(navmesh.cells.portals[portal].width, 0.6);
  // Too wide for the 1 m gaps as well: nothing.
  EXPECT_FALSE(planner.find_path(centre_request(navmesh, start, goal, 0.51)).found);
}

// Against the independent Dijkstra: same optimum on random grids with random
// doors, for several radii and key counts.
TEST(FlatPlanner, MatchesDijkstraOnRandomGrids) {
  Rng rng(20240611);
  int compared = 0, found = 0;
  for (int grid = 0; grid < 12; ++grid) {
    std::vector<std::string> rows(9, std::string(12, '.'));
    for (auto& row : rows)
      for (char& c : row)
        if (rng.uniform() < 0.25) c = '#';
    std::vector<GridDoor> doors;
    for (int d = 0; d < 15; ++d)
      doors.push_back({static_cast<std::uint32_t>(rng.below(11)), static_cast<std::uint32_t>(rng.below(8)),
                       rng.uniform() < 0.5, rng.uniform(0.3, 0.9)});
    std::sort(doors.begin(), doors.end(), [](const GridDoor& a, const GridDoor& b) {
      return std::tie(a.x, a.y, a.east) < std::tie(b.x, b.y, b.east);
    });
    doors.erase(std::unique(doors.begin(), doors.end(),
                            [](const GridDoor& a, const GridDoor& b) {
                              return a.x == b.x && a.y == b.y && a.east == b.east;
                            }),
                doors.end());
    const auto navmesh = grid_navmesh(rows, doors, 1 + grid % 2);
    if (navmesh.cells.cells.size() < 2) continue;
    FlatPlanner planner(navmesh);
    for (int q = 0; q < 60; ++q) {
      const CellPoint a = grid_point(navmesh, rng), b = grid_point(navmesh, rng);
      const PathRequest request{a.point, b.point, a.cell, b.cell, rng.uniform(0.1, 0.4)};
      const PathResult result = planner.find_path(request);
      const double expected = reference_length(navmesh, request);
      ++compared;
      ASSERT_EQ(result.found, std::isfinite(expected)) << "grid " << grid << " query " << q;
      if (!result.found) continue;
      ++found;
      EXPECT_NEAR(result.roadmap_length, expected, 1e-9) << "grid " << grid << " query " << q;
      EXPECT_EQ(path_error(navmesh, request, result), "") << "grid " << grid << " query " << q;
    }
  }
  EXPECT_GT(found, compared / 4);
  EXPECT_LT(found, compared);  // some queries were cut off by doors or walls
}

TEST(FlatPlanner, SameAnswerTwice) {
  const navmesh::NavMesh& navmesh = baked("building");
  FlatPlanner planner(navmesh);
  Rng rng(7);
  for (int q = 0; q < 50; ++q) {
    const CellPoint a = random_cell_point(navmesh, rng), b = random_cell_point(navmesh, rng);
    const PathRequest request{a.point, b.point, a.cell, b.cell, 0.25};
    const PathResult first = planner.find_path(request), second = planner.find_path(request);
    EXPECT_EQ(first.found, second.found);
    EXPECT_EQ(first.portals, second.portals);
    EXPECT_EQ(first.waypoints, second.waypoints);
    EXPECT_EQ(first.expanded_nodes, second.expanded_nodes);
  }
}

TEST(FlatPlanner, PathsOnTheBuildingAreValid) {
  const navmesh::NavMesh& navmesh = baked("building");
  FlatPlanner planner(navmesh);
  Rng rng(11);
  int found = 0;
  for (int q = 0; q < 300; ++q) {
    const CellPoint a = random_cell_point(navmesh, rng), b = random_cell_point(navmesh, rng);
    const PathRequest request{a.point, b.point, a.cell, b.cell, q % 2 ? 0.25 : 0.6};
    const PathResult result = planner.find_path(request);
    if (!result.found) continue;
    ++found;
    EXPECT_EQ(path_error(navmesh, request, result), "") << "query " << q;
    EXPECT_GE(result.roadmap_length, (request.goal - request.start).norm() - 1e-9);
  }
  EXPECT_GT(found, 100);
}

}  // namespace
}  // namespace throng::test
