// Stage 4 (L&D 2004 §3.1, "Minimal distance between corners and walls").
// Inputs are NavigableArea values built by hand (boundary + seeds), or the
// output of stage 3 where the pipeline is the point.
#include "throng/navmesh/refine_bottlenecks.hpp"

#include "throng/core/error.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"
#include "throng/core/timer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace throng::navmesh {
namespace {

void add_loop(std::vector<Segment2>& out, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) out.push_back({pts[i], pts[(i + 1) % pts.size()]});
}

std::vector<Vec2> box(Vec2 lo, Vec2 hi) { return {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}; }

NavigableArea make_area(std::vector<Segment2> boundary, std::vector<Vec2> seeds) {
  NavigableArea area;
  area.boundary = std::move(boundary);
  area.seeds = std::move(seeds);
  return area;
}

double triangle_area(const Triangulation& t, std::size_t f) {
  const Vec2& a = t.vertices[t.triangles[f][0]];
  const Vec2& b = t.vertices[t.triangles[f][1]];
  const Vec2& c = t.vertices[t.triangles[f][2]];
  return 0.5 * cross(b - a, c - a);
}

double navigable_area(const Triangulation& t) {
  double area = 0;
  for (std::size_t f = 0; f < t.size(); ++f)
    if (t.navigable[f]) area += triangle_area(t, f);
  return area;
}

void expect_valid(const Triangulation& t) {
  ASSERT_EQ(t.vertices.size(), t.vertex_generated.size());
  ASSERT_EQ(t.triangles.size(), t.neighbours.size());
  ASSERT_EQ(t.triangles.size(), t.constrained.size());
  ASSERT_EQ(t.triangles.size(), t.navigable.size());
  for (std::size_t f = 0; f < t.size(); ++f) {
    const auto& v = t.triangles[f];
    ASSERT_EQ(orientation(t.vertices[v[0]], t.vertices[v[1]], t.vertices[v[2]]), Orientation::counter_clockwise)
        << "face " << f;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t n = t.neighbours[f][i];
      if (n == Triangulation::kNoNeighbour) continue;
      const auto un = static_cast<std::size_t>(n);
      const auto& w = t.triangles[un];
      const std::uint32_t p = v[(i + 1) % 3], q = v[(i + 2) % 3];
      bool found = false;
      for (std::size_t j = 0; j < 3; ++j)
        if (w[(j + 1) % 3] == q && w[(j + 2) % 3] == p) {
          found = true;
          ASSERT_EQ(t.neighbours[un][j], static_cast<std::int32_t>(f));
          ASSERT_EQ(t.constrained[un][j], t.constrained[f][i]);
        }
      ASSERT_TRUE(found) << "face " << f << " edge " << i;
      if (!t.constrained[f][i]) {
        ASSERT_EQ(t.navigable[f], t.navigable[un]) << "the flood crossed a free edge";
      }
    }
  }
}

struct Edge {
  Vec2 p, q;
  double length() const { return (q - p).norm(); }
};

// Free edges of navigable faces, each once.
std::vector<Edge> free_edges(const Triangulation& t) {
  std::vector<Edge> edges;
  for (std::size_t f = 0; f < t.size(); ++f) {
    if (!t.navigable[f]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t n = t.neighbours[f][i];
      if (t.constrained[f][i] || (n != Triangulation::kNoNeighbour && static_cast<std::size_t>(n) < f)) continue;
      edges.push_back({t.vertices[t.triangles[f][(i + 1) % 3]], t.vertices[t.triangles[f][(i + 2) % 3]]});
    }
  }
  return edges;
}

// The shortest free edge with one end satisfying `at_p` and the other `at_q`.
template <typename P, typename Q>
double shortest_free_between(const Triangulation& t, P at_p, Q at_q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Edge& e : free_edges(t))
    if ((at_p(e.p) && at_q(e.q)) || (at_p(e.q) && at_q(e.p))) best = std::min(best, e.length());
  return best;
}

bool has_free_edge(const Triangulation& t, Vec2 p, Vec2 q, double tolerance = 1e-9) {
  for (const Edge& e : free_edges(t))
    if (((e.p - p).norm() < tolerance && (e.q - q).norm() < tolerance) ||
        ((e.p - q).norm() < tolerance && (e.q - p).norm() < tolerance))
      return true;
  return false;
}

// The rule's negation at the fixed point: no navigable triangle (A, B, C)
// with BC a wall, a free edge at A, A from the environment and P_A strictly
// inside BC (beyond a tolerance far above rounding).
std::size_t rule_violations(const Triangulation& t) {
  std::size_t violations = 0;
  for (std::size_t f = 0; f < t.size(); ++f) {
    if (!t.navigable[f]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::uint32_t a = t.triangles[f][i];
      if (t.vertex_generated[a] || !t.constrained[f][i]) continue;
      if (t.constrained[f][(i + 1) % 3] && t.constrained[f][(i + 2) % 3]) continue;
      const Vec2& pa = t.vertices[a];
      const Vec2& pb = t.vertices[t.triangles[f][(i + 1) % 3]];
      const Vec2& pc = t.vertices[t.triangles[f][(i + 2) % 3]];
      const Vec2 d = pc - pb;
      const double len = d.norm(), s = (pa - pb).dot(d) / len;
      const double tolerance = 1e-7 * (1 + len);
      if (s > tolerance && s < len - tolerance) ++violations;
    }
  }
  return violations;
}

std::size_t count_generated(const Triangulation& t) {
  std::size_t n = 0;
  for (const std::uint8_t g : t.vertex_generated) n += g;
  return n;
}

double polygon_area(const std::vector<Vec2>& pts) { return Polygon2{pts}.area(); }

// Everything the adversarial tests demand of any input.
void expect_fixed_point(const NavigableArea& area, double exact_area) {
  BakeContext context;
  RefinementStats stats;
  const Triangulation t = refine_bottlenecks(area, context, &stats);
  expect_valid(t);
  EXPECT_EQ(rule_violations(t), 0u);
  const std::size_t generated = count_generated(t);
  EXPECT_EQ(generated, stats.projections);
  const std::size_t environment = t.vertices.size() - generated;
  EXPECT_LE(generated, environment * area.boundary.size());
  EXPECT_GE(stats.iterations, 1u);
  EXPECT_LE(stats.iterations, 10u);
  EXPECT_NEAR(navigable_area(t), exact_area, 1e-9 * exact_area);
  EXPECT_EQ(context.count("projections"), static_cast<double>(stats.projections));
}

TEST(RefineBottlenecks, CorridorWidthIsTheShortestCrossing) {
  std::vector<Vec2> outline{{0, 0}, {3, 0}, {7, 0}, {12, 0}, {20, 0}, {20, 2}, {14.5, 2}, {9, 2}, {5, 2}, {0, 2}};
  std::vector<Segment2> walls;
  add_loop(walls, outline);
  BakeContext context;
  RefinementStats stats;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{1, 1}}), context, &stats);
  expect_valid(t);
  const auto bottom = [](const Vec2& p) { return std::abs(p.y()) < 1e-9; };
  const auto top = [](const Vec2& p) { return std::abs(p.y() - 2) < 1e-9; };
  EXPECT_NEAR(shortest_free_between(t, bottom, top), 2.0, 0.01);
  EXPECT_GT(stats.projections, 0u);
  EXPECT_EQ(rule_violations(t), 0u);
  // Every interior corner now faces the opposite wall straight across.
  for (const double x : {3.0, 7.0, 12.0}) EXPECT_TRUE(has_free_edge(t, {x, 0}, {x, 2}, 1e-6)) << x;
  for (const double x : {5.0, 9.0, 14.5}) EXPECT_TRUE(has_free_edge(t, {x, 2}, {x, 0}, 1e-6)) << x;
  EXPECT_NEAR(navigable_area(t), 40, 1e-9 * 40);
}

TEST(RefineBottlenecks, DoorBetweenTwoRoomsIsSpannedByItsWidth) {
  // A 0.2 m thick wall at x = 10 with a 0.9 m door, y in [4.55, 5.45].
  const std::vector<Vec2> outline{{0, 0},     {10, 0},    {10, 4.55},   {10.2, 4.55}, {10.2, 0}, {20.2, 0},
                                  {20.2, 10}, {10.2, 10}, {10.2, 5.45}, {10, 5.45},   {10, 10},  {0, 10}};
  std::vector<Segment2> walls;
  add_loop(walls, outline);
  BakeContext context;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{2, 2}, {18, 8}}), context);
  expect_valid(t);
  const auto jamb_low = [](const Vec2& p) { return p.x() > 10 - 1e-9 && p.x() < 10.2 + 1e-9 && p.y() <= 4.55 + 1e-9; };
  const auto jamb_high = [](const Vec2& p) { return p.x() > 10 - 1e-9 && p.x() < 10.2 + 1e-9 && p.y() >= 5.45 - 1e-9; };
  EXPECT_NEAR(shortest_free_between(t, jamb_low, jamb_high), 0.9, 0.01);
  EXPECT_EQ(rule_violations(t), 0u);
  EXPECT_NEAR(navigable_area(t), polygon_area(outline), 1e-9 * polygon_area(outline));
}

TEST(RefineBottlenecks, DoorInAZeroThicknessWallNavigableOnBothSides) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 10}));
  walls.push_back({{10, 0}, {10, 4.55}});
  walls.push_back({{10, 5.45}, {10, 10}});
  walls.push_back({{3, 3}, {6, 3.5}});  // a free-standing screen in the first room
  BakeContext context;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{2, 2}}), context);
  expect_valid(t);
  EXPECT_TRUE(has_free_edge(t, {10, 4.55}, {10, 5.45}));
  EXPECT_EQ(rule_violations(t), 0u);
  EXPECT_NEAR(navigable_area(t), 200, 1e-9 * 200);
  for (std::size_t f = 0; f < t.size(); ++f) EXPECT_TRUE(t.navigable[f]);  // both rooms, through the door
}

TEST(RefineBottlenecks, LShapedCornerProjectsOnBothOuterWalls) {
  const std::vector<Vec2> outline{{0, 0}, {10, 0}, {10, 10}, {8, 10}, {8, 2}, {0, 2}};
  std::vector<Segment2> walls;
  add_loop(walls, outline);
  BakeContext context;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{1, 1}}), context);
  expect_valid(t);
  EXPECT_TRUE(has_free_edge(t, {8, 2}, {8, 0}));
  EXPECT_TRUE(has_free_edge(t, {8, 2}, {10, 2}));
  EXPECT_EQ(rule_violations(t), 0u);
  EXPECT_NEAR(navigable_area(t), polygon_area(outline), 1e-9 * polygon_area(outline));
}

TEST(RefineBottlenecks, GapBetweenTwoPillarsIsAFreeSegment) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 12}));
  add_loop(walls, box({5, 5}, {6, 6}));
  add_loop(walls, box({7.5, 5.4}, {8.5, 6.4}));  // 1.5 m away, shifted so no corner faces a corner
  BakeContext context;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{1, 1}}), context);
  expect_valid(t);
  const auto first = [](const Vec2& p) { return std::abs(p.x() - 6) < 1e-9 && p.y() >= 5 && p.y() <= 6; };
  const auto second = [](const Vec2& p) { return std::abs(p.x() - 7.5) < 1e-9 && p.y() >= 5.4 && p.y() <= 6.4; };
  EXPECT_NEAR(shortest_free_between(t, first, second), 1.5, 0.01);
  EXPECT_TRUE(has_free_edge(t, {6, 6}, {7.5, 6}, 1e-6));
  EXPECT_TRUE(has_free_edge(t, {7.5, 5.4}, {6, 5.4}, 1e-6));
  EXPECT_EQ(rule_violations(t), 0u);
  EXPECT_NEAR(navigable_area(t), 240 - 2, 1e-9 * 238);
}

TEST(RefineBottlenecks, CountsAndTimesGoToTheContext) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 12}));
  add_loop(walls, box({5, 5}, {6, 6}));
  BakeContext context;
  RefinementStats stats;
  const Triangulation t = refine_bottlenecks(make_area(walls, {{1, 1}}), context, &stats);
  std::size_t navigable = 0;
  for (const std::uint8_t n : t.navigable) navigable += n;
  EXPECT_EQ(context.count("triangles"), static_cast<double>(navigable));
  EXPECT_EQ(context.count("constrained_segments"), 8.0 + static_cast<double>(stats.projections));
  EXPECT_EQ(context.count("free_segments"), static_cast<double>(free_edges(t).size()));
  // Euler on a planar region with one hole: F - E + V = 0.
  EXPECT_EQ(static_cast<double>(t.vertices.size()) - context.count("constrained_segments") -
                context.count("free_segments") + context.count("triangles"),
            0.0);
  ASSERT_EQ(context.times().size(), 1u);
  EXPECT_EQ(context.times()[0].stage, "bottlenecks");
}

TEST(RefineBottlenecks, IdenticalInputGivesIdenticalOutput) {
  Rng rng(3);
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {60, 60}));
  for (int k = 0; k < 30; ++k) {
    const Vec2 lo(rng.uniform(2, 50), rng.uniform(2, 50));
    add_loop(walls, box(lo, lo + Vec2(rng.uniform(0.5, 6), rng.uniform(0.5, 6))));
  }
  BakeContext context;
  const NavigableArea area = make_area(walls, {{1, 1}});
  const Triangulation a = refine_bottlenecks(area, context), b = refine_bottlenecks(area, context);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.navigable, b.navigable);
  EXPECT_EQ(a.vertex_generated, b.vertex_generated);
  EXPECT_GT(count_generated(a), 0u);
}

TEST(RefineBottlenecks, PipelineKeepsTheAreaOfStageThree) {
  FloorLevel level;
  add_loop(level.obstacles, box({0, 0}, {30, 20}));
  add_loop(level.obstacles, box({5, 5}, {6, 6}));
  add_loop(level.obstacles, box({10.25, 5.5}, {11.75, 6.25}));
  for (int k = 0; k < 6; ++k) level.obstacles.push_back({{15.0 + k, 2}, {16.0 + k, 2}});  // a wall in 6 pieces
  level.bounds.add(Vec2(0, 0));
  level.bounds.add(Vec2(30, 20));
  BakeParams params;
  params.seeds = {{1, 1, 0}};
  BakeContext context;
  const NavigableArea area = extract_navigable_area(level, params, context);
  EXPECT_GT(rule_violations(area.cdt), 0u);  // the check can fail: the unrefined CDT breaks the rule
  const Triangulation t = refine_bottlenecks(area, context);
  expect_valid(t);
  EXPECT_NEAR(navigable_area(t), area.area_m2, 1e-9 * area.area_m2);
  EXPECT_EQ(rule_violations(t), 0u);
  ASSERT_EQ(context.times().size(), 2u);
}

TEST(RefineBottlenecks, PipelineOnMessyInputFindsTheDoor) {
  FloorLevel level;
  level.obstacles = {{{0, 0}, {20, 0}}, {{20, 0}, {0, 0}},   {{0, 10}, {12, 10}}, {{8, 10}, {20, 10}},
                     {{0, 0}, {0, 10}}, {{20, 0}, {20, 10}}, {{10, 0}, {10, 4}},  {{10, 5}, {10, 10}}};
  level.bounds.add(Vec2(0, 0));
  level.bounds.add(Vec2(20, 10));
  BakeParams params;
  params.seeds = {{15, 8, 0}};
  BakeContext context;
  const NavigableArea area = extract_navigable_area(level, params, context);
  const Triangulation t = refine_bottlenecks(area, context);
  expect_valid(t);
  EXPECT_TRUE(has_free_edge(t, {10, 4}, {10, 5}));
  EXPECT_NEAR(navigable_area(t), 200, 1e-9 * 200);
  EXPECT_EQ(rule_violations(t), 0u);
}

// --- Adversarial inputs: the loop ends, at a fixed point, within the bound. ---

std::vector<Vec2> star_polygon(Rng& rng, int spikes) {
  std::vector<Vec2> pts;
  const double step = 2 * std::numbers::pi / spikes;
  for (int k = 0; k < spikes; ++k) {
    const double outer = step * (k + rng.uniform(0.3, 0.7)), inner = step * (k + rng.uniform(0.05, 0.25));
    const double r_in = rng.uniform(1, 3), r_out = rng.uniform(4, 12);
    pts.emplace_back(r_in * std::cos(inner), r_in * std::sin(inner));
    pts.emplace_back(r_out * std::cos(outer), r_out * std::sin(outer));
  }
  return pts;
}

TEST(RefineBottlenecks, StarPolygonsReachTheFixedPoint) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed);
    const int spikes = 50 + static_cast<int>(rng.below(151));
    const std::vector<Vec2> star = star_polygon(rng, spikes);
    std::vector<Segment2> walls;
    add_loop(walls, star);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", spikes " + std::to_string(spikes));
    expect_fixed_point(make_area(walls, {{0, 0}}), polygon_area(star));
  }
}

std::vector<Vec2> comb_polygon(Rng& rng, int teeth) {
  std::vector<Vec2> teeth_x;  // left and right of each tooth
  double x = rng.uniform(0.2, 1);
  for (int k = 0; k < teeth; ++k) {
    const double left = x, right = x + rng.uniform(0.1, 2);
    teeth_x.emplace_back(left, right);
    x = right + rng.uniform(0.05, 1.5);
  }
  const double width = x;
  std::vector<Vec2> pts{{0, 0}, {width, 0}, {width, 1}};
  for (auto it = teeth_x.rbegin(); it != teeth_x.rend(); ++it) {
    pts.emplace_back(it->y(), 1);
    pts.emplace_back(it->y(), 1 + rng.uniform(1, 15));
    pts.emplace_back(it->x(), 1 + rng.uniform(1, 15));
    pts.emplace_back(it->x(), 1);
  }
  pts.emplace_back(0, 1);
  return pts;
}

TEST(RefineBottlenecks, CombsReachTheFixedPoint) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed, 1);
    const std::vector<Vec2> comb = comb_polygon(rng, 20 + static_cast<int>(rng.below(80)));
    std::vector<Segment2> walls;
    add_loop(walls, comb);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_fixed_point(make_area(walls, {{0.1, 0.5}}), polygon_area(comb));
  }
}

// A square room with random disjoint rotated rectangles as holes.
TEST(RefineBottlenecks, RoomsWithRandomHolesReachTheFixedPoint) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed, 2);
    std::vector<Segment2> walls;
    add_loop(walls, box({0, 0}, {100, 100}));
    double area = 10000;
    std::vector<std::pair<Vec2, double>> discs;  // bounding circles of the holes
    for (int attempt = 0; attempt < 2000 && discs.size() < 120; ++attempt) {
      const Vec2 centre(rng.uniform(3, 97), rng.uniform(3, 97));
      const double hw = rng.uniform(0.2, 3), hh = rng.uniform(0.2, 3), radius = std::hypot(hw, hh);
      if (centre.x() - radius < 0.5 || centre.y() - radius < 0.5 || centre.x() + radius > 99.5 ||
          centre.y() + radius > 99.5)
        continue;
      bool clear = true;
      for (const auto& [c, r] : discs) clear = clear && (c - centre).norm() > r + radius + rng.uniform(0.01, 1);
      if (!clear) continue;
      discs.emplace_back(centre, radius);
      const double angle = rng.uniform(0, std::numbers::pi);
      const Vec2 u(std::cos(angle), std::sin(angle)), v = perp(u);
      const std::vector<Vec2> rect{centre - hw * u - hh * v, centre + hw * u - hh * v, centre + hw * u + hh * v,
                                   centre - hw * u + hh * v};
      add_loop(walls, rect);
      area -= polygon_area(rect);
    }
    Vec2 seed_point(50, 50);
    for (bool clear = false; !clear;) {
      clear = true;
      for (const auto& [c, r] : discs) clear = clear && (c - seed_point).norm() > r;
      if (!clear) seed_point = Vec2(rng.uniform(1, 99), rng.uniform(1, 99));
    }
    SCOPED_TRACE("seed " + std::to_string(seed) + ", holes " + std::to_string(discs.size()));
    expect_fixed_point(make_area(walls, {seed_point}), area);
  }
}

// Overlapping boxes, crossing segments (CGAL splits them at rounded
// intersection points), end points a hair off other walls, nearly parallel
// walls: through stage 3 into stage 4.
TEST(RefineBottlenecks, NearDegenerateClutterReachesTheFixedPoint) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed, 3);
    FloorLevel level;
    add_loop(level.obstacles, box({0, 0}, {50, 50}));
    for (int k = 0; k < 40; ++k) {
      const Vec2 lo(rng.uniform(2, 45), rng.uniform(2, 45));
      add_loop(level.obstacles, box(lo, lo + Vec2(rng.uniform(0.3, 5), rng.uniform(0.3, 5))));
    }
    for (int k = 0; k < 30; ++k) {
      const Vec2 a(rng.uniform(1, 49), rng.uniform(1, 49)), b(rng.uniform(1, 49), rng.uniform(1, 49));
      level.obstacles.push_back({a, b});
      const Vec2 n = perp(b - a).normalized();
      level.obstacles.push_back({a + 1e-7 * n, a + 0.5 * (b - a) + 1e-7 * n});  // nearly on top of it
      const Vec2 m = a + rng.uniform(0.2, 0.8) * (b - a);
      level.obstacles.push_back({m + 1e-10 * n, m + rng.uniform(0.5, 3) * n});  // ends a hair off it
    }
    level.bounds.add(Vec2(0, 0));
    level.bounds.add(Vec2(50, 50));
    for (double y = 0.25; y < 50; y += 0.5)
      for (double x = 0.25; x < 50; x += 0.5) level.samples.emplace_back(x, y);
    BakeContext context;
    const NavigableArea area = extract_navigable_area(level, BakeParams{}, context);
    RefinementStats stats;
    const Triangulation t = refine_bottlenecks(area, context, &stats);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_valid(t);
    EXPECT_EQ(rule_violations(t), 0u);
    const std::size_t generated = count_generated(t);
    EXPECT_LE(generated, (t.vertices.size() - generated) * area.boundary.size());
    EXPECT_GT(area.area_m2, 1000);
    // Stage 3's merge may move walls by rounding errors here, no more.
    EXPECT_NEAR(navigable_area(t), area.area_m2, 1e-6 * area.area_m2);
  }
}

// --- City-sized input: ~2,600 buildings on 1.3 km x 1.3 km (L&D 2004 §5). ---

struct City {
  FloorLevel level;
  double street_area = 0;
};

// Split a side into 1-4 collinear pieces, as a slicer's output would be.
void add_fragmented_loop(std::vector<Segment2>& out, const std::vector<Vec2>& pts, Rng& rng, int max_pieces) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
    const int pieces = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(max_pieces)));
    Vec2 from = a;
    for (int k = 1; k <= pieces; ++k) {
      const Vec2 to = k == pieces ? b : a + (b - a) * ((k - 0.5 + rng.uniform(0, 0.8)) / pieces);
      out.push_back({from, to});
      from = to;
    }
  }
}

City make_city(std::uint64_t seed, double sample_spacing) {
  Rng rng(seed);
  City city;
  const double side = 1300, pitch = side / 51;
  std::vector<Segment2>& obstacles = city.level.obstacles;
  add_fragmented_loop(obstacles, box({0, 0}, {side, side}), rng, 60);
  city.street_area = side * side;
  for (int i = 0; i < 51; ++i)
    for (int j = 0; j < 51; ++j) {
      const Vec2 lot(i * pitch, j * pitch);
      const Vec2 lo = lot + Vec2(rng.uniform(2.5, 4.5), rng.uniform(2.5, 4.5));
      const Vec2 hi = lot + Vec2(pitch, pitch) - Vec2(rng.uniform(2.5, 4.5), rng.uniform(2.5, 4.5));
      std::vector<Vec2> outline = box(lo, hi);
      double footprint = (hi - lo).prod();
      if (rng.uniform() < 0.4) {  // an L-shaped building: notch out a corner
        const double a = rng.uniform(2, 8), b = rng.uniform(2, 8);
        outline = {lo,
                   {hi.x(), lo.y()},
                   {hi.x(), hi.y() - b},
                   {hi.x() - a, hi.y() - b},
                   {hi.x() - a, hi.y()},
                   {lo.x(), hi.y()}};
        footprint -= a * b;
      }
      add_fragmented_loop(obstacles, outline, rng, 4);
      obstacles.push_back({lo + Vec2(1, 1), lo + Vec2(1, 5)});  // an interior wall, dropped by stage 3
      city.street_area -= footprint;
    }
  for (double y = sample_spacing / 2; y < side; y += sample_spacing)
    for (double x = sample_spacing / 2; x < side; x += sample_spacing) city.level.samples.emplace_back(x, y);
  city.level.bounds.add(Vec2(0, 0));
  city.level.bounds.add(Vec2(side, side));
  return city;
}

TEST(RefineBottlenecks, CitySizedInputIsBakedInSeconds) {
  const City city = make_city(2004, 1.0);
  BakeContext context;
  Stopwatch watch;
  const NavigableArea area = extract_navigable_area(city.level, BakeParams{}, context);
  const double stage3 = watch.seconds();
  RefinementStats stats;
  const Triangulation t = refine_bottlenecks(area, context, &stats);
  const double total = watch.seconds();
  std::printf("[ city     ] %zu obstacle segments, %zu samples -> %zu boundary segments, %zu regions\n",
              city.level.obstacles.size(), city.level.samples.size(), area.boundary.size(), area.seeds.size());
  std::printf("[ city     ] stages 2-3 %.3f s, stage 4 %.3f s, total %.3f s\n", stage3, total - stage3, total);
  std::printf("[ city     ] %zu projections in %zu passes; %g triangles, %g constrained, %g free segments\n",
              stats.projections, stats.iterations, context.count("triangles"), context.count("constrained_segments"),
              context.count("free_segments"));
  EXPECT_EQ(area.seeds.size(), 1u);  // the street network; building interiors are dropped
  EXPECT_NEAR(area.area_m2, city.street_area, 1e-9 * city.street_area);
  EXPECT_NEAR(navigable_area(t), city.street_area, 1e-9 * city.street_area);
  EXPECT_EQ(rule_violations(t), 0u);
  expect_valid(t);
  // Stage 3 merged every fragmented side back: 4 or 6 walls per building.
  EXPECT_GE(area.boundary.size(), 4u * 2601 + 4);
  EXPECT_LE(area.boundary.size(), 6u * 2601 + 4);
}

}  // namespace
}  // namespace throng::navmesh
