// Corridor, string pulling with clearance and the visual trajectory
// optimisation (L&D 2004 §4.2), on hand-made corridors and on baked models.

#include "throng/planning/corridor.hpp"

#include "baked_models.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"
#include "throng/navmesh/measure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

namespace throng::planning {
namespace {

constexpr double kRadius = 0.25;

// ---------------------------------------------------------------------------
// Geometry helpers.

double point_segment_distance(const Vec2& p, const Segment2& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (s.a + t * d)).norm();
}

double segment_distance(const Segment2& s, const Segment2& t) {
  if (segments_intersect(s, t)) return 0;
  return std::min({point_segment_distance(s.a, t), point_segment_distance(s.b, t), point_segment_distance(t.a, s),
                   point_segment_distance(t.b, s)});
}

double min_clearance(const std::vector<Vec2>& line, const std::vector<Segment2>& walls) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i)
    for (const Segment2& w : walls) best = std::min(best, segment_distance({line[i - 1], line[i]}, w));
  return best;
}

bool crosses_any(const std::vector<Vec2>& line, const std::vector<Segment2>& walls) {
  for (std::size_t i = 1; i < line.size(); ++i)
    for (const Segment2& w : walls)
      if (segments_intersect({line[i - 1], line[i]}, w)) return true;
  return false;
}

// Walls of a closed outline given as its vertex loop.
std::vector<Segment2> outline(const std::vector<Vec2>& loop) {
  std::vector<Segment2> walls;
  for (std::size_t i = 0; i < loop.size(); ++i) walls.push_back({loop[i], loop[(i + 1) % loop.size()]});
  return walls;
}

// Empty when the polyline touches every portal, the first touches in
// walking order; otherwise what went wrong.
std::string portal_order_error(const std::vector<Vec2>& line, const Corridor& corridor) {
  double previous = -1;
  for (std::size_t j = 0; j < corridor.portals.size(); ++j) {
    const Segment2 portal{corridor.portals[j].left, corridor.portals[j].right};
    std::optional<double> first;
    double walked = 0;
    for (std::size_t i = 1; i < line.size() && !first; ++i) {
      const Segment2 piece{line[i - 1], line[i]};
      if (segments_intersect(piece, portal)) {
        const auto at = segment_intersection(piece, portal);
        first = walked + (at ? (*at - piece.a).norm() : 0.0);
      }
      walked += piece.length();
    }
    if (!first) return "portal " + std::to_string(j) + " is never crossed";
    if (*first < previous - 1e-9) return "portal " + std::to_string(j) + " is crossed before the previous one";
    previous = *first;
  }
  return {};
}

double midpoint_length(const Corridor& c) {
  std::vector<Vec2> points{c.start};
  for (const auto& p : c.portals) points.push_back((p.left + p.right) / 2);
  points.push_back(c.goal);
  return polyline_length(points);
}

Corridor make(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& left_right) {
  Corridor c{start, goal, {}};
  for (std::uint32_t i = 0; i < left_right.size(); ++i)
    c.portals.push_back({left_right[i].first, left_right[i].second, i});
  return c;
}

// ---------------------------------------------------------------------------
// Hand-made corridors.

// A 10 × 2 m corridor along +x cut by portals every 2 m.
Corridor straight(const Vec2& start, const Vec2& goal) {
  std::vector<std::pair<Vec2, Vec2>> portals;
  for (double x : {2.0, 4.0, 6.0, 8.0}) portals.push_back({Vec2(x, 2), Vec2(x, 0)});
  return make(start, goal, portals);
}
const std::vector<Segment2> kStraightWalls = outline({{0, 0}, {10, 0}, {10, 2}, {0, 2}});

// An L: 2 m wide along +x, then turning left (+y) at x in [8, 10]; inner
// corner (8, 2).
Corridor l_turn(const Vec2& start, const Vec2& goal) {
  return make(start, goal, {{Vec2(8, 2), Vec2(8, 0)}, {Vec2(8, 2), Vec2(10, 2)}});
}
const std::vector<Segment2> kLWalls = outline({{0, 0}, {10, 0}, {10, 10}, {8, 10}, {8, 2}, {0, 2}});

// A zig-zag: vertical portals 1.5 m tall at x = 2, 4, 6, 8 alternating low
// and high, joined by parallelogram cells.
Corridor zig_zag() {
  std::vector<std::pair<Vec2, Vec2>> portals;
  for (int i = 0; i < 4; ++i) {
    const double x = 2.0 * (i + 1), y = i % 2 == 0 ? 0.0 : 3.0;
    portals.push_back({Vec2(x, y + 1.5), Vec2(x, y)});
  }
  return make({1, 0.75}, {9, 3.75}, portals);
}
const std::vector<Segment2> kZigZagWalls = outline(
    {{0, 0}, {2, 0}, {4, 3}, {6, 0}, {8, 3}, {10, 3}, {10, 4.5}, {8, 4.5}, {6, 1.5}, {4, 4.5}, {2, 1.5}, {0, 1.5}});

TEST(MakeCorridor, OrientsPortalsAsTheWalkerSeesThem) {
  // Two unit squares side by side: cell 0 = [0,1]², cell 1 = [1,2]×[0,1];
  // the shared edge runs (1,0) -> (1,1) counter-clockwise on cell 0.
  navmesh::NavMesh n;
  n.cells.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {2, 1}};
  n.cells.cells.resize(2);
  n.cells.cells[0].vertices = {0, 1, 2, 3};
  n.cells.cells[0].edge_portal = {-1, 0, -1, -1};
  n.cells.cells[1].vertices = {1, 4, 5, 2};
  n.cells.cells[1].edge_portal = {-1, -1, -1, 0};
  n.cells.portals.push_back({1, 2, {0, 1}, 1.0});
  PathResult forward{true, {0, 1}, {0}, {{0.5, 0.5}, {1.5, 0.5}}, 1, 0};
  const Corridor c = make_corridor(n, forward);
  ASSERT_EQ(c.portals.size(), 1u);
  EXPECT_EQ(c.portals[0].left, Vec2(1, 1));  // walking +x, +y is on the left
  EXPECT_EQ(c.portals[0].right, Vec2(1, 0));
  EXPECT_EQ(c.start, Vec2(0.5, 0.5));
  EXPECT_EQ(c.goal, Vec2(1.5, 0.5));
  PathResult backward{true, {1, 0}, {0}, {{1.5, 0.5}, {0.5, 0.5}}, 1, 0};
  const Corridor b = make_corridor(n, backward);
  EXPECT_EQ(b.portals[0].left, Vec2(1, 0));
  EXPECT_EQ(b.portals[0].right, Vec2(1, 1));
}

// Two 4 × 2 m cells side by side, the goal cell [0,4]×[0,2] on the left,
// the start cell [4,8]×[0,2] on the right, joined by the portal x = 4. The
// goal cell's top edge is a wall from (4,2) to (2,2), then a side portal
// (2,2) -> (0,2) to a cell [0,2]×[2,4] that is not on the path: the wall end
// (2,2) is a corner of the goal cell and no portal end of the corridor.
navmesh::NavMesh side_portal_mesh() {
  navmesh::NavMesh n;
  n.cells.vertices = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {0, 2}, {8, 0}, {8, 2}, {2, 4}, {0, 4}};
  n.cells.cells.resize(3);
  constexpr std::int32_t wall = navmesh::CellMesh::kNoPortal;
  n.cells.cells[0].vertices = {0, 1, 2, 3, 4};
  n.cells.cells[0].edge_portal = {wall, 0, wall, 1, wall};
  n.cells.cells[1].vertices = {1, 5, 6, 2};
  n.cells.cells[1].edge_portal = {wall, wall, wall, 0};
  n.cells.cells[2].vertices = {4, 3, 7, 8};
  n.cells.cells[2].edge_portal = {1, wall, wall, wall};
  n.cells.portals.push_back({1, 2, {0, 1}, 2.0});
  n.cells.portals.push_back({3, 4, {0, 2}, 2.0});
  return n;
}
const std::vector<Segment2> kSidePortalWalls = outline({{0, 0}, {8, 0}, {8, 2}, {2, 2}, {2, 4}, {0, 4}});

double nearest_to(const std::vector<Vec2>& line, const Vec2& q) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i)
    nearest = std::min(nearest, point_segment_distance(q, {line[i - 1], line[i]}));
  return nearest;
}

TEST(MakeCorridor, CollectsTheEndCellsWallCorners) {
  const navmesh::NavMesh n = side_portal_mesh();
  const Corridor c = make_corridor(n, PathResult{true, {1, 0}, {0}, {{7, 1.5}, {1, 1.9}}, 6, 0});
  auto sorted = [](std::vector<Vec2> v) {
    std::sort(v.begin(), v.end(),
              [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
    return v;
  };
  EXPECT_EQ(sorted(c.start_corners), sorted({{4, 0}, {8, 0}, {8, 2}, {4, 2}}));
  EXPECT_EQ(sorted(c.goal_corners), sorted({{0, 0}, {4, 0}, {4, 2}, {2, 2}, {0, 2}}));  // (2,2) ends a wall
}

TEST(StringPull, WrapsAGoalCellWallEndNextToASidePortal) {
  const navmesh::NavMesh n = side_portal_mesh();
  const Vec2 wall_end(2, 2);
  const Corridor c = make_corridor(n, PathResult{true, {1, 0}, {0}, {{7, 1.5}, {1, 1.9}}, 6, 0});
  // Without the cell's corners the straight line passes 0.17 m under (2,2).
  Corridor blind = c;
  blind.start_corners.clear(), blind.goal_corners.clear();
  EXPECT_LT(nearest_to(string_pull(blind, kRadius), wall_end), 0.2);
  const auto line = string_pull(c, kRadius);
  EXPECT_EQ(line.front(), c.start);
  EXPECT_EQ(line.back(), c.goal);
  EXPECT_GE(nearest_to(line, wall_end), kRadius - 1e-9);
  EXPECT_LE(nearest_to(line, wall_end), kRadius + 1e-3);
  EXPECT_GE(min_clearance(line, kSidePortalWalls), kRadius - 1e-9);
  EXPECT_FALSE(crosses_any(line, kSidePortalWalls));
  EXPECT_EQ(portal_order_error(line, c), "");
  // Walked backwards the same corner belongs to the start cell.
  const Corridor back = make_corridor(n, PathResult{true, {0, 1}, {0}, {{1, 1.9}, {7, 1.5}}, 6, 0});
  const auto back_line = string_pull(back, kRadius);
  EXPECT_GE(nearest_to(back_line, wall_end), kRadius - 1e-9);
  EXPECT_GE(min_clearance(back_line, kSidePortalWalls), kRadius - 1e-9);
  EXPECT_EQ(portal_order_error(back_line, back), "");
  EXPECT_NEAR(polyline_length(back_line), polyline_length(line), 1e-9);
}

TEST(StringPull, IgnoresACellCornerNearerThanTheRadiusToTheGoal) {
  // The goal 0.14 m from the wall end: no path keeps the radius, and the
  // corner must not pull the path onto itself.
  const navmesh::NavMesh n = side_portal_mesh();
  const Corridor c = make_corridor(n, PathResult{true, {1, 0}, {0}, {{7, 1.5}, {1.9, 1.9}}, 6, 0});
  const auto line = string_pull(c, kRadius);
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[1], c.goal);
  EXPECT_FALSE(crosses_any(line, kSidePortalWalls));
}

TEST(StringPull, StraightCorridorIsAStraightLine) {
  const Corridor c = straight({0.5, 0.7}, {9.5, 1.3});
  const auto line = string_pull(c, kRadius);
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line.front(), c.start);
  EXPECT_EQ(line.back(), c.goal);
  EXPECT_TRUE(portal_order_error(line, c).empty());
}

TEST(StringPull, LTurnHugsTheInnerCornerAtTheRadius) {
  const Corridor c = l_turn({1, 1}, {9, 9});
  const auto line = string_pull(c, kRadius);
  const Vec2 corner(8, 2);
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i)
    nearest = std::min(nearest, point_segment_distance(corner, {line[i - 1], line[i]}));
  EXPECT_GE(nearest, kRadius - 1e-9);
  EXPECT_LE(nearest, kRadius + 1e-3);
  EXPECT_GE(min_clearance(line, kLWalls), kRadius - 1e-9);
  EXPECT_FALSE(crosses_any(line, kLWalls));
  EXPECT_EQ(portal_order_error(line, c), "");
  // Tangent from the start, arc of radius r around the corner, tangent to
  // the goal; the circumscribed arc polygon adds well under a millimetre.
  const double ds = (c.start - corner).norm(), dg = (c.goal - corner).norm();
  const Vec2 s = c.start - corner, g = c.goal - corner;
  double wrap = std::atan2(g.y(), g.x()) - std::atan2(s.y(), s.x());  // counter-clockwise, through the free side
  if (wrap < 0) wrap += 2 * std::numbers::pi;
  const double sweep = wrap - std::acos(kRadius / ds) - std::acos(kRadius / dg);
  const double exact =
      std::sqrt(ds * ds - kRadius * kRadius) + std::sqrt(dg * dg - kRadius * kRadius) + kRadius * sweep;
  EXPECT_NEAR(polyline_length(line), exact, 1e-3);
  EXPECT_GE(polyline_length(line), exact - 1e-9);
}

TEST(StringPull, ZigZagKeepsTheRadiusAndCrossesInOrder) {
  const Corridor c = zig_zag();
  const auto line = string_pull(c, kRadius);
  EXPECT_GT(line.size(), 4u);  // it has to bend at the four inner corners
  EXPECT_FALSE(crosses_any(line, kZigZagWalls));
  EXPECT_GE(min_clearance(line, kZigZagWalls), kRadius - 1e-6);
  EXPECT_EQ(portal_order_error(line, c), "");
  EXPECT_LE(polyline_length(line), midpoint_length(c));
  EXPECT_GE(polyline_length(line), (c.goal - c.start).norm());
  // The point funnel (radius 0) is shorter: clearance costs length.
  EXPECT_LT(polyline_length(string_pull(c, 0.0)), polyline_length(line));
}

TEST(StringPull, NarrowPortalIsPassedAtItsMiddle) {
  // Width 0.4 < 2·0.25 at x = 5.
  const Corridor c = make({1, 0.4}, {9, 1.6}, {{Vec2(5, 1.2), Vec2(5, 0.8)}});
  const auto line = string_pull(c, kRadius);
  ASSERT_EQ(line.size(), 3u);
  EXPECT_NEAR((line[1] - Vec2(5, 1)).norm(), 0, 1e-12);
}

TEST(StringPull, StartEqualsGoalAndEmptyCorridor) {
  const Vec2 p(3, 4);
  const auto same = string_pull(Corridor{p, p, {}}, kRadius);
  ASSERT_FALSE(same.empty());
  EXPECT_EQ(same.front(), p);
  EXPECT_EQ(same.back(), p);
  EXPECT_EQ(polyline_length(same), 0);
  const auto direct = string_pull(Corridor{p, {7, 1}, {}}, kRadius);
  ASSERT_EQ(direct.size(), 2u);
  EXPECT_EQ(direct[0], p);
  EXPECT_EQ(direct[1], Vec2(7, 1));
}

TEST(StringPull, BoundsOnHandMadeCorridors) {
  for (const Corridor& c : {straight({0.5, 0.3}, {9.5, 1.7}), l_turn({1, 1}, {9, 9}), zig_zag()}) {
    const double length = polyline_length(string_pull(c, kRadius));
    EXPECT_LE(length, midpoint_length(c) + 1e-9);
    EXPECT_GE(length, (c.goal - c.start).norm() - 1e-9);
  }
}

// ---------------------------------------------------------------------------
// Visual direction (L&D 2004 §4.2).

// Where the ray from p along d meets the line x = x0.
double hit_y(const Vec2& p, const Vec2& d, double x0) { return p.y() + (x0 - p.x()) / d.x() * d.y(); }

TEST(VisualDirection, PointsAlongAStraightCorridor) {
  const Corridor c = straight({0.5, 1}, {9.5, 1});
  for (double threshold : {0.0, 0.05, 1.0}) {
    const auto v = visual_direction(c, 0, c.start, kRadius, threshold);
    EXPECT_NEAR((v.direction - Vec2(1, 0)).norm(), 0, 1e-9) << threshold;
  }
  EXPECT_EQ(visual_direction(c, 0, c.start, kRadius, 0.0).portals_seen, 4u);
  EXPECT_EQ(visual_direction(c, 0, c.start, kRadius, 1.0).portals_seen, 1u);
}

TEST(VisualDirection, SmallThresholdSkimsTheCornerLargeAimsAtMiddles) {
  const Corridor c = l_turn({1, 1}, {9, 9});
  const Vec2 p(6, 0.5);
  // Both portals are visible from p (cone about 10°): a small threshold
  // keeps both and clamps towards the goal, i.e. at the shrunk inner corner.
  const auto skim = visual_direction(c, 0, p, kRadius, 0.02);
  EXPECT_EQ(skim.portals_seen, 2u);
  EXPECT_NEAR((skim.direction - (Vec2(8, 1.75) - p).normalized()).norm(), 0, 1e-9);
  // A 30° threshold stops at the first portal: its bisector, near its middle.
  const auto middle = visual_direction(c, 0, p, kRadius, 30 * std::numbers::pi / 180);
  EXPECT_EQ(middle.portals_seen, 1u);
  EXPECT_NEAR(hit_y(p, middle.direction, 8), 1.0, 0.1);
  // From the start the second portal is hidden behind the corner.
  const auto from_start = visual_direction(c, 0, c.start, kRadius, 0.0);
  EXPECT_EQ(from_start.portals_seen, 1u);
  EXPECT_NEAR(hit_y(c.start, from_start.direction, 8), 1.0, 1e-9);
}

TEST(VisualDirection, AfterThePortalsHeadsForTheGoal) {
  const Corridor c = l_turn({1, 1}, {9, 9});
  const auto v = visual_direction(c, 2, {9, 5}, kRadius, 0.1);
  EXPECT_NEAR((v.direction - Vec2(0, 1)).norm(), 0, 1e-12);
  EXPECT_EQ(visual_direction(c, 2, c.goal, kRadius, 0.1).direction, Vec2::Zero());
}

// ---------------------------------------------------------------------------
// Baked models.

// Walls bucketed on a grid, so that a segment only meets the walls near it.
class WallIndex {
 public:
  WallIndex(std::vector<Segment2> walls, double bucket) : walls_(std::move(walls)), bucket_(bucket) {
    for (std::uint32_t i = 0; i < walls_.size(); ++i)
      for_buckets(walls_[i].a, walls_[i].b, 0, [&](std::uint64_t key) { buckets_[key].push_back(i); });
  }
  std::vector<std::uint32_t> near(const Vec2& a, const Vec2& b, double margin) const {
    std::vector<std::uint32_t> found;
    for_buckets(a, b, margin, [&](std::uint64_t key) {
      if (const auto it = buckets_.find(key); it != buckets_.end())
        found.insert(found.end(), it->second.begin(), it->second.end());
    });
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
  }
  const Segment2& wall(std::uint32_t i) const { return walls_[i]; }
  double clearance(const Vec2& p, double limit) const {
    double best = limit;
    for (std::uint32_t i : near(p, p, limit)) best = std::min(best, point_segment_distance(p, walls_[i]));
    return best;
  }

 private:
  long key(double v) const { return static_cast<long>(std::floor(v / bucket_)); }
  void for_buckets(const Vec2& a, const Vec2& b, double margin, const std::function<void(std::uint64_t)>& f) const {
    const long x0 = key(std::min(a.x(), b.x()) - margin), x1 = key(std::max(a.x(), b.x()) + margin);
    const long y0 = key(std::min(a.y(), b.y()) - margin), y1 = key(std::max(a.y(), b.y()) + margin);
    for (long x = x0; x <= x1; ++x)
      for (long y = y0; y <= y1; ++y)
        f((static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y));
  }
  std::vector<Segment2> walls_;
  double bucket_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

struct Level {
  WallIndex walls;
};

std::vector<Level> levels_of(const navmesh::CellMesh& mesh) {
  std::vector<Level> levels;
  for (std::uint32_t level = 0; level < std::max<std::size_t>(1, mesh.level_heights.size()); ++level) {
    navmesh::CellMesh one;
    one.vertices = mesh.vertices;
    for (const auto& c : mesh.cells)
      if (c.level == level) one.cells.push_back(c);
    levels.push_back({WallIndex(navmesh::wall_segments(one), 2.0)});
  }
  return levels;
}

// A portal a disc of `kRadius` can cross: some point of it, at least the
// radius from its ends, is the radius away from every wall. (Width alone is
// not enough: a slanted portal across a narrow passage is long.)
std::vector<bool> passable_portals(const navmesh::CellMesh& mesh, const std::vector<Level>& levels) {
  std::vector<bool> passable;
  for (const auto& p : mesh.portals) {
    const Vec2 a = mesh.vertices[p.a], b = mesh.vertices[p.b];
    const WallIndex& walls = levels[mesh.cells[p.cells[0]].level].walls;
    bool ok = false;
    const double width = (b - a).norm();
    for (double s = kRadius; s <= width - kRadius && !ok; s += 0.02)
      ok = walls.clearance(a + (b - a) * (s / width), kRadius + 0.01) >= kRadius + 0.005;
    passable.push_back(ok);
  }
  return passable;
}

// A* over cells through passable portals, a cell reached at the middle of the
// portal it was entered by, with the straight distance to the goal as the
// (consistent) heuristic. A stand-in for the planners.
std::optional<PathResult> find_corridor(const navmesh::CellMesh& mesh, const std::vector<bool>& passable,
                                        const test::CellPoint& from, const test::CellPoint& to) {
  const std::size_t n = mesh.cells.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<Vec2> at(n, Vec2::Zero());
  std::vector<std::int32_t> via(n, -1);
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto estimate = [&](double g, const Vec2& p) { return g + (to.point - p).norm(); };
  cost[from.cell] = 0, at[from.cell] = from.point, open.push({estimate(0, from.point), from.cell});
  while (!open.empty()) {
    const auto [f, cell] = open.top();
    open.pop();
    if (f > estimate(cost[cell], at[cell]) + 1e-9) continue;
    if (cell == to.cell) break;
    const double c = cost[cell];
    for (const std::int32_t portal : mesh.cells[cell].edge_portal) {
      if (portal < 0 || !passable[static_cast<std::size_t>(portal)]) continue;
      const auto& p = mesh.portals[static_cast<std::size_t>(portal)];
      const std::uint32_t next = p.cells[0] == cell ? p.cells[1] : p.cells[0];
      const Vec2 middle = (mesh.vertices[p.a] + mesh.vertices[p.b]) / 2;
      const double through = c + (middle - at[cell]).norm();
      if (through >= cost[next]) continue;
      cost[next] = through, at[next] = middle, via[next] = portal, open.push({estimate(through, middle), next});
    }
  }
  if (!std::isfinite(cost[to.cell])) return std::nullopt;
  PathResult path;
  path.found = true;
  for (std::uint32_t cell = to.cell; cell != from.cell;) {
    const auto& p = mesh.portals[static_cast<std::size_t>(via[cell])];
    path.cells.push_back(cell);
    path.portals.push_back(static_cast<std::uint32_t>(via[cell]));
    cell = p.cells[0] == cell ? p.cells[1] : p.cells[0];
  }
  path.cells.push_back(from.cell);
  std::reverse(path.cells.begin(), path.cells.end());
  std::reverse(path.portals.begin(), path.portals.end());
  path.waypoints = {from.point, to.point};
  return path;
}

struct Query {
  PathResult path;
  Corridor corridor;
  std::uint32_t level;
};

// Random queries whose ends have the radius of clearance and are joined by
// passable portals.
std::vector<Query> random_queries(const navmesh::NavMesh& navmesh, const std::vector<Level>& levels, std::size_t count,
                                  std::uint64_t seed) {
  const auto& mesh = navmesh.cells;
  const std::vector<bool> passable = passable_portals(mesh, levels);
  Rng rng(seed);
  std::vector<Query> queries;
  for (std::size_t attempt = 0; queries.size() < count && attempt < 50 * count; ++attempt) {
    const auto from = test::random_cell_point(navmesh, rng), to = test::random_cell_point(navmesh, rng);
    const std::uint32_t level = mesh.cells[from.cell].level;
    if (mesh.cells[to.cell].level != level) continue;
    const WallIndex& walls = levels[level].walls;
    if (walls.clearance(from.point, 1) < kRadius + 0.01 || walls.clearance(to.point, 1) < kRadius + 0.01) continue;
    auto path = find_corridor(mesh, passable, from, to);
    if (!path) continue;
    Corridor corridor = make_corridor(navmesh, *path);
    queries.push_back({std::move(*path), std::move(corridor), level});
  }
  return queries;
}

bool inside_cell(const navmesh::CellMesh& mesh, std::uint32_t cell, const Vec2& p) {
  const auto& loop = mesh.cells[cell].vertices;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i)
    if (cross(mesh.vertices[loop[(i + 1) % n]] - mesh.vertices[loop[i]], p - mesh.vertices[loop[i]]) < -1e-9)
      return false;
  return true;
}

// The point of `piece` nearest to `wall`.
Vec2 nearest_on(const Segment2& piece, const Segment2& wall) {
  auto project = [&](const Vec2& q) {
    const Vec2 d = piece.b - piece.a;
    const double len2 = d.squaredNorm();
    return Vec2(piece.a + (len2 > 0 ? std::clamp((q - piece.a).dot(d) / len2, 0.0, 1.0) : 0.0) * d);
  };
  const Vec2 candidates[] = {piece.a, piece.b, project(wall.a), project(wall.b)};
  return *std::min_element(std::begin(candidates), std::end(candidates), [&](const Vec2& x, const Vec2& y) {
    return point_segment_distance(x, wall) < point_segment_distance(y, wall);
  });
}

// Clearance of a string-pulled path, split by where the nearest approach
// lies: in the start or goal cell, whose wall corners the Corridor carries,
// or in the cells between, whose walls all lie beyond the chords between
// portal ends.
struct LineCheck {
  bool crosses = false;
  double middle = std::numeric_limits<double>::infinity(), ends = std::numeric_limits<double>::infinity();
};

LineCheck check_line(const std::vector<Vec2>& line, const Query& query, const navmesh::CellMesh& mesh,
                     const WallIndex& walls) {
  LineCheck check;
  const std::uint32_t first = query.path.cells.front(), last = query.path.cells.back();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Segment2 piece{line[i - 1], line[i]};
    for (std::uint32_t w : walls.near(piece.a, piece.b, 2 * kRadius)) {
      if (segments_intersect(piece, walls.wall(w))) check.crosses = true;
      const double d = segment_distance(piece, walls.wall(w));
      if (d >= std::min(check.middle, check.ends)) continue;
      const Vec2 p = nearest_on(piece, walls.wall(w));
      double& slot = inside_cell(mesh, first, p) || inside_cell(mesh, last, p) ? check.ends : check.middle;
      slot = std::min(slot, d);
    }
  }
  return check;
}

// True when the polyline through the portal middles keeps the radius from
// every portal end and from the end cells' corners: then it is a path the
// disc could take, and the string pulled one, the shortest of them, may not
// be longer.
bool midpoints_keep_radius(const Corridor& c) {
  std::vector<Vec2> points{c.start};
  for (const auto& p : c.portals) points.push_back((p.left + p.right) / 2);
  points.push_back(c.goal);
  std::vector<Vec2> corners;
  for (const auto& p : c.portals) corners.insert(corners.end(), {p.left, p.right});
  corners.insert(corners.end(), c.start_corners.begin(), c.start_corners.end());
  corners.insert(corners.end(), c.goal_corners.begin(), c.goal_corners.end());
  for (std::size_t i = 1; i < points.size(); ++i)
    for (const Vec2& corner : corners)
      if (point_segment_distance(corner, {points[i - 1], points[i]}) < kRadius) return false;
  return true;
}

void check_model(const std::string& name) {
  const navmesh::NavMesh& navmesh = test::baked(name);
  const std::vector<Level> levels = levels_of(navmesh.cells);
  const std::vector<Query> queries = random_queries(navmesh, levels, 2000, 20040101);
  ASSERT_EQ(queries.size(), 2000u) << name;
  double middle_clearance = std::numeric_limits<double>::infinity(), end_clearance = middle_clearance;
  double ratio_sum = 0;
  std::size_t crossings = 0, too_close = 0, too_close_at_ends = 0, disorder = 0, longer = 0, not_comparable = 0;
  std::size_t portals = 0, points = 0, long_queries = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Corridor& c = queries[q].corridor;
    const auto line = string_pull(c, kRadius);
    ASSERT_GE(line.size(), 2u);
    EXPECT_EQ(line.front(), c.start);
    EXPECT_EQ(line.back(), c.goal);
    const LineCheck check = check_line(line, queries[q], navmesh.cells, levels[queries[q].level].walls);
    middle_clearance = std::min(middle_clearance, check.middle);
    end_clearance = std::min(end_clearance, check.ends);
    if (check.ends < kRadius - 0.01 && too_close_at_ends++ < 3)
      ADD_FAILURE() << name << " query " << q << ": clearance " << check.ends << " in the end cells from ("
                    << c.start.transpose() << ") to (" << c.goal.transpose() << "), " << c.portals.size() << " portals";
    if (check.crosses && crossings++ < 3) ADD_FAILURE() << name << " query " << q << " crosses a wall";
    if (check.middle < kRadius - 0.01 && too_close++ < 3)
      ADD_FAILURE() << name << " query " << q << ": clearance " << check.middle << " from (" << c.start.transpose()
                    << ") to (" << c.goal.transpose() << "), " << c.portals.size() << " portals";
    const std::string order = portal_order_error(line, c);
    if (!order.empty() && disorder++ < 3) ADD_FAILURE() << name << " query " << q << ": " << order;
    const double length = polyline_length(line), straight_line = (c.goal - c.start).norm();
    EXPECT_GE(length, straight_line - 1e-9);
    // The point funnel is never longer than the midpoints; the disc's path
    // only when the midpoints' path is one a disc can take.
    EXPECT_LE(polyline_length(string_pull(c, 0.0)), midpoint_length(c) + 1e-9);
    if (!midpoints_keep_radius(c))
      ++not_comparable;
    else if (length > midpoint_length(c) + 1e-9)
      ++longer;
    if (straight_line > 1) ratio_sum += length / straight_line, ++long_queries;
    portals += c.portals.size(), points += line.size();
  }
  EXPECT_EQ(crossings, 0u) << name;
  EXPECT_EQ(too_close, 0u) << name;
  EXPECT_GE(middle_clearance, kRadius - 0.01) << name;
  EXPECT_EQ(disorder, 0u) << name;
  EXPECT_EQ(longer, 0u) << name;
  // The start and goal lie at least radius + 1 cm from every wall, so the
  // end cells' corners can be kept at the radius too.
  EXPECT_EQ(too_close_at_ends, 0u) << name;
  EXPECT_GE(end_clearance, kRadius - 0.01) << name;
  std::printf(
      "[ corridor ] %s: %zu queries, %.1f portals and %.1f points per path; min clearance %.5f m between "
      "the end cells, %.5f m in them (%zu paths under r - 1 cm there); length / straight %.3f; "
      "%zu midpoint paths closer than r to a corner\n",
      name.c_str(), queries.size(), static_cast<double>(portals) / static_cast<double>(queries.size()),
      static_cast<double>(points) / static_cast<double>(queries.size()), middle_clearance, end_clearance,
      too_close_at_ends, ratio_sum / static_cast<double>(long_queries), not_comparable);
}

TEST(StringPullBaked, BuildingKeepsClearanceAndPortalOrder) { check_model("building"); }
TEST(StringPullBaked, CityKeepsClearanceAndPortalOrder) { check_model("city"); }

// A point strictly inside a convex cell: a random convex combination of its
// vertices.
Vec2 random_point_in_cell(const navmesh::CellMesh& mesh, std::uint32_t cell, Rng& rng) {
  Vec2 sum = Vec2::Zero();
  double total = 0;
  for (std::uint32_t v : mesh.cells[cell].vertices) {
    const double w = rng.uniform(0.05, 1.0);
    sum += w * mesh.vertices[v], total += w;
  }
  return sum / total;
}

TEST(VisualDirectionBaked, UnitAndInsideTheFirstPortalsCone) {
  const navmesh::NavMesh& navmesh = test::baked("building");
  const std::vector<Level> levels = levels_of(navmesh.cells);
  Rng rng(7);
  std::size_t checked = 0;
  for (const Query& q : random_queries(navmesh, levels, 300, 42)) {
    const Corridor& c = q.corridor;
    if (c.portals.empty()) continue;
    const auto k = static_cast<std::size_t>(rng.below(c.portals.size()));
    const Vec2 p = random_point_in_cell(navmesh.cells, q.path.cells[k], rng);
    const double threshold = rng.uniform(0.0, 0.6);
    const auto v = visual_direction(c, k, p, kRadius, threshold);
    ASSERT_NEAR(v.direction.norm(), 1.0, 1e-9);
    EXPECT_GE(v.portals_seen, 1u);
    // The cone towards portal k shrunk by the radius (or its middle).
    const auto& portal = c.portals[k];
    const double width = (portal.left - portal.right).norm();
    const Vec2 inwards = (portal.right - portal.left) * (std::min(kRadius, width / 2) / width);
    const Vec2 l = (portal.left + inwards - p).normalized(), r = (portal.right - inwards - p).normalized();
    EXPECT_GE(cross(r, v.direction), -1e-9);
    EXPECT_GE(cross(v.direction, l), -1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 250u);
}

// Walks the corridor along visual_direction; true when it reaches the goal
// without crossing a wall. Also lowers `clearance` to the nearest wall seen:
// the cones keep the walker inside the cells, not away from their walls
// (that is L&D's personal-space module), so this is reported, not asserted.
bool follow(const Corridor& c, const WallIndex& walls, double threshold, std::size_t& steps, double& clearance) {
  constexpr double dt = 0.1, speed = 1.3, step = dt * speed;
  Vec2 p = c.start;
  std::size_t first = 0;
  const auto budget = static_cast<std::size_t>(3 * polyline_length(string_pull(c, kRadius)) / step) + 200;
  for (std::size_t s = 0; s < budget && p != c.goal; ++s, ++steps) {
    const auto v = visual_direction(c, first, p, kRadius, threshold);
    const Vec2 next = (c.goal - p).norm() <= step ? c.goal : Vec2(p + step * v.direction);
    for (std::uint32_t w : walls.near(p, next, kRadius)) {
      if (segments_intersect({p, next}, walls.wall(w))) return false;
      clearance = std::min(clearance, segment_distance({p, next}, walls.wall(w)));
    }
    // Portals this step crossed are behind the agent now.
    while (first < c.portals.size() && segments_intersect({p, next}, {c.portals[first].left, c.portals[first].right}))
      ++first;
    p = next;
  }
  return p == c.goal;
}

TEST(VisualDirectionBaked, FollowingItReachesTheGoalWithoutCrossingWalls) {
  const navmesh::NavMesh& navmesh = test::baked("building");
  const std::vector<Level> levels = levels_of(navmesh.cells);
  const auto queries = random_queries(navmesh, levels, 200, 1234);
  ASSERT_EQ(queries.size(), 200u);
  // Skimming the walls, L&D's middle ground, and through the portal middles.
  for (const double threshold : {0.02, 0.1, 0.5}) {
    std::size_t reached = 0, steps = 0;
    double clearance = std::numeric_limits<double>::infinity();
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
      const bool ok = follow(queries[qi].corridor, levels[queries[qi].level].walls, threshold, steps, clearance);
      if (!ok && qi - reached < 3) ADD_FAILURE() << "threshold " << threshold << ": query " << qi << " failed";
      reached += ok;
    }
    EXPECT_EQ(reached, queries.size()) << threshold;
    std::printf(
        "[ corridor ] visual direction, threshold %.2f rad: %zu/%zu building queries reached in %zu steps, "
        "nearest wall %.3f m\n",
        threshold, reached, queries.size(), steps, clearance);
  }
}

}  // namespace
}  // namespace throng::planning
