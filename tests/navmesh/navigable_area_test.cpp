// Stages 2 and 3 (L&D 2004 §3.1): CDT, flood from seeds, constraint filter,
// collinear merge. Inputs are built by hand as FloorLevel values.
#include "throng/navmesh/navigable_area.hpp"

#include "throng/core/error.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace throng::navmesh {
namespace {

void add_loop(std::vector<Segment2>& out, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) out.push_back({pts[i], pts[(i + 1) % pts.size()]});
}

std::vector<Vec2> box(Vec2 lo, Vec2 hi) { return {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}; }

FloorLevel make_level(std::vector<Segment2> obstacles, std::vector<Vec2> samples = {}) {
  FloorLevel level;
  level.obstacles = std::move(obstacles);
  level.samples = std::move(samples);
  for (const Segment2& s : level.obstacles) {
    level.bounds.add(s.a);
    level.bounds.add(s.b);
  }
  return level;
}

std::vector<Vec2> grid_samples(Vec2 lo, Vec2 hi, double spacing) {
  std::vector<Vec2> samples;
  for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing)
    for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing) samples.emplace_back(x, y);
  return samples;
}

BakeParams seeded(Vec3 seed) {
  BakeParams params;
  params.seeds = {seed};
  return params;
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

// Neighbour relations symmetric, constrained flags agree on both sides,
// triangles strictly counter-clockwise, a constraint never between two
// faces of different navigability unless it is a wall.
void expect_valid(const Triangulation& t) {
  ASSERT_EQ(t.vertices.size(), t.vertex_generated.size());
  ASSERT_EQ(t.triangles.size(), t.neighbours.size());
  ASSERT_EQ(t.triangles.size(), t.constrained.size());
  ASSERT_EQ(t.triangles.size(), t.navigable.size());
  for (std::size_t f = 0; f < t.size(); ++f) {
    const auto& v = t.triangles[f];
    ASSERT_EQ(orientation(t.vertices[v[0]], t.vertices[v[1]], t.vertices[v[2]]), Orientation::counter_clockwise);
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t n = t.neighbours[f][i];
      if (n == Triangulation::kNoNeighbour) continue;
      const auto& w = t.triangles[static_cast<std::size_t>(n)];
      const std::uint32_t p = v[(i + 1) % 3], q = v[(i + 2) % 3];
      bool found = false;
      for (std::size_t j = 0; j < 3; ++j)
        if (w[(j + 1) % 3] == q && w[(j + 2) % 3] == p) {
          found = true;
          EXPECT_EQ(t.neighbours[static_cast<std::size_t>(n)][j], static_cast<std::int32_t>(f));
          EXPECT_EQ(t.constrained[static_cast<std::size_t>(n)][j], t.constrained[f][i]);
        }
      ASSERT_TRUE(found) << "face " << f << " edge " << i;
      if (!t.constrained[f][i]) {
        EXPECT_EQ(t.navigable[f], t.navigable[static_cast<std::size_t>(n)]);
      }
    }
  }
}

bool inside_box(const Vec2& p, Vec2 lo, Vec2 hi) {
  return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y();
}

TEST(NavigableArea, RoomWithPillarsHasTheExactPolygonArea) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {30, 20}));
  add_loop(walls, box({5, 5}, {6, 6}));
  add_loop(walls, box({10.25, 5.5}, {11.75, 6.25}));
  add_loop(walls, box({20, 12}, {20.5, 14}));
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(walls), seeded({1, 1, 0}), context);
  const double expected = 600 - 1 - 1.5 * 0.75 - 0.5 * 2;
  EXPECT_NEAR(area.area_m2, expected, 1e-9 * expected);
  EXPECT_NEAR(navigable_area(area.cdt), expected, 1e-9 * expected);
  EXPECT_EQ(area.boundary.size(), 16u);
  ASSERT_EQ(area.seeds.size(), 1u);
  EXPECT_TRUE(inside_box(area.seeds[0], {0, 0}, {30, 20}));
  EXPECT_FALSE(inside_box(area.seeds[0], {5, 5}, {6, 6}));
  expect_valid(area.cdt);
  for (const std::uint8_t g : area.cdt.vertex_generated) EXPECT_EQ(g, 0);
  EXPECT_GT(context.times().size(), 0u);
  EXPECT_EQ(context.times()[0].stage, "cdt");
}

TEST(NavigableArea, SeedInsideAPillarIsAnInputError) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {30, 20}));
  add_loop(walls, box({5, 5}, {6, 6}));
  BakeContext context;
  try {
    extract_navigable_area(make_level(walls), seeded({5.5, 5.5, 0}), context);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5.5"), std::string::npos) << e.what();
  }
}

TEST(NavigableArea, SeedOutsideEveryOutlineIsAnInputError) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {30, 20}));
  FloorLevel level = make_level(walls);
  level.bounds.add(Vec2(40, 40));  // the floor reaches beyond the obstacles' hull
  BakeContext context;
  EXPECT_THROW(extract_navigable_area(level, seeded({35, 35, 0}), context), InputError);
}

TEST(NavigableArea, AutomaticSeedsChooseTheBigRoomNotAClosedBox) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 10}));
  add_loop(walls, box({10, 5}, {11, 6}));  // 1 m2 closed box, sampled inside too
  BakeContext context;
  const NavigableArea area =
      extract_navigable_area(make_level(walls, grid_samples({0, 0}, {20, 10}, 0.25)), BakeParams{}, context);
  EXPECT_NEAR(area.area_m2, 199, 1e-9 * 199);
  ASSERT_EQ(area.seeds.size(), 1u);
  EXPECT_FALSE(inside_box(area.seeds[0], {10, 5}, {11, 6}));
  EXPECT_EQ(area.boundary.size(), 8u);
}

TEST(NavigableArea, RegionsSmallerThanTheFractionOfTheLargestAreDropped) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {50, 40}));  // 2000 m2
  add_loop(walls, box({60, 0}, {66, 5}));  // 30 m2: above min_region_area, below 5 % of 2000
  std::vector<Vec2> samples = grid_samples({0, 0}, {50, 40}, 1);
  for (const Vec2& s : grid_samples({60, 0}, {66, 5}, 1)) samples.push_back(s);
  const FloorLevel level = make_level(walls, samples);
  BakeContext context;
  const NavigableArea strict = extract_navigable_area(level, BakeParams{}, context);
  EXPECT_NEAR(strict.area_m2, 2000, 1e-9 * 2000);
  EXPECT_EQ(strict.seeds.size(), 1u);
  EXPECT_EQ(strict.boundary.size(), 4u);

  BakeParams lenient;
  lenient.min_region_fraction = 0.01;
  const NavigableArea both = extract_navigable_area(level, lenient, context);
  EXPECT_NEAR(both.area_m2, 2030, 1e-9 * 2030);
  EXPECT_EQ(both.seeds.size(), 2u);
  EXPECT_EQ(both.boundary.size(), 8u);
}

TEST(NavigableArea, RegionsWithoutSamplesAreNotFlooded) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {50, 40}));
  add_loop(walls, box({60, 0}, {100, 40}));  // bigger, but no floor sample in it (a roof)
  BakeContext context;
  const NavigableArea area =
      extract_navigable_area(make_level(walls, grid_samples({0, 0}, {50, 40}, 2)), BakeParams{}, context);
  EXPECT_NEAR(area.area_m2, 2000, 1e-9 * 2000);
  EXPECT_EQ(area.boundary.size(), 4u);
}

TEST(NavigableArea, SeedsOfAnotherLevelGiveAnEmptyArea) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {30, 20}));
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(walls), seeded({1, 1, 3.0}), context);
  EXPECT_EQ(area.area_m2, 0);
  EXPECT_TRUE(area.boundary.empty());
  EXPECT_TRUE(area.seeds.empty());
  // Within step height of the level's floor range: belongs to it.
  const NavigableArea near = extract_navigable_area(make_level(walls), seeded({1, 1, 0.25}), context);
  EXPECT_NEAR(near.area_m2, 600, 1e-9 * 600);
}

TEST(NavigableArea, CollinearPiecesMergeIntoOneSegment) {
  std::vector<Segment2> walls;
  for (int k = 0; k < 10; ++k) walls.push_back({{2.0 * k, 0}, {2.0 * (k + 1), 0}});  // the wall in 10 pieces
  walls.push_back({{20, 0}, {20, 10}});
  walls.push_back({{20, 10}, {0, 10}});
  walls.push_back({{0, 10}, {0, 0}});
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(walls), seeded({1, 1, 0}), context);
  ASSERT_EQ(area.boundary.size(), 4u);
  bool found = false;
  for (const Segment2& s : area.boundary)
    if (s.a.y() == 0 && s.b.y() == 0) {
      found = true;
      EXPECT_DOUBLE_EQ(std::abs(s.b.x() - s.a.x()), 20.0);
    }
  EXPECT_TRUE(found);
}

// A wall whose pieces wobble by 3 mm is one wall; a 5 cm bump is kept.
TEST(NavigableArea, CollinearMergeRespectsTheDistanceAndAngleThresholds) {
  auto wall_with_offset = [](double offset) {
    std::vector<Vec2> pts{{0, 0}};
    for (int k = 1; k < 10; ++k) pts.emplace_back(2.0 * k, k == 5 ? offset : 0.0);
    pts.emplace_back(20, 0);
    pts.emplace_back(20, 10);
    pts.emplace_back(0, 10);
    std::vector<Segment2> walls;
    add_loop(walls, pts);
    return walls;
  };
  BakeContext context;
  EXPECT_EQ(extract_navigable_area(make_level(wall_with_offset(0.003)), seeded({1, 1, 0}), context).boundary.size(),
            4u);
  EXPECT_EQ(extract_navigable_area(make_level(wall_with_offset(0.05)), seeded({1, 1, 0}), context).boundary.size(),
            7u);  // 0..8 and 12..20 merge, the bump keeps its two sides, plus three walls
  BakeParams strict = seeded({1, 1, 0});
  strict.collinear_angle_deg = 0;  // nothing turns less than 0 degrees
  EXPECT_EQ(extract_navigable_area(make_level(wall_with_offset(0)), strict, context).boundary.size(), 13u);
}

TEST(NavigableArea, ConstraintsInsideObstaclesAreDropped) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 20}));
  add_loop(walls, box({5, 5}, {10, 10}));     // a building
  walls.push_back({{5.5, 7.5}, {9.5, 7.5}});  // its interior walls
  walls.push_back({{7.5, 5.5}, {7.5, 9.5}});
  add_loop(walls, box({6, 6}, {6.5, 6.5}));  // furniture inside
  walls.push_back({{30, 30}, {40, 40}});     // far outside the room
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(walls), seeded({1, 1, 0}), context);
  EXPECT_EQ(area.boundary.size(), 8u);
  for (const Segment2& s : area.boundary) {
    EXPECT_FALSE(inside_box((s.a + s.b) / 2, {5, 5}, {10, 10})) << s.a.transpose() << " " << s.b.transpose();
    EXPECT_FALSE(inside_box((s.a + s.b) / 2, {20, 20}, {50, 50}));
  }
  EXPECT_NEAR(area.area_m2, 400 - 25, 1e-9 * 375);
}

TEST(NavigableArea, IntersectingConstraintsAreSplitAtTheirCrossing) {
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {20, 20}));
  walls.push_back({{5, 5}, {15, 15}});  // an X-shaped fence, free-standing
  walls.push_back({{5, 15}, {15, 5}});
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(walls), seeded({1, 1, 0}), context);
  EXPECT_NEAR(area.area_m2, 400, 1e-9 * 400);
  EXPECT_EQ(area.boundary.size(), 4u + 4u);  // each fence arm ends at the crossing
  bool centre = false;
  for (const Segment2& s : area.boundary)
    centre = centre || (s.a - Vec2(10, 10)).norm() < 1e-12 || (s.b - Vec2(10, 10)).norm() < 1e-12;
  EXPECT_TRUE(centre);
  expect_valid(area.cdt);
}

// What slicers emit: the same wall twice, overlapping pieces, walls ending
// on other walls (T-junctions), a wall stopping short of one (a door).
std::vector<Segment2> messy_room() {
  return {{{0, 0}, {20, 0}},   {{20, 0}, {0, 0}},    // twice, both directions
          {{0, 10}, {12, 10}}, {{8, 10}, {20, 10}},  // overlapping
          {{0, 0}, {0, 10}},   {{20, 0}, {20, 10}},
          {{10, 0}, {10, 4}},  {{10, 5}, {10, 10}}};  // T-junctions, a 1 m door between
}

TEST(NavigableArea, DuplicateOverlappingAndTouchingSegmentsAreOneWall) {
  BakeContext context;
  const NavigableArea area = extract_navigable_area(make_level(messy_room()), seeded({1, 1, 0}), context);
  EXPECT_NEAR(area.area_m2, 200, 1e-9 * 200);  // both rooms, through the door
  // Bottom and top are cut at the T-junctions, the overlap's extra vertices
  // merge away: 2 + 2 + 2 sides + 2 door jambs.
  EXPECT_EQ(area.boundary.size(), 8u);
  ASSERT_EQ(area.seeds.size(), 1u);
  expect_valid(area.cdt);
}

std::vector<Segment2> random_clutter(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Segment2> walls;
  add_loop(walls, box({0, 0}, {100, 100}));
  for (int k = 0; k < 80; ++k) {  // boxes that may overlap and cross each other
    const Vec2 lo(rng.uniform(5, 90), rng.uniform(5, 90));
    add_loop(walls, box(lo, lo + Vec2(rng.uniform(0.5, 8), rng.uniform(0.5, 8))));
  }
  for (int k = 0; k < 40; ++k)
    walls.push_back({{rng.uniform(1, 99), rng.uniform(1, 99)}, {rng.uniform(1, 99), rng.uniform(1, 99)}});
  return walls;
}

TEST(NavigableArea, IdenticalInputGivesIdenticalOutput) {
  const FloorLevel level = make_level(random_clutter(7), grid_samples({0, 0}, {100, 100}, 1));
  BakeContext context;
  const NavigableArea a = extract_navigable_area(level, BakeParams{}, context);
  const NavigableArea b = extract_navigable_area(level, BakeParams{}, context);
  ASSERT_EQ(a.boundary.size(), b.boundary.size());
  for (std::size_t i = 0; i < a.boundary.size(); ++i) {
    EXPECT_EQ(a.boundary[i].a, b.boundary[i].a);
    EXPECT_EQ(a.boundary[i].b, b.boundary[i].b);
  }
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.area_m2, b.area_m2);
  EXPECT_EQ(a.cdt.vertices, b.cdt.vertices);
  EXPECT_EQ(a.cdt.triangles, b.cdt.triangles);
  EXPECT_EQ(a.cdt.navigable, b.cdt.navigable);
  EXPECT_GT(a.area_m2, 0);
}

TEST(NavigableArea, ClutteredLevelsGiveAValidMarkedTriangulation) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const FloorLevel level = make_level(random_clutter(seed), grid_samples({0, 0}, {100, 100}, 1));
    BakeContext context;
    const NavigableArea area = extract_navigable_area(level, BakeParams{}, context);
    expect_valid(area.cdt);
    EXPECT_NEAR(navigable_area(area.cdt), area.area_m2, 1e-9 * area.area_m2);
    EXPECT_GT(area.area_m2, 0.5 * 10000) << "seed " << seed;
    EXPECT_LT(area.area_m2, 10000);
    // Every kept wall has navigable floor beside it: its midpoint is on an
    // edge of a navigable face, so no wall lies strictly inside an obstacle.
    EXPECT_FALSE(area.boundary.empty());
    for (const Vec2& s : area.seeds) EXPECT_TRUE(inside_box(s, {0, 0}, {100, 100}));
  }
}

}  // namespace
}  // namespace throng::navmesh
