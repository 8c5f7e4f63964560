// Stage 1, slice (L&D 2004 §3.1): floor levels and obstacle segments from
// hand-made meshes and from the real models.

#include "throng/navmesh/slice.hpp"

#include "throng/core/error.hpp"
#include "throng/core/predicates.hpp"
#include "throng/mesh/load_model.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace throng::navmesh {
namespace {

// A TriangleMesh made by hand, one object per call of begin().
class MeshMaker {
 public:
  MeshMaker& begin(const std::string& name) {
    mesh_.objects.push_back({name, "", {0.8f, 0.8f, 0.8f}});
    return *this;
  }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    if (mesh_.objects.empty()) begin("default");
    const auto base = static_cast<std::uint32_t>(mesh_.positions.size());
    for (const Vec3& v : {a, b, c}) mesh_.positions.push_back((v + offset_).cast<float>());
    mesh_.triangles.push_back({base, base + 1, base + 2});
    mesh_.triangle_object.push_back(static_cast<std::uint32_t>(mesh_.objects.size() - 1));
  }
  // Counter-clockwise seen from the side the face points to.
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  // A floor quad facing up at height z.
  void floor(double x0, double y0, double x1, double y1, double z) {
    quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
  }
  // A closed axis-aligned box, outward faces.
  void box(const Vec3& lo, const Vec3& hi) {
    const std::array<Vec3, 4> b{Vec3(lo.x(), lo.y(), lo.z()), Vec3(hi.x(), lo.y(), lo.z()),
                                Vec3(hi.x(), hi.y(), lo.z()), Vec3(lo.x(), hi.y(), lo.z())};
    std::array<Vec3, 4> t = b;
    for (Vec3& v : t) v.z() = hi.z();
    quad(t[0], t[1], t[2], t[3]);
    quad(b[3], b[2], b[1], b[0]);
    for (std::size_t k = 0; k < 4; ++k) quad(b[k], b[(k + 1) % 4], t[(k + 1) % 4], t[k]);
  }
  // A closed prism over a convex counter-clockwise footprint, outward faces.
  void prism(const std::vector<Vec2>& footprint, double z0, double z1) {
    const std::size_t n = footprint.size();
    const auto at = [&](std::size_t k, double z) { return Vec3(footprint[k % n].x(), footprint[k % n].y(), z); };
    for (std::size_t k = 1; k + 1 < n; ++k) {
      triangle(at(0, z1), at(k, z1), at(k + 1, z1));
      triangle(at(0, z0), at(k + 1, z0), at(k, z0));
    }
    for (std::size_t k = 0; k < n; ++k) quad(at(k, z0), at(k + 1, z0), at(k + 1, z1), at(k, z1));
  }
  void set_offset(const Vec3& offset) { offset_ = offset; }
  const mesh::TriangleMesh& mesh() const { return mesh_; }

 private:
  mesh::TriangleMesh mesh_;
  Vec3 offset_ = Vec3::Zero();
};

SliceResult run_slice(const mesh::TriangleMesh& mesh, BakeContext* context = nullptr) {
  BakeContext local;
  return slice(mesh, BakeParams{}, context ? *context : local);
}

bool same_point(const Vec2& p, const Vec2& q, double tolerance) { return (p - q).norm() <= tolerance; }

bool has_segment(const std::vector<Segment2>& segments, const Vec2& a, const Vec2& b, double tolerance = 1e-6) {
  return std::any_of(segments.begin(), segments.end(), [&](const Segment2& s) {
    return (same_point(s.a, a, tolerance) && same_point(s.b, b, tolerance)) ||
           (same_point(s.a, b, tolerance) && same_point(s.b, a, tolerance));
  });
}

// The four sides of the rectangle [x0, x1] x [y0, y1].
std::vector<Segment2> rectangle(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

void expect_rectangle(const std::vector<Segment2>& segments, double x0, double y0, double x1, double y1) {
  for (const Segment2& side : rectangle(x0, y0, x1, y1))
    EXPECT_TRUE(has_segment(segments, side.a, side.b))
        << "missing (" << side.a.transpose() << ") - (" << side.b.transpose() << ")";
}

// A 10 x 10 m floor with a box standing on it.
MeshMaker floor_with_box(const Vec3& box_lo, const Vec3& box_hi, const Vec3& offset = Vec3::Zero()) {
  MeshMaker maker;
  maker.set_offset(offset);
  maker.begin("floor").floor(0, 0, 10, 10, 0);
  maker.begin("box").box(box_lo, box_hi);
  return maker;
}

TEST(Slice, FlatFloorWithTallBoxGivesItsOutlineAndTheFloorBorder) {
  const MeshMaker maker = floor_with_box({3, 4, 0}, {5, 6.5, 2.5});
  BakeContext context;
  const SliceResult result = run_slice(maker.mesh(), &context);
  ASSERT_EQ(result.levels.size(), 1u);
  const FloorLevel& level = result.levels[0];
  EXPECT_NEAR(level.height, 0.0, 1e-9);
  EXPECT_NEAR(level.min_height, 0.0, 1e-9);
  EXPECT_NEAR(level.max_height, 0.0, 1e-9);
  EXPECT_NEAR(level.floor_area, 100.0, 1e-9);
  EXPECT_NEAR(level.bounds.min.x(), 0.0, 1e-12);
  EXPECT_NEAR(level.bounds.max.y(), 10.0, 1e-12);
  // The box's top is above head height: only its walls cut the slab.
  EXPECT_EQ(level.obstacles.size(), 8u);
  expect_rectangle(level.obstacles, 3, 4, 5, 6.5);
  expect_rectangle(level.obstacles, 0, 0, 10, 10);
  ASSERT_FALSE(level.samples.empty());
  for (const Vec2& p : level.samples) EXPECT_TRUE(level.bounds.contains(p));
  EXPECT_EQ(context.count("levels"), 1);
  EXPECT_EQ(context.count("rays"), 400);
  EXPECT_EQ(context.count("obstacle_segments"), 8);
  EXPECT_GE(context.count("floor_samples"), 400);
}

TEST(Slice, BoxLowerThanTheStepIsWalkedOver) {
  const SliceResult result = run_slice(floor_with_box({3, 4, 0}, {5, 6.5, 0.2}).mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_EQ(result.levels[0].obstacles.size(), 4u);
  expect_rectangle(result.levels[0].obstacles, 0, 0, 10, 10);
  EXPECT_NEAR(result.levels[0].max_height, 0.2, 1e-6);  // float model coordinates
}

TEST(Slice, BoxAboveHeadHeightIsNoObstacle) {
  const SliceResult result = run_slice(floor_with_box({3, 4, 2.0}, {5, 6.5, 3.0}).mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_EQ(result.levels[0].obstacles.size(), 4u);
  expect_rectangle(result.levels[0].obstacles, 0, 0, 10, 10);
}

TEST(Slice, TableIsAnObstacleAndItsTopIsNoLevel) {
  MeshMaker maker;
  maker.begin("floor").floor(0, 0, 10, 10, 0);
  maker.begin("table").box({3, 4, 0.7}, {4.6, 4.8, 0.75});
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{3, 4}, {4.5, 4}, {4.5, 4.7}, {3, 4.7}})
    maker.box({x, y, 0}, {x + 0.1, y + 0.1, 0.7});
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  expect_rectangle(result.levels[0].obstacles, 3, 4, 4.6, 4.8);
  expect_rectangle(result.levels[0].obstacles, 4.5, 4.7, 4.6, 4.8);  // a leg
  // Nothing outside the table but the border.
  for (const Segment2& s : result.levels[0].obstacles) {
    const bool on_table = s.a.x() >= 3 - 1e-6 && s.b.x() <= 4.6 + 1e-6 && std::min(s.a.y(), s.b.y()) >= 4 - 1e-6 &&
                          std::max(s.a.y(), s.b.y()) <= 4.8 + 1e-6;
    const bool on_border = s.a.x() == 0 || s.a.x() == 10 || s.a.y() == 0 || s.a.y() == 10;
    EXPECT_TRUE(on_table || on_border) << s.a.transpose() << " - " << s.b.transpose();
  }
}

TEST(Slice, TwoStoreysAreTwoLevels) {
  MeshMaker maker;
  maker.begin("ground").box({0, 0, -0.2}, {10, 10, 0});
  maker.begin("storey").box({0, 0, 3.8}, {10, 10, 4});
  BakeContext context;
  const SliceResult result = run_slice(maker.mesh(), &context);
  ASSERT_EQ(result.levels.size(), 2u);
  EXPECT_NEAR(result.levels[0].height, 0.0, 1e-9);
  EXPECT_NEAR(result.levels[1].height, 4.0, 1e-9);
  for (const FloorLevel& level : result.levels) {
    EXPECT_NEAR(level.floor_area, 100.0, 1e-9);
    EXPECT_EQ(level.obstacles.size(), 4u);
    expect_rectangle(level.obstacles, 0, 0, 10, 10);
  }
  EXPECT_EQ(context.count("levels"), 2);
}

TEST(Slice, DropOfOneMetreIsABorder) {
  MeshMaker maker;
  maker.begin("low").box({0, 0, -0.2}, {10, 10, 0});
  maker.begin("high").box({10, 0, 0.8}, {20, 10, 1.0});
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 2u);
  const FloorLevel &low = result.levels[0], &high = result.levels[1];
  EXPECT_NEAR(low.height, 0.0, 1e-9);
  EXPECT_NEAR(high.height, 1.0, 1e-9);
  EXPECT_NEAR(low.bounds.max.x(), 10.0, 1e-12);
  EXPECT_NEAR(high.bounds.min.x(), 10.0, 1e-12);
  expect_rectangle(low.obstacles, 0, 0, 10, 10);
  expect_rectangle(high.obstacles, 10, 0, 20, 10);
  // The high slab stands in the low level's slab: its outline is an obstacle
  // there too, but beyond the border, where the flood never goes.
  for (const Segment2& s : low.obstacles) {
    const bool border = (s.a.x() == 0 || s.a.y() == 0 || s.a.y() == 10) && s.b.x() <= 10;
    EXPECT_TRUE(border || std::min(s.a.x(), s.b.x()) >= 10 - 1e-6) << s.a.transpose() << " - " << s.b.transpose();
  }
  // Seen from above, the low slab is below the high level's slab: the border only.
  EXPECT_EQ(high.obstacles.size(), 4u);
}

TEST(Slice, RampOfTheStepHeightPerCellIsOneLevel) {
  MeshMaker maker;
  // 1 in 10: 5 cm per cell, within the slope and the step; climbs 2 m.
  maker.begin("ramp").quad({0, 0, 0}, {20, 0, 2}, {20, 5, 2}, {0, 5, 0});
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_NEAR(result.levels[0].min_height, 0.025, 1e-9);
  EXPECT_NEAR(result.levels[0].max_height, 1.975, 1e-9);
  // The ramp is floor, not an obstacle of itself: the border only.
  EXPECT_EQ(result.levels[0].obstacles.size(), 4u);
}

TEST(Slice, WalkableHillSteeperThanTheStepPerCellIsOneLevel) {
  MeshMaker maker;
  // 40 degrees: 0.42 m per 0.5 m cell, more than the 0.3 m step, but a
  // smooth slope within the walkable limit, not a ledge.
  const double rise = 10 * std::tan(40 * M_PI / 180);
  maker.begin("hill").quad({0, 0, 0}, {10, 0, rise}, {10, 5, rise}, {0, 5, 0});
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_GT(result.levels[0].max_height - result.levels[0].min_height, 7.0);
  EXPECT_EQ(result.levels[0].obstacles.size(), 4u);  // the border only, nothing across the slope
}

TEST(Slice, LedgeOnFlatGroundStaysABorderThoughSlopesClimbMore) {
  MeshMaker maker;
  // A 0.4 m ledge: less than a 40-degree slope climbs per cell, but flat on
  // both sides, so it is a step too high, not a slope.
  maker.begin("low").floor(0, 0, 10, 10, 0);
  maker.begin("high").floor(10, 0, 20, 10, 0.4);
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 2u);
}

TEST(Slice, DiagonalStaircaseIsClimbedNotBlocked) {
  // Ten solid steps of 0.2 x 0.6 m, 3 m wide, running at 45 degrees up to a
  // landing at 2 m; the ground goes on under them.
  const Vec2 u = Vec2(1, 1).normalized(), v = perp(u), start(10, 2);
  const auto local = [&](double a, double b) -> Vec2 { return start + a * u + b * v; };
  MeshMaker maker;
  maker.begin("ground").floor(0, 0, 30, 30, 0);
  for (int k = 0; k < 10; ++k)
    maker.begin("step").prism({local(0.6 * k, 0), local(0.6 * (k + 1), 0), local(0.6 * (k + 1), 3), local(0.6 * k, 3)},
                              0, 0.2 * (k + 1));
  maker.begin("landing").prism({local(6, 0), local(12, 0), local(12, 3), local(6, 3)}, 0, 2.0);
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_NEAR(result.levels[0].max_height, 2.0, 1e-6);
  // Up the middle of the stair and onto the landing: no riser is in the way.
  const Segment2 climb{local(0.1, 1.5), local(8, 1.5)};
  for (const Segment2& s : result.levels[0].obstacles)
    EXPECT_FALSE(segments_intersect(climb, s)) << s.a.transpose() << " - " << s.b.transpose();
}

TEST(Slice, SteepSlopeIsNoFloor) {
  MeshMaker maker;
  maker.begin("floor").floor(0, 0, 10, 10, 0);
  // 60 degrees: steeper than the 45-degree limit, so not floor, an obstacle.
  maker.begin("slope").quad({12, 0, 0}, {22, 0, 17.32}, {22, 10, 17.32}, {12, 10, 0});
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_LE(result.levels[0].bounds.max.x(), 10.0);
}

TEST(Slice, UndersideOfAThickSlabIsNoLevel) {
  MeshMaker maker;
  maker.begin("ground").box({0, 0, -0.5}, {10, 10, 0});  // bottom 0.5 m below: more than a step
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_NEAR(result.levels[0].height, 0.0, 1e-9);
}

TEST(Slice, FloorWoundUpsideDownIsStillFound) {
  MeshMaker maker;
  maker.begin("floor").quad({0, 0, 0}, {0, 10, 0}, {10, 10, 0}, {10, 0, 0});  // faces down
  const SliceResult result = run_slice(maker.mesh());
  ASSERT_EQ(result.levels.size(), 1u);
  EXPECT_NEAR(result.levels[0].floor_area, 100.0, 1e-9);
}

TEST(Slice, ModelWithoutFloorIsAnInputError) {
  MeshMaker maker;
  maker.begin("wall").quad({0, 0, 0}, {10, 0, 0}, {10, 0, 3}, {0, 0, 3});
  maker.begin("wall").quad({10, 0, 0}, {10, 10, 0}, {10, 10, 3}, {10, 0, 3});
  EXPECT_THROW(run_slice(maker.mesh()), InputError);
  try {
    run_slice(maker.mesh());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no walkable floor"), std::string::npos) << e.what();
  }
}

TEST(Slice, FloorTooSmallIsAnInputError) {
  MeshMaker maker;
  maker.begin("floor").floor(0, 0, 3, 3, 0);  // 9 m², below min_region_area
  EXPECT_THROW(run_slice(maker.mesh()), InputError);
}

TEST(Slice, FarFromTheOriginGivesTheSameObstaclesShifted) {
  const Vec3 offset(1e6, -1e6, 1e6);  // coordinates stay exact in float at this offset
  const SliceResult near = run_slice(floor_with_box({3, 4, 0}, {5, 6.5, 1.0}).mesh());
  const SliceResult far = run_slice(floor_with_box({3, 4, 0}, {5, 6.5, 1.0}, offset).mesh());
  ASSERT_EQ(near.levels.size(), 1u);
  ASSERT_EQ(far.levels.size(), 1u);
  EXPECT_NEAR(far.levels[0].height, 1e6, 1e-6);
  const auto& a = near.levels[0].obstacles;
  const auto& b = far.levels[0].obstacles;
  ASSERT_EQ(a.size(), b.size());
  const Vec2 shift = offset.head<2>();
  for (const Segment2& s : a) EXPECT_TRUE(has_segment(b, s.a + shift, s.b + shift)) << s.a.transpose();
  ASSERT_EQ(near.levels[0].samples.size(), far.levels[0].samples.size());
  for (std::size_t k = 0; k < near.levels[0].samples.size(); ++k)
    EXPECT_LE((near.levels[0].samples[k] + shift - far.levels[0].samples[k]).norm(), 1e-6);
}

std::vector<Vec3> object_vertices(const mesh::TriangleMesh& mesh, std::uint32_t object) {
  std::vector<Vec3> vertices;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    if (mesh.triangle_object[t] == object)
      for (std::uint32_t v : mesh.triangles[t]) vertices.push_back(mesh.positions[v].cast<double>());
  return vertices;
}

TEST(Slice, OfficeBuildingIsOneLevelWithOpenExits) {
  const mesh::TriangleMesh mesh = mesh::load_model(THRONG_ASSET_BUILDING);
  BakeContext context;
  const SliceResult result = run_slice(mesh, &context);
  ASSERT_EQ(result.levels.size(), 1u);
  const FloorLevel& level = result.levels[0];
  EXPECT_NEAR(level.height, 0.0, 1e-6);
  EXPECT_GT(level.obstacles.size(), 100u);
  EXPECT_GT(level.samples.size(), 100u);

  std::uint32_t exit_main = 0;
  bool found = false;
  for (std::uint32_t object : mesh.objects_named("exit"))
    if (mesh.objects[object].name == "exit_main") exit_main = object, found = true;
  ASSERT_TRUE(found);
  Aabb2 marker;
  for (const Vec3& v : object_vertices(mesh, exit_main)) marker.add(Vec2(v.head<2>()));
  ASSERT_NEAR(marker.size().y(), 1.8, 1e-4);
  // Walk through the opening at several places across it: nothing is in the way.
  for (int k = 1; k < 10; ++k) {
    const double y = marker.min.y() + 0.01 + (marker.size().y() - 0.02) * k / 10.0;
    const Segment2 path{{marker.min.x(), y}, {marker.max.x(), y}};
    for (const Segment2& s : level.obstacles)
      EXPECT_FALSE(segments_intersect(path, s)) << "at y " << y << ": " << s.a.transpose() << " - " << s.b.transpose();
  }
  // ... and the opening is one: the wall stops at both of its sides.
  const Segment2 along_wall{{0, marker.min.y() - 0.5}, {0, marker.max.y() + 0.5}};
  int walls = 0;
  for (const Segment2& s : level.obstacles) walls += segments_intersect(along_wall, s) ? 1 : 0;
  EXPECT_GE(walls, 2);
}

TEST(Slice, OfficeWallsAreExactRectangles) {
  const mesh::TriangleMesh mesh = mesh::load_model(THRONG_ASSET_BUILDING);
  const SliceResult result = run_slice(mesh);
  ASSERT_EQ(result.levels.size(), 1u);
  // Every wall and piece of furniture is a box: its outline is in the obstacles.
  std::size_t boxes = 0;
  for (std::uint32_t object = 0; object < mesh.objects.size(); ++object) {
    const std::string& name = mesh.objects[object].name;
    if (name.rfind("wall", 0) != 0 && name.rfind("desk", 0) != 0 && name.rfind("cabinet", 0) != 0) continue;
    const std::vector<Vec3> vertices = object_vertices(mesh, object);
    // Walls with openings are several boxes: check each 8-vertex group of 12 triangles.
    for (std::size_t first = 0; first + 36 <= vertices.size(); first += 36) {
      Aabb3 box;
      for (std::size_t k = first; k < first + 36; ++k) box.add(vertices[k]);
      if (box.min.z() > 0.3 || box.max.z() < 0.3) continue;
      expect_rectangle(result.levels[0].obstacles, box.min.x(), box.min.y(), box.max.x(), box.max.y());
      ++boxes;
    }
  }
  EXPECT_GT(boxes, 50u);
}

TEST(Slice, NavTestHasSeveralLevelsOrATallOne) {
  const mesh::TriangleMesh mesh = mesh::load_model(std::string(THRONG_EXTERNAL_ASSETS) + "/nav_test.obj");
  const SliceResult result = run_slice(mesh);
  ASSERT_FALSE(result.levels.empty());
  double tallest = 0;
  for (const FloorLevel& level : result.levels) tallest = std::max(tallest, level.max_height - level.min_height);
  EXPECT_TRUE(result.levels.size() >= 2 || tallest > 1.0) << result.levels.size() << " levels, " << tallest << " m";
  for (std::size_t k = 1; k < result.levels.size(); ++k)
    EXPECT_LE(result.levels[k - 1].height, result.levels[k].height);
  for (const FloorLevel& level : result.levels) EXPECT_FALSE(level.obstacles.empty());
}

TEST(Slice, UndulatingTerrainIsOneLevelSpanningMetres) {
  const mesh::TriangleMesh mesh = mesh::load_model(std::string(THRONG_EXTERNAL_ASSETS) + "/undulating.obj");
  const SliceResult result = run_slice(mesh);
  ASSERT_EQ(result.levels.size(), 1u);
  const FloorLevel& level = result.levels[0];
  EXPECT_GT(level.max_height - level.min_height, 3.0);
  // About 5 km from the origin, in world coordinates.
  EXPECT_GT(level.bounds.min.x(), 4990.0);
  EXPECT_GT(level.floor_area, 5000.0);
}

void expect_same(const SliceResult& a, const SliceResult& b) {
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t k = 0; k < a.levels.size(); ++k) {
    const FloorLevel &x = a.levels[k], &y = b.levels[k];
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.min_height, y.min_height);
    EXPECT_EQ(x.max_height, y.max_height);
    EXPECT_EQ(x.floor_area, y.floor_area);
    ASSERT_EQ(x.obstacles.size(), y.obstacles.size());
    for (std::size_t s = 0; s < x.obstacles.size(); ++s) {
      EXPECT_EQ(x.obstacles[s].a, y.obstacles[s].a);
      EXPECT_EQ(x.obstacles[s].b, y.obstacles[s].b);
    }
    ASSERT_EQ(x.samples.size(), y.samples.size());
    for (std::size_t s = 0; s < x.samples.size(); ++s) EXPECT_EQ(x.samples[s], y.samples[s]);
  }
}

SliceResult slice_with_threads(const mesh::TriangleMesh& mesh, std::size_t threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return run_slice(mesh);
}

TEST(Slice, ResultDoesNotDependOnTheThreadCount) {
  for (const std::string& path :
       {std::string(THRONG_EXTERNAL_ASSETS) + "/nav_test.obj", std::string(THRONG_ASSET_BUILDING)}) {
    const mesh::TriangleMesh mesh = mesh::load_model(path);
    const SliceResult one = slice_with_threads(mesh, 1);
    const SliceResult two = slice_with_threads(mesh, 2);
    ASSERT_FALSE(one.levels.empty()) << path;
    expect_same(one, two);
    expect_same(one, slice_with_threads(mesh, 2));  // and from one run to the next
  }
}

}  // namespace
}  // namespace throng::navmesh
