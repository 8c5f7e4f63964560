// Property tests of the exact predicates against an integer oracle: points on
// a grid of 2^-20 m steps with |coordinate| < 2^10 are exact doubles, and
// their orientation determinant is exact in 128-bit integers.
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace throng {
namespace {

constexpr double kGrid = 0x1.0p-20;

struct GridPoint {
  std::int64_t x, y;
  Vec2 v() const { return {static_cast<double>(x) * kGrid, static_cast<double>(y) * kGrid}; }
};

__extension__ using i128 = __int128;

int exact_orientation(GridPoint a, GridPoint b, GridPoint c) {
  const i128 d = static_cast<i128>(b.x - a.x) * (c.y - a.y) - static_cast<i128>(b.y - a.y) * (c.x - a.x);
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}

GridPoint random_point(Rng& r) {
  const std::int64_t range = std::int64_t{1} << 29;  // |coordinate| < 512 m
  return {static_cast<std::int64_t>(r.below(2 * range)) - range, static_cast<std::int64_t>(r.below(2 * range)) - range};
}

// c on the line ab up to a perturbation of `wiggle` grid steps: the hard cases.
GridPoint near_collinear(Rng& r, GridPoint a, GridPoint b, int wiggle) {
  const std::int64_t k = static_cast<std::int64_t>(r.below(9)) - 4;
  return {a.x + k * (b.x - a.x) / 4 + static_cast<std::int64_t>(r.below(2 * wiggle + 1)) - wiggle,
          a.y + k * (b.y - a.y) / 4 + static_cast<std::int64_t>(r.below(2 * wiggle + 1)) - wiggle};
}

int as_int(Orientation o) { return static_cast<int>(o); }

TEST(Orientation, HandMadeCases) {
  EXPECT_EQ(orientation({0, 0}, {1, 0}, {0, 1}), Orientation::counter_clockwise);
  EXPECT_EQ(orientation({0, 0}, {1, 0}, {0, -1}), Orientation::clockwise);
  EXPECT_EQ(orientation({0, 0}, {1, 1}, {3, 3}), Orientation::collinear);
  // Floating-point evaluation of this one is famously wrong (Kettner et al.).
  EXPECT_EQ(orientation({0.5, 0.5}, {12, 12}, {24, 24}), Orientation::collinear);
}

TEST(Orientation, AgreesWithExactOracleOnRandomAndNearDegenerateInput) {
  Rng r(2024);
  int collinear_seen = 0;
  for (int i = 0; i < 20000; ++i) {
    const GridPoint a = random_point(r), b = random_point(r);
    const GridPoint c = i % 2 ? random_point(r) : near_collinear(r, a, b, i % 4 == 0 ? 0 : 1);
    const int expected = exact_orientation(a, b, c);
    collinear_seen += expected == 0;
    ASSERT_EQ(as_int(orientation(a.v(), b.v(), c.v())), expected) << "case " << i;
    // Antisymmetry and cyclic invariance hold exactly.
    ASSERT_EQ(as_int(orientation(b.v(), a.v(), c.v())), -expected);
    ASSERT_EQ(as_int(orientation(b.v(), c.v(), a.v())), expected);
  }
  EXPECT_GT(collinear_seen, 1000);  // the degenerate branch was really exercised
}

bool exact_segments_intersect(GridPoint a, GridPoint b, GridPoint c, GridPoint d) {
  const int o1 = exact_orientation(a, b, c), o2 = exact_orientation(a, b, d);
  const int o3 = exact_orientation(c, d, a), o4 = exact_orientation(c, d, b);
  auto on = [](GridPoint p, GridPoint q, GridPoint s) {
    return std::min(p.x, q.x) <= s.x && s.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= s.y &&
           s.y <= std::max(p.y, q.y);
  };
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // proper crossing
  if (o1 == 0 && on(a, b, c)) return true;
  if (o2 == 0 && on(a, b, d)) return true;
  if (o3 == 0 && on(c, d, a)) return true;
  if (o4 == 0 && on(c, d, b)) return true;
  return false;
}

TEST(SegmentsIntersect, AgreesWithExactOracle) {
  Rng r(77);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const GridPoint a = random_point(r), b = random_point(r);
    GridPoint c = random_point(r), d = random_point(r);
    if (i % 3 == 0) c = near_collinear(r, a, b, 0);  // endpoints on the other segment's line
    if (i % 5 == 0) d = near_collinear(r, a, b, 1);
    const bool expected = exact_segments_intersect(a, b, c, d);
    hits += expected;
    ASSERT_EQ(segments_intersect({a.v(), b.v()}, {c.v(), d.v()}), expected) << "case " << i;
  }
  EXPECT_GT(hits, 1000);
}

TEST(SegmentIntersection, CrossingPointAndSpecialCases) {
  const auto p = segment_intersection({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 1.0, 1e-15);
  EXPECT_NEAR(p->y(), 1.0, 1e-15);
  EXPECT_FALSE(segment_intersection({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}).has_value());  // parallel
  EXPECT_FALSE(segment_intersection({{0, 0}, {2, 0}}, {{1, 0}, {3, 0}}).has_value());  // overlap
  const auto touch = segment_intersection({{0, 0}, {2, 0}}, {{2, 0}, {2, 5}});       // shared endpoint
  ASSERT_TRUE(touch.has_value());
  EXPECT_EQ(*touch, Vec2(2, 0));
}

TEST(SegmentIntersection, PointLiesOnBothSegmentsForRandomCrossings) {
  Rng r(9);
  int checked = 0;
  for (int i = 0; i < 5000; ++i) {
    const Segment2 s{{r.uniform(-100, 100), r.uniform(-100, 100)}, {r.uniform(-100, 100), r.uniform(-100, 100)}};
    const Segment2 t{{r.uniform(-100, 100), r.uniform(-100, 100)}, {r.uniform(-100, 100), r.uniform(-100, 100)}};
    const auto p = segment_intersection(s, t);
    if (!p) continue;
    ++checked;
    for (const Segment2& seg : {s, t}) {
      const Vec2 d = seg.direction();
      const double along = (*p - seg.a).dot(d) / d.squaredNorm();
      ASSERT_GE(along, -1e-9);
      ASSERT_LE(along, 1 + 1e-9);
      ASSERT_LT(std::abs(cross(d.normalized(), *p - seg.a)), 1e-9);
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(LocateInPolygon, LShape) {
  const Polygon2 l{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}};
  EXPECT_EQ(locate_in_polygon(l, {0.5, 3}), PolygonSide::inside);
  EXPECT_EQ(locate_in_polygon(l, {3, 3}), PolygonSide::outside);
  EXPECT_EQ(locate_in_polygon(l, {1, 2}), PolygonSide::boundary);
  EXPECT_EQ(locate_in_polygon(l, {4, 0}), PolygonSide::boundary);
}

TEST(IsConvex, RegularPolygonsAreConvexInBothOrientations) {
  for (int n = 3; n < 40; ++n) {
    Polygon2 p;
    for (int i = 0; i < n; ++i) p.vertices.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
    ASSERT_TRUE(is_convex(p)) << n;
    std::reverse(p.vertices.begin(), p.vertices.end());
    ASSERT_TRUE(is_convex(p)) << n;
  }
}

TEST(IsConvex, RejectsReflexCornersStarsAndDegenerateLoops) {
  EXPECT_FALSE(is_convex(Polygon2{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}}));  // L
  Polygon2 star;  // pentagram: every turn has the same sign, but it winds twice
  for (int i = 0; i < 5; ++i) star.vertices.emplace_back(std::cos(4 * M_PI * i / 5), std::sin(4 * M_PI * i / 5));
  EXPECT_FALSE(is_convex(star));
  EXPECT_FALSE(is_convex(Polygon2{{{0, 0}, {1, 1}, {2, 2}}}));  // flat
  EXPECT_TRUE(is_convex(Polygon2{{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}}));  // collinear vertex is fine
}

}  // namespace
}  // namespace throng
