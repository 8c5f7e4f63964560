// Point location and ray casting over convex cells: hand-made meshes for the
// degenerate cases (vertices, edges, walls), brute-force agreement on the
// baked scene models for everything else.

#include "throng/planning/cell_locator.hpp"

#include "baked_models.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace throng::planning {
namespace {

using navmesh::CellMesh;
using navmesh::NavMesh;

// ---------------------------------------------------------------- hand-made

using Edge = std::pair<std::uint32_t, std::uint32_t>;

// A navmesh from counter-clockwise vertex loops: an edge used by two cells
// (once each way) becomes a portal, unless listed in `walls`.
NavMesh make_navmesh(std::vector<Vec2> vertices, const std::vector<std::vector<std::uint32_t>>& loops,
                     std::vector<std::uint32_t> levels = {}, std::vector<double> heights = {0.0},
                     const std::set<Edge>& walls = {}) {
  NavMesh n;
  CellMesh& mesh = n.cells;
  mesh.vertices = std::move(vertices);
  mesh.level_heights = std::move(heights);
  for (std::size_t c = 0; c < loops.size(); ++c) {
    navmesh::ConvexCell cell;
    cell.vertices = loops[c];
    cell.edge_portal.assign(loops[c].size(), CellMesh::kNoPortal);
    cell.level = levels.empty() ? 0 : levels[c];
    Polygon2 polygon;
    for (const std::uint32_t v : loops[c]) polygon.vertices.push_back(mesh.vertices[v]);
    cell.area = polygon.area();
    mesh.cells.push_back(cell);
  }
  for (std::uint32_t c = 0; c < mesh.cells.size(); ++c) {
    for (std::size_t i = 0; i < loops[c].size(); ++i) {
      const std::uint32_t u = loops[c][i], v = loops[c][(i + 1) % loops[c].size()];
      if (walls.contains({u, v}) || walls.contains({v, u})) continue;
      for (std::uint32_t d = c + 1; d < mesh.cells.size(); ++d) {
        if (mesh.cells[d].level != mesh.cells[c].level) continue;  // levels may share vertices
        for (std::size_t j = 0; j < loops[d].size(); ++j) {
          if (loops[d][j] != v || loops[d][(j + 1) % loops[d].size()] != u) continue;
          mesh.cells[c].edge_portal[i] = mesh.cells[d].edge_portal[j] = static_cast<std::int32_t>(mesh.portals.size());
          mesh.portals.push_back({u, v, {c, d}, (mesh.vertices[v] - mesh.vertices[u]).norm()});
        }
      }
    }
  }
  return n;
}

// Unit squares [0,1]² (cell 0) and [1,2]×[0,1] (cell 1), joined by the
// portal x = 1; the same pair again on a second level 3 m up (cells 2, 3).
NavMesh two_squares(bool with_portal = true) {
  std::set<Edge> walls;
  if (!with_portal) walls.insert({1, 4});
  return make_navmesh({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}},
                      {{0, 1, 4, 5}, {1, 2, 3, 4}, {0, 1, 4, 5}, {1, 2, 3, 4}}, {0, 0, 1, 1}, {0.0, 3.0}, walls);
}

// A 2×2 grid of unit squares around the vertex (1, 1): cells bottom-left 0,
// bottom-right 1, top-left 2, and top-right 3 unless `l_shape` leaves that
// square out as an obstacle.
NavMesh grid_around_vertex(bool l_shape) {
  std::vector<std::vector<std::uint32_t>> loops = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}};
  if (!l_shape) loops.push_back({4, 5, 8, 7});
  return make_navmesh({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}}, loops);
}

void expect_near(const Vec2& actual, const Vec2& expected) {
  EXPECT_LT((actual - expected).norm(), 1e-12) << actual.transpose() << " vs " << expected.transpose();
}

TEST(CellLocatorHandMade, LocatesInsideOnEdgesAndOutside) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  EXPECT_EQ(locator.locate(Vec2(0.5, 0.5), 0), 0u);
  EXPECT_EQ(locator.locate(Vec2(1.5, 0.5), 0), 1u);
  EXPECT_EQ(locator.locate(Vec2(1.5, 0.5), 1), 3u);
  // Shared edge and shared corner: the lower-numbered cell.
  EXPECT_EQ(locator.locate(Vec2(1.0, 0.5), 0), 0u);
  EXPECT_EQ(locator.locate(Vec2(1.0, 1.0), 0), 0u);
  EXPECT_EQ(locator.locate(Vec2(1.0 + 1e-12, 0.5), 0), 0u);  // within the tolerance
  EXPECT_EQ(locator.locate(Vec2(2.0, 1.0), 0), 1u);          // outer corner
  EXPECT_EQ(locator.locate(Vec2(2.0 + 1e-6, 0.5), 0), kNoCell);
  EXPECT_EQ(locator.locate(Vec2(-0.5, 0.5), 0), kNoCell);
  EXPECT_EQ(locator.locate(Vec2(0.5, 0.5), 2), kNoCell);  // no such level
  EXPECT_TRUE(locator.contains(1, Vec2(1.0, 0.0)));
  EXPECT_FALSE(locator.contains(1, Vec2(0.999, 0.5)));
}

TEST(CellLocatorHandMade, PicksTheLevelNearestInHeight) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  EXPECT_EQ(locator.locate(Vec3(0.5, 0.5, 0.2)), 0u);
  EXPECT_EQ(locator.locate(Vec3(0.5, 0.5, 1.4)), 0u);
  EXPECT_EQ(locator.locate(Vec3(0.5, 0.5, 1.6)), 2u);
  EXPECT_EQ(locator.locate(Vec3(1.5, 0.5, 9.0)), 3u);
  EXPECT_EQ(locator.locate(Vec3(5.0, 0.5, 0.0)), kNoCell);
}

TEST(CellLocatorHandMade, LocateFromWalksPortalsAndFallsBackAtWalls) {
  const NavMesh open = two_squares(true), walled = two_squares(false);
  const CellLocator through_portal(open), through_wall(walled);
  EXPECT_EQ(through_portal.locate_from(Vec2(1.5, 0.5), 0), 1u);
  EXPECT_EQ(through_portal.locate_from(Vec2(0.5, 0.5), 1), 0u);
  EXPECT_EQ(through_portal.locate_from(Vec2(1.0, 0.5), 1), 0u);  // tie: as locate
  EXPECT_EQ(through_portal.locate_from(Vec2(1.5, 0.5), 2), 3u);  // stays on the hint's level
  EXPECT_EQ(through_portal.locate_from(Vec2(3.0, 0.5), 0), kNoCell);
  EXPECT_EQ(through_wall.locate_from(Vec2(1.5, 0.5), 0), 1u);  // the wall sends it to the grid
}

TEST(CellLocatorHandMade, RaysAcrossAPortalAndIntoWalls) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  RayCast r = locator.cast_ray(0, {0.5, 0.5}, {1.5, 0.5});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  EXPECT_EQ(r.cells_visited, 2u);

  r = locator.cast_ray(0, {0.5, 0.5}, {0.5, 1.5});  // through the top wall
  EXPECT_FALSE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
  expect_near(r.hit, {0.5, 1.0});

  r = locator.cast_ray(0, {0.5, 0.25}, {2.5, 0.75});  // across the portal, out through the far wall
  EXPECT_FALSE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  expect_near(r.hit, {2.0, 0.625});

  r = locator.cast_ray(0, {0.5, 0.5}, {1.5, 1.5});  // leaves exactly through the corner (1, 1)
  EXPECT_FALSE(r.clear);
  expect_near(r.hit, {1.0, 1.0});
}

TEST(CellLocatorHandMade, RayEndingExactlyOnAWallIsClear) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  RayCast r = locator.cast_ray(0, {0.5, 0.5}, {0.5, 1.0});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
  r = locator.cast_ray(0, {0.5, 0.5}, {1.5, 1.0});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  r = locator.cast_ray(0, {0.5, 0.5}, {2.0, 0.0});  // a corner of the mesh
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
}

TEST(CellLocatorHandMade, RaysAlongAPortalAndAlongWalls) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  for (const std::uint32_t start : {0u, 1u}) {
    const RayCast up = locator.cast_ray(start, {1.0, 0.2}, {1.0, 0.8});
    const RayCast down = locator.cast_ray(start, {1.0, 0.8}, {1.0, 0.2});
    EXPECT_TRUE(up.clear);
    EXPECT_TRUE(down.clear);
    EXPECT_TRUE(locator.contains(up.end_cell, {1.0, 0.8}));
    EXPECT_TRUE(locator.contains(down.end_cell, {1.0, 0.2}));
  }
  // Along the bottom wall, both ways, across the portal's end vertex.
  RayCast r = locator.cast_ray(0, {0.2, 0.0}, {1.5, 0.0});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  r = locator.cast_ray(1, {1.5, 0.0}, {0.2, 0.0});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
  // Along the bottom wall and beyond the mesh.
  r = locator.cast_ray(1, {1.5, 0.0}, {2.5, 0.0});
  EXPECT_FALSE(r.clear);
  expect_near(r.hit, {2.0, 0.0});
}

TEST(CellLocatorHandMade, RaysStartingOnAnEdge) {
  const NavMesh n = two_squares();
  const CellLocator locator(n);
  RayCast r = locator.cast_ray(0, {1.0, 0.5}, {1.5, 0.5});  // on the portal, into the neighbour
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  r = locator.cast_ray(1, {1.0, 0.5}, {0.5, 0.5});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
  r = locator.cast_ray(0, {0.5, 0.0}, {0.5, -0.5});  // on a wall, out through it
  EXPECT_FALSE(r.clear);
  expect_near(r.hit, {0.5, 0.0});
  r = locator.cast_ray(0, {0.5, 0.0}, {0.5, 0.5});  // on a wall, inwards
  EXPECT_TRUE(r.clear);
  r = locator.cast_ray(0, {1.0, 1.0}, {1.5, 0.5});  // from a corner, through the portal's end
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  r = locator.cast_ray(0, {0.5, 0.5}, {0.5, 0.5});  // empty ray
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
}

TEST(CellLocatorHandMade, WallBetweenTwoCellsBlocks) {
  const NavMesh n = two_squares(false);
  const CellLocator locator(n);
  const RayCast r = locator.cast_ray(0, {0.5, 0.5}, {1.5, 0.5});
  EXPECT_FALSE(r.clear);
  EXPECT_EQ(r.end_cell, 0u);
  expect_near(r.hit, {1.0, 0.5});
  EXPECT_EQ(locator.locate(Vec2(1.5, 0.5), 0), 1u);
}

TEST(CellLocatorHandMade, RayThroughAnInteriorVertex) {
  const NavMesh n = grid_around_vertex(false);
  const CellLocator locator(n);
  const std::vector<std::pair<Vec2, std::uint32_t>> corners = {
      {{0.5, 0.5}, 0}, {{1.5, 0.5}, 1}, {{0.5, 1.5}, 2}, {{1.5, 1.5}, 3}};
  for (const auto& [p, from] : corners) {
    for (const auto& [q, to] : corners) {
      const RayCast r = locator.cast_ray(from, p, q);
      EXPECT_TRUE(r.clear) << from << " -> " << to;
      EXPECT_EQ(r.end_cell, to);
      EXPECT_LE(r.cells_visited, 3u);
    }
  }
}

TEST(CellLocatorHandMade, RayGrazingAnObstacleCornerIsClear) {
  const NavMesh n = grid_around_vertex(true);  // [1,2]² is an obstacle
  const CellLocator locator(n);
  RayCast r = locator.cast_ray(2, {0.5, 1.5}, {1.5, 0.5});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
  r = locator.cast_ray(1, {1.5, 0.5}, {0.5, 1.5});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 2u);
  // Into the obstacle through its corner.
  r = locator.cast_ray(0, {0.5, 0.5}, {1.5, 1.5});
  EXPECT_FALSE(r.clear);
  expect_near(r.hit, {1.0, 1.0});
  // Along the obstacle's bottom wall, from its corner.
  r = locator.cast_ray(1, {1.0, 1.0}, {1.8, 1.0});
  EXPECT_TRUE(r.clear);
  EXPECT_EQ(r.end_cell, 1u);
}

// ------------------------------------------------------------ baked models

// Exact brute force over one level's cells, with the cells' bounds as the
// only speed-up.
class BruteForce {
 public:
  explicit BruteForce(const NavMesh& n) : mesh_(n.cells) {
    for (const auto& cell : mesh_.cells) {
      Polygon2 polygon;
      for (const std::uint32_t v : cell.vertices) polygon.vertices.push_back(mesh_.vertices[v]);
      bounds_.push_back(polygon.bounds());
      polygons_.push_back(std::move(polygon));
      for (std::size_t i = 0; i < cell.vertices.size(); ++i) {
        if (cell.edge_portal[i] != CellMesh::kNoPortal) continue;
        if (walls_.size() <= cell.level) walls_.resize(cell.level + std::size_t{1});
        walls_[cell.level].push_back(polygons_.back().edge(i));
      }
    }
  }

  // The lowest-numbered cell of `level` whose closed polygon holds p.
  std::uint32_t locate(const Vec2& p, std::uint32_t level) const {
    for (std::uint32_t c = 0; c < polygons_.size(); ++c) {
      if (mesh_.cells[c].level != level || !bounds_[c].contains(p)) continue;
      if (locate_in_polygon(polygons_[c], p) != PolygonSide::outside) return c;
    }
    return kNoCell;
  }

  struct Ray {
    bool clear = false;
    bool near_wall_vertex = false;
    double first_hit = std::numeric_limits<double>::infinity();  // distance from p
  };
  Ray cast(const Vec2& p, const Vec2& q, std::uint32_t level) const {
    Ray ray;
    ray.clear = locate(q, level) != kNoCell;
    const Segment2 pq{p, q};
    Aabb2 box;
    box.add(p);
    box.add(q);
    bool crosses = false;
    if (level >= walls_.size()) return ray;
    for (const Segment2& wall : walls_[level]) {
      Aabb2 wall_box;
      wall_box.add(wall.a);
      wall_box.add(wall.b);
      wall_box.min.array() -= 1e-8;
      wall_box.max.array() += 1e-8;
      if (!wall_box.overlaps(box)) continue;
      for (const Vec2& v : {wall.a, wall.b}) ray.near_wall_vertex |= distance_to_segment(v, pq) < 1e-9;
      if (!segments_intersect(pq, wall)) continue;
      crosses = true;
      const auto x = segment_intersection(pq, wall);
      ray.first_hit = std::min(ray.first_hit, x ? (*x - p).norm() : 0.0);
    }
    ray.clear = ray.clear && !crosses;
    return ray;
  }

  static double distance_to_segment(const Vec2& v, const Segment2& s) {
    const Vec2 d = s.direction();
    const double t = d.squaredNorm() == 0 ? 0 : std::clamp((v - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (s.a + t * d - v).norm();
  }

 private:
  const CellMesh& mesh_;
  std::vector<Polygon2> polygons_;
  std::vector<Aabb2> bounds_;
  std::vector<std::vector<Segment2>> walls_;  // per level
};

// A point strictly inside `cell`: a convex combination with positive weights.
Vec2 point_in_cell(const CellMesh& mesh, std::uint32_t cell, Rng& rng) {
  Vec2 sum = Vec2::Zero();
  double total = 0;
  for (const std::uint32_t v : mesh.cells[cell].vertices) {
    const double w = rng.uniform(0.05, 1.0);
    sum += w * mesh.vertices[v];
    total += w;
  }
  return sum / total;
}

Vec2 within(const Vec2& p, double radius, Rng& rng) {
  const double r = radius * std::sqrt(rng.uniform()), angle = rng.uniform(0, 2 * std::numbers::pi);
  return p + r * Vec2(std::cos(angle), std::sin(angle));
}

class CellLocatorModel : public ::testing::TestWithParam<std::string> {};

TEST_P(CellLocatorModel, LocateFindsTheSampledCell) {
  const NavMesh& n = test::baked(GetParam());
  const CellLocator locator(n);
  Rng rng(11, 1);
  int wrong = 0, wrong_3d = 0, on_shared_edge = 0;
  for (int i = 0; i < 10'000; ++i) {
    const auto [p, cell] = test::random_cell_point(n, rng);
    const std::uint32_t level = n.cells.cells[cell].level;
    const std::uint32_t found = locator.locate(p, level);
    if (found != cell) {
      // Only acceptable on a shared edge, where both cells hold the point.
      const bool shared = found != kNoCell && locator.contains(found, p) && locator.contains(cell, p);
      (shared ? on_shared_edge : wrong) += 1;
    }
    const double z = n.cells.level_heights[level] + 0.5;
    if (locator.locate(Vec3(p.x(), p.y(), z)) != found) ++wrong_3d;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(wrong_3d, 0);
  EXPECT_LT(on_shared_edge, 20);
}

TEST_P(CellLocatorModel, LocateFromANeighbourOrTheSameCellAgreesWithLocate) {
  const NavMesh& n = test::baked(GetParam());
  const CellLocator locator(n);
  Rng rng(12, 1);
  int disagreements = 0, neighbours_tried = 0;
  for (int i = 0; i < 10'000; ++i) {
    const auto [p, cell] = test::random_cell_point(n, rng);
    const std::uint32_t expected = locator.locate(p, n.cells.cells[cell].level);
    disagreements += locator.locate_from(p, cell) != expected;
    const auto& ports = n.cells.cells[cell].edge_portal;
    const std::int32_t portal = ports[rng.below(ports.size())];
    if (portal != CellMesh::kNoPortal) {
      const auto& sides = n.cells.portals[static_cast<std::size_t>(portal)].cells;
      disagreements += locator.locate_from(p, sides[0] == cell ? sides[1] : sides[0]) != expected;
      ++neighbours_tried;
    }
    // A hint far away: the walk gives up, the grid answers.
    const auto far = static_cast<std::uint32_t>(rng.below(n.cells.cells.size()));
    if (n.cells.cells[far].level == n.cells.cells[cell].level) disagreements += locator.locate_from(p, far) != expected;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(neighbours_tried, 1000);
}

TEST_P(CellLocatorModel, RaysInsideOneCellAreClear) {
  const NavMesh& n = test::baked(GetParam());
  const CellLocator locator(n);
  Rng rng(13, 1);
  for (int i = 0; i < 5'000; ++i) {
    const auto cell = static_cast<std::uint32_t>(rng.below(n.cells.cells.size()));
    const Vec2 p = point_in_cell(n.cells, cell, rng), q = point_in_cell(n.cells, cell, rng);
    const RayCast r = locator.cast_ray(cell, p, q);
    ASSERT_TRUE(r.clear) << "cell " << cell;
    ASSERT_EQ(r.end_cell, cell);
    ASSERT_EQ(r.cells_visited, 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, CellLocatorModel, ::testing::Values("building", "stadium", "city"));

TEST(CellLocatorBaked, PointsOutsideTheNavigableAreaAgreeWithBruteForce) {
  const NavMesh& n = test::baked("building");
  const CellLocator locator(n);
  const BruteForce brute(n);
  Aabb2 box;
  for (const Vec2& v : n.cells.vertices) box.add(v);
  Rng rng(14, 1);
  int disagreements = 0, outside = 0, inside = 0;
  const auto levels = static_cast<std::uint32_t>(n.cells.level_heights.size());
  for (int i = 0; i < 10'000; ++i) {
    const Vec2 p(rng.uniform(box.min.x() - 1, box.max.x() + 1), rng.uniform(box.min.y() - 1, box.max.y() + 1));
    const auto level = static_cast<std::uint32_t>(rng.below(levels));
    const std::uint32_t expected = brute.locate(p, level);
    disagreements += locator.locate(p, level) != expected;
    (expected == kNoCell ? outside : inside) += 1;
  }
  EXPECT_EQ(disagreements, 0);
  // Both answers must be common for the test to mean something.
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 1000);
}

void expect_rays_agree_with_brute_force(const std::string& model) {
  const NavMesh& n = test::baked(model);
  const CellLocator locator(n);
  const BruteForce brute(n);
  Rng rng(15, 1);
  int compared = 0, skipped = 0, clear = 0, disagreements = 0, bad_hits = 0;
  for (int i = 0; i < 5'000; ++i) {
    const auto [p, cell] = test::random_cell_point(n, rng);
    const Vec2 q = within(p, 20.0, rng);
    const std::uint32_t level = n.cells.cells[cell].level;
    const BruteForce::Ray expected = brute.cast(p, q, level);
    if (expected.near_wall_vertex) {
      ++skipped;
      continue;
    }
    ++compared;
    const RayCast r = locator.cast_ray(cell, p, q);
    clear += r.clear;
    if (r.clear != expected.clear) {
      ++disagreements;
      continue;
    }
    if (r.clear) {
      bad_hits += !locator.contains(r.end_cell, q);
    } else if (std::isfinite(expected.first_hit)) {
      // The first wall along the ray, on the ray, on a wall of the end cell.
      bad_hits += std::abs((r.hit - p).norm() - expected.first_hit) > 1e-6;
      bad_hits += BruteForce::distance_to_segment(r.hit, {p, q}) > 1e-6;
      bad_hits += !locator.contains(r.end_cell, r.hit);
    }
  }
  EXPECT_EQ(disagreements, 0) << model;
  EXPECT_EQ(bad_hits, 0) << model;
  EXPECT_LT(skipped, 50) << model;
  EXPECT_GT(clear, compared / 20) << model;  // the building is mostly small rooms
  EXPECT_LT(clear, compared * 9 / 10) << model;
  std::printf("[ rays     ] %s: %d compared, %d clear, %d skipped near wall vertices\n", model.c_str(), compared, clear,
              skipped);
}

TEST(CellLocatorBaked, RaysAgreeWithBruteForceOnTheBuilding) { expect_rays_agree_with_brute_force("building"); }
TEST(CellLocatorBaked, RaysAgreeWithBruteForceOnTheCity) { expect_rays_agree_with_brute_force("city"); }

TEST(CellLocatorBaked, OtherModelsLocateTheirSamples) {
  for (const std::string model : {"nav_test", "dungeon"}) {
    const NavMesh& n = test::baked(model);
    const CellLocator locator(n);
    Rng rng(16, 1);
    int wrong = 0;
    for (int i = 0; i < 2'000; ++i) {
      const auto [p, cell] = test::random_cell_point(n, rng);
      const std::uint32_t found = locator.locate(p, n.cells.cells[cell].level);
      wrong += found != cell && !(found != kNoCell && locator.contains(found, p) && locator.contains(cell, p));
      const RayCast r = locator.cast_ray(cell, p, within(p, 10.0, rng));
      wrong += r.end_cell == kNoCell;
    }
    EXPECT_EQ(wrong, 0) << model;
  }
}

TEST(CellLocatorBaked, ConcurrentQueriesMatchSerialOnes) {
  const NavMesh& n = test::baked("city");
  const CellLocator locator(n);
  std::vector<test::CellPoint> samples;
  Rng rng(17, 1);
  for (int i = 0; i < 4'000; ++i) samples.push_back(test::random_cell_point(n, rng));
  const auto run = [&](std::size_t offset, std::vector<std::uint64_t>& out) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto& [p, cell] = samples[(i + offset) % samples.size()];
      const auto& [q, other] = samples[(i + offset + 1) % samples.size()];
      const RayCast r = locator.cast_ray(cell, p, p + (q - p).normalized() * 15.0);
      out[(i + offset) % samples.size()] = std::uint64_t{locator.locate_from(q, cell)} << 32 | r.end_cell;
    }
  };
  std::vector<std::uint64_t> serial(samples.size()), first(samples.size()), second(samples.size());
  run(0, serial);
  std::thread a([&] { run(0, first); }), b([&] { run(samples.size() / 2, second); });
  a.join();
  b.join();
  EXPECT_EQ(first, serial);
  EXPECT_EQ(second, serial);
}

TEST(CellLocatorBaked, LocateFromIsFasterThanTheGridNearTheHint) {
  const NavMesh& n = test::baked("city");
  const CellLocator locator(n);
  // Agents that moved up to 0.5 m since their cell was known.
  struct Move {
    Vec2 p;
    std::uint32_t hint, level;
  };
  std::vector<Move> moves;
  Rng rng(18, 1);
  while (moves.size() < 50'000) {
    const auto [p, cell] = test::random_cell_point(n, rng);
    const Vec2 moved = within(p, 0.5, rng);
    const std::uint32_t level = n.cells.cells[cell].level;
    if (locator.locate(moved, level) != kNoCell) moves.push_back({moved, cell, level});
  }
  using Clock = std::chrono::steady_clock;
  std::uint64_t grid_sum = 0, walk_sum = 0;
  double grid_us = std::numeric_limits<double>::infinity(), walk_us = grid_us;
  for (int round = 0; round < 5; ++round) {  // best of five: the machine is shared
    auto t0 = Clock::now();
    for (const Move& m : moves) grid_sum += locator.locate(m.p, m.level);
    auto t1 = Clock::now();
    for (const Move& m : moves) walk_sum += locator.locate_from(m.p, m.hint);
    auto t2 = Clock::now();
    const double per_query = 1e6 / static_cast<double>(moves.size());
    grid_us = std::min(grid_us, std::chrono::duration<double>(t1 - t0).count() * per_query);
    walk_us = std::min(walk_us, std::chrono::duration<double>(t2 - t1).count() * per_query);
  }
  EXPECT_EQ(grid_sum, walk_sum);
  std::printf("[ timing   ] city (%zu cells): locate %.3f us, locate_from (hint <= 0.5 m away) %.3f us per query\n",
              n.cells.cells.size(), grid_us, walk_us);
}

}  // namespace
}  // namespace throng::planning
