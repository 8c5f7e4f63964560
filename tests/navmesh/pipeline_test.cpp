// The whole bake (slice → navigable area → bottlenecks → cells → topology →
// abstraction → roadmap) against ground truth computed here from the model
// geometry alone:
//  - navigable or not, point by point, on the office building and the city;
//  - portal widths that are the true clearances of hand-built rooms;
//  - structural invariants of the cells, portals and abstraction tree on the
//    building, the stadium and two external meshes.

#include "throng/navmesh/bake.hpp"

#include "throng/core/geometry.hpp"
#include "throng/core/predicates.hpp"
#include "throng/core/rng.hpp"
#include "throng/core/timer.hpp"
#include "throng/mesh/load_model.hpp"
#include "throng/mesh/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace throng::navmesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Hand-made models

class ModelMaker {
 public:
  void begin_object(std::string name) {
    mesh_.objects.push_back({std::move(name), "", {0.8f, 0.8f, 0.8f}});
  }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto base = static_cast<std::uint32_t>(mesh_.positions.size());
    for (const Vec3* p : {&a, &b, &c}) mesh_.positions.push_back(p->cast<float>());
    mesh_.triangles.push_back({base, base + 1, base + 2});
    mesh_.triangle_object.push_back(static_cast<std::uint32_t>(mesh_.objects.size() - 1));
  }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  // A horizontal floor rectangle facing up.
  void floor(double x0, double y0, double x1, double y1, double z = 0) {
    quad({x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z});
  }
  // A closed prism over a convex counter-clockwise footprint, faces outwards.
  void prism(const std::vector<Vec2>& footprint, double z0, double z1) {
    const std::size_t n = footprint.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& p = footprint[i];
      const Vec2& q = footprint[(i + 1) % n];
      quad({p.x(), p.y(), z0}, {q.x(), q.y(), z0}, {q.x(), q.y(), z1}, {p.x(), p.y(), z1});
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Vec2 &a = footprint[0], &b = footprint[i], &c = footprint[i + 1];
      triangle({a.x(), a.y(), z1}, {b.x(), b.y(), z1}, {c.x(), c.y(), z1});
      triangle({a.x(), a.y(), z0}, {c.x(), c.y(), z0}, {b.x(), b.y(), z0});
    }
  }
  void box(double x0, double y0, double x1, double y1, double z0, double z1) {
    prism({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, z0, z1);
  }
  // A wall box of its own object.
  void wall(double x0, double y0, double x1, double y1, double height = 2.5) {
    begin_object("wall_" + std::to_string(walls_++));
    box(x0, y0, x1, y1, 0, height);
  }
  const mesh::TriangleMesh& mesh() const { return mesh_; }

 private:
  mesh::TriangleMesh mesh_;
  int walls_ = 0;
};

// ---------------------------------------------------------------------------
// Small geometry helpers

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Closed triangle containment, either winding.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double d1 = cross(b - a, p - a), d2 = cross(c - b, p - b), d3 = cross(a - c, p - c);
  const bool has_neg = d1 < 0 || d2 < 0 || d3 < 0, has_pos = d1 > 0 || d2 > 0 || d3 > 0;
  return !(has_neg && has_pos);
}

// A uniform grid of buckets over a box; items are registered in every bucket
// their box overlaps.
class BucketGrid {
 public:
  BucketGrid(const Aabb2& bounds, double bucket) : origin_(bounds.min), bucket_(bucket) {
    nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(bounds.size().x() / bucket)));
    ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(bounds.size().y() / bucket)));
    buckets_.resize(static_cast<std::size_t>(nx_ * ny_));
  }
  void insert(const Aabb2& box, std::uint32_t item) {
    const auto [i0, j0] = cell_of(box.min);
    const auto [i1, j1] = cell_of(box.max);
    for (std::int64_t j = j0; j <= j1; ++j)
      for (std::int64_t i = i0; i <= i1; ++i) buckets_[static_cast<std::size_t>(j * nx_ + i)].push_back(item);
  }
  const std::vector<std::uint32_t>& at(const Vec2& p) const {
    const auto [i, j] = cell_of(p);
    return buckets_[static_cast<std::size_t>(j * nx_ + i)];
  }

 private:
  std::pair<std::int64_t, std::int64_t> cell_of(const Vec2& p) const {
    const auto i = static_cast<std::int64_t>(std::floor((p.x() - origin_.x()) / bucket_));
    const auto j = static_cast<std::int64_t>(std::floor((p.y() - origin_.y()) / bucket_));
    return {std::clamp<std::int64_t>(i, 0, nx_ - 1), std::clamp<std::int64_t>(j, 0, ny_ - 1)};
  }
  Vec2 origin_;
  double bucket_;
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

Polygon2 cell_polygon(const CellMesh& mesh, const ConvexCell& cell) {
  Polygon2 polygon;
  for (std::uint32_t v : cell.vertices) polygon.vertices.push_back(mesh.vertices[v]);
  return polygon;
}

// Which convex cell of the navmesh holds a point (cells of levels near
// `level_height` only).
class CellLocator {
 public:
  CellLocator(const CellMesh& mesh, double level_height, double tolerance = 0.3)
      : mesh_(mesh), grid_(bounds(mesh), bucket_size(mesh)) {
    for (std::uint32_t c = 0; c < mesh.cells.size(); ++c) {
      const ConvexCell& cell = mesh.cells[c];
      if (std::abs(mesh.level_heights[cell.level] - level_height) > tolerance) continue;
      grid_.insert(cell_polygon(mesh, cell).bounds(), c);
    }
  }
  // The cell index, or -1 outside every cell.
  std::int64_t locate(const Vec2& p) const {
    for (std::uint32_t c : grid_.at(p)) {
      const ConvexCell& cell = mesh_.cells[c];
      bool inside = true;
      const std::size_t n = cell.vertices.size();
      for (std::size_t i = 0; i < n && inside; ++i) {
        const Vec2& a = mesh_.vertices[cell.vertices[i]];
        const Vec2& b = mesh_.vertices[cell.vertices[(i + 1) % n]];
        inside = cross(b - a, p - a) >= 0;
      }
      if (inside) return c;
    }
    return -1;
  }

 private:
  // About one cell per bucket.
  static double bucket_size(const CellMesh& mesh) {
    const Aabb2 all = bounds(mesh);
    return std::max(0.5, std::sqrt(std::max(1.0, all.size().x() * all.size().y()) /
                                   std::max(1.0, static_cast<double>(mesh.cells.size()))));
  }
  static Aabb2 bounds(const CellMesh& mesh) {
    Aabb2 box;
    for (const Vec2& v : mesh.vertices) box.add(v);
    if (box.empty()) box.add(Vec2::Zero());
    return box;
  }
  const CellMesh& mesh_;
  BucketGrid grid_;
};

// ---------------------------------------------------------------------------
// Ground truth from the model: is the obstacle slab above a point occupied?
//
// The obstacle objects are closed solids. Along the vertical line through a
// point, every non-vertical face crossed enters (faces down) or leaves (faces
// up) a solid; counting them gives the number of solids containing the line
// at any height, so overlapping solids (wall junctions, stacked parts) are a
// union. The point is blocked iff the line is inside a solid at the slab's
// bottom or crosses a face within the slab. The outline of the solids is the
// projection of their vertical faces that reach into the slab.
class SlabOracle {
 public:
  SlabOracle(const mesh::TriangleMesh& mesh, const std::function<bool(const std::string&)>& is_obstacle, double lo,
             double hi, double max_query_distance)
      : lo_(lo), hi_(hi), reach_(max_query_distance), faces_grid_(Aabb2{}, 1), edges_grid_(Aabb2{}, 1) {
    Aabb2 all;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (!is_obstacle(mesh.objects[mesh.triangle_object[t]].name)) continue;
      Face f;
      double zmin = kInf, zmax = -kInf;
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = mesh.positions[mesh.triangles[t][static_cast<std::size_t>(k)]].cast<double>();
        f.p[static_cast<std::size_t>(k)] = p.head<2>();
        f.z[static_cast<std::size_t>(k)] = p.z();
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
        all.add(f.p[static_cast<std::size_t>(k)]);
      }
      const double twice_area = cross(f.p[1] - f.p[0], f.p[2] - f.p[0]);
      if (std::abs(twice_area) > 1e-9) {
        f.twice_area = twice_area;
        const Vec3 n = mesh.normal(t);
        f.up = n.z() > 0;
        faces_.push_back(f);
      } else if (zmax >= lo && zmin <= hi) {  // a vertical face: its projection is outline
        std::array<Vec2, 3>& q = f.p;
        std::size_t a = 0, b = 1;
        double best = -1;
        for (std::size_t i = 0; i < 3; ++i)
          for (std::size_t j = i + 1; j < 3; ++j)
            if ((q[i] - q[j]).squaredNorm() > best) {
              best = (q[i] - q[j]).squaredNorm();
              a = i;
              b = j;
            }
        if (best > 1e-12) outline_.push_back({q[a], q[b]});
      }
    }
    if (all.empty()) all.add(Vec2::Zero());
    all.min -= Vec2::Constant(1);
    all.max += Vec2::Constant(1);
    const double bucket = 4.0;
    faces_grid_ = BucketGrid(all, bucket);
    for (std::uint32_t i = 0; i < faces_.size(); ++i) {
      Aabb2 box;
      for (const Vec2& p : faces_[i].p) box.add(p);
      faces_grid_.insert(box, i);
    }
    edges_grid_ = BucketGrid(all, bucket);
    for (std::uint32_t i = 0; i < outline_.size(); ++i) {
      Aabb2 box;
      box.add(outline_[i].a);
      box.add(outline_[i].b);
      box.min -= Vec2::Constant(reach_);
      box.max += Vec2::Constant(reach_);
      edges_grid_.insert(box, i);
    }
  }

  bool blocked(const Vec2& p) const {
    int depth_at_lo = 0;
    for (std::uint32_t i : faces_grid_.at(p)) {
      const Face& f = faces_[i];
      if (!in_triangle(p, f.p[0], f.p[1], f.p[2])) continue;
      const double w0 = cross(f.p[2] - f.p[1], p - f.p[1]) / f.twice_area;
      const double w1 = cross(f.p[0] - f.p[2], p - f.p[2]) / f.twice_area;
      const double z = w0 * f.z[0] + w1 * f.z[1] + (1 - w0 - w1) * f.z[2];
      if (z >= lo_ && z <= hi_) return true;
      if (z < lo_) depth_at_lo += f.up ? -1 : 1;
    }
    return depth_at_lo != 0;  // the sign only depends on the winding convention
  }

  // Distance to the nearest outline segment, or infinity beyond the query reach.
  double outline_distance(const Vec2& p) const {
    double best = kInf;
    for (std::uint32_t i : edges_grid_.at(p)) best = std::min(best, distance_to_segment(p, outline_[i].a, outline_[i].b));
    return best <= reach_ ? best : kInf;
  }

  // Non-vertical faces whose solid part starts at or below the slab top: the
  // footprints of solids standing on the floor.
  template <class F>
  void for_each_footprint_face(F&& f) const {
    for (const Face& face : faces_)
      if (std::min({face.z[0], face.z[1], face.z[2]}) <= hi_) f(face.p);
  }

  std::size_t face_count() const { return faces_.size(); }
  std::size_t outline_count() const { return outline_.size(); }

 private:
  struct Face {
    std::array<Vec2, 3> p;
    std::array<double, 3> z{};
    double twice_area = 0;
    bool up = false;
  };
  double lo_, hi_, reach_;
  std::vector<Face> faces_;
  std::vector<Segment2> outline_;
  BucketGrid faces_grid_, edges_grid_;
};

bool starts_with(const std::string& s, std::string_view prefix) { return std::string_view(s).starts_with(prefix); }

struct Agreement {
  std::size_t sampled = 0, skipped = 0, compared = 0, agree = 0, false_free = 0, false_blocked = 0, expected_free = 0;
  std::vector<std::string> examples;  // the first disagreements, for the report

  double ratio() const { return compared ? static_cast<double>(agree) / static_cast<double>(compared) : 0.0; }
  void add(const Vec2& p, bool want_free, bool actual_free, const std::string& note) {
    ++compared;
    if (want_free) ++expected_free;
    if (want_free == actual_free) {
      ++agree;
      return;
    }
    (actual_free ? false_free : false_blocked) += 1;
    if (examples.size() < 25) {
      char line[256];
      std::snprintf(line, sizeof line, "  (%.3f, %.3f) expected %s, navmesh %s%s", p.x(), p.y(),
                    want_free ? "free" : "blocked", actual_free ? "free" : "blocked", note.c_str());
      examples.emplace_back(line);
    }
  }
  void report(const std::string& name) const {
    std::cout << name << ": " << sampled << " points, " << skipped << " skipped near edges, " << compared
              << " compared (" << expected_free << " expected free, " << compared - expected_free
              << " expected blocked), agreement " << 100.0 * ratio() << " %, false free " << false_free
              << ", false blocked " << false_blocked << "\n";
    for (const std::string& e : examples) std::cout << e << "\n";
    ::testing::Test::RecordProperty(name + "_agreement_percent", std::to_string(100.0 * ratio()));
    ::testing::Test::RecordProperty(name + "_false_free", static_cast<int>(false_free));
    ::testing::Test::RecordProperty(name + "_false_blocked", static_cast<int>(false_blocked));
  }
};

NavMesh bake_timed(const mesh::TriangleMesh& model, const std::string& name) {
  BakeContext context;
  const Stopwatch watch;
  NavMesh nav = bake(model, BakeParams{}, context);
  std::cout << name << ": baked in " << watch.seconds() << " s, " << nav.levels.size() << " levels, "
            << nav.cells.cells.size() << " cells, " << nav.cells.portals.size() << " portals\n";
  return nav;
}

// ---------------------------------------------------------------------------
// 1. The office building, point by point

TEST(PipelineGroundTruth, BuildingNavigableAreaMatchesGeometry) {
  const mesh::TriangleMesh model = mesh::load_model(THRONG_ASSET_BUILDING);
  const NavMesh nav = bake_timed(model, "building");
  ASSERT_FALSE(nav.cells.cells.empty());

  constexpr double edge_skip = 0.05;
  const SlabOracle oracle(
      model, [](const std::string& n) { return n != "floor" && !starts_with(n, "exit"); }, 0.3, 1.8, edge_skip);
  ASSERT_GT(oracle.face_count(), 0u);
  ASSERT_GT(oracle.outline_count(), 0u);
  // The oracle itself: the centre line of the outer south wall is blocked.
  EXPECT_TRUE(oracle.blocked({30.0, 0.0}));
  EXPECT_TRUE(oracle.blocked({0.0, 20.0}));

  const CellLocator locator(nav.cells, 0.0);
  Rng rng(20240611, 1);
  Agreement result;
  const Stopwatch watch;
  for (int i = 0; i < 100000; ++i) {
    const Vec2 p(rng.uniform(0.1, 59.9), rng.uniform(0.1, 39.9));
    ++result.sampled;
    if (oracle.outline_distance(p) < edge_skip) {
      ++result.skipped;
      continue;
    }
    const bool expected_free = !oracle.blocked(p);
    const std::int64_t cell = locator.locate(p);
    result.add(p, expected_free, cell >= 0, cell >= 0 ? " (cell " + std::to_string(cell) + ")" : "");
  }
  std::cout << "building: classified in " << watch.seconds() << " s\n";
  result.report("building");
  EXPECT_GE(result.ratio(), 0.999);
}

// ---------------------------------------------------------------------------
// 2. The city, point by point, with reachability from the streets

// A raster of the free space: 0 free, 1 blocked (footprints, conservatively),
// 2 free and seen, 3 reachable from the main street network.
class Raster {
 public:
  Raster(double x0, double y0, double size, double resolution)
      : x0_(x0), y0_(y0), res_(resolution), n_(static_cast<std::int64_t>(std::ceil(size / resolution))) {
    cells_.assign(static_cast<std::size_t>(n_ * n_), 0);
  }
  std::int64_t n() const { return n_; }
  std::uint8_t& at(std::int64_t i, std::int64_t j) { return cells_[static_cast<std::size_t>(j * n_ + i)]; }
  std::uint8_t get(std::int64_t i, std::int64_t j) const {
    if (i < 0 || j < 0 || i >= n_ || j >= n_) return 1;
    return cells_[static_cast<std::size_t>(j * n_ + i)];
  }
  std::pair<std::int64_t, std::int64_t> index(const Vec2& p) const {
    return {static_cast<std::int64_t>(std::floor((p.x() - x0_) / res_)),
            static_cast<std::int64_t>(std::floor((p.y() - y0_) / res_))};
  }

  // Blocks every cell the closed triangle touches (separating axes: the two
  // box axes and the three edge normals).
  void block_triangle(const std::array<Vec2, 3>& t) {
    Aabb2 box;
    for (const Vec2& p : t) box.add(p);
    const auto [i0, j0] = index(box.min);
    const auto [i1, j1] = index(box.max);
    for (std::int64_t j = std::max<std::int64_t>(0, j0); j <= std::min(n_ - 1, j1); ++j)
      for (std::int64_t i = std::max<std::int64_t>(0, i0); i <= std::min(n_ - 1, i1); ++i) {
        const Vec2 lo(x0_ + static_cast<double>(i) * res_, y0_ + static_cast<double>(j) * res_);
        const Vec2 hi = lo + Vec2::Constant(res_);
        bool separated = false;
        for (int e = 0; e < 3 && !separated; ++e) {
          const Vec2& a = t[static_cast<std::size_t>(e)];
          const Vec2& b = t[static_cast<std::size_t>((e + 1) % 3)];
          const Vec2& c = t[static_cast<std::size_t>((e + 2) % 3)];
          const Vec2 normal = perp(b - a);
          const double side_c = normal.dot(c - a);
          // The box lies entirely on the other side of edge ab than c?
          double box_max = -kInf, box_min = kInf;
          for (const Vec2& corner : {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}) {
            const double s = normal.dot(corner - a);
            box_max = std::max(box_max, s);
            box_min = std::min(box_min, s);
          }
          separated = side_c > 0 ? box_max < 0 : box_min > 0;
        }
        if (!separated) at(i, j) = 1;
      }
  }

  // Marks every free cell 4-connected to (i, j) with `mark`; returns the count.
  std::size_t flood(std::int64_t i, std::int64_t j, std::uint8_t from, std::uint8_t mark) {
    std::vector<std::int64_t> stack{j * n_ + i};
    at(i, j) = mark;
    std::size_t count = 0;
    while (!stack.empty()) {
      const std::int64_t c = stack.back();
      stack.pop_back();
      ++count;
      const std::int64_t ci = c % n_, cj = c / n_;
      const std::int64_t next[4][2] = {{ci - 1, cj}, {ci + 1, cj}, {ci, cj - 1}, {ci, cj + 1}};
      for (const auto& q : next)
        if (get(q[0], q[1]) == from) {
          at(q[0], q[1]) = mark;
          stack.push_back(q[1] * n_ + q[0]);
        }
    }
    return count;
  }

 private:
  double x0_, y0_, res_;
  std::int64_t n_;
  std::vector<std::uint8_t> cells_;
};

TEST(PipelineGroundTruth, CityNavigableAreaMatchesGeometryAndReachability) {
  const mesh::TriangleMesh model = mesh::load_model(std::string(THRONG_GENERATED_ASSETS) + "/city.glb");
  ASSERT_GT(model.objects_named("building_").size(), 2000u);
  const NavMesh nav = bake_timed(model, "city");
  ASSERT_FALSE(nav.cells.cells.empty());

  constexpr double edge_skip = 0.05, raster_skip = 0.3, resolution = 0.25;
  constexpr double reach = 0.4;  // outline distances matter up to a raster cell's diagonal (0.354 m)
  const Stopwatch setup;
  const SlabOracle oracle(
      model, [](const std::string& n) { return starts_with(n, "building_"); }, 0.3, 1.8, reach);

  // Free space raster and its largest 4-connected component.
  Raster raster(0, 0, 1300, resolution);
  oracle.for_each_footprint_face([&](const std::array<Vec2, 3>& t) { raster.block_triangle(t); });
  std::size_t largest = 0, components = 0;
  std::int64_t seed_i = -1, seed_j = -1;
  for (std::int64_t j = 0; j < raster.n(); ++j)
    for (std::int64_t i = 0; i < raster.n(); ++i)
      if (raster.get(i, j) == 0) {
        ++components;
        const std::size_t size = raster.flood(i, j, 0, 2);
        if (size > largest) {
          largest = size;
          seed_i = i;
          seed_j = j;
        }
      }
  ASSERT_GE(seed_i, 0);
  raster.flood(seed_i, seed_j, 2, 3);
  std::cout << "city: raster " << raster.n() << "² cells, " << components << " free components, largest "
            << static_cast<double>(largest) * resolution * resolution << " m², set up in " << setup.seconds()
            << " s\n";

  const CellLocator locator(nav.cells, 0.0);
  Rng rng(20240611, 2);
  Agreement result;
  std::size_t raster_inconsistent = 0, undecided = 0, unreachable_free = 0;
  const Stopwatch watch;
  for (int s = 0; s < 100000; ++s) {
    const Vec2 p(rng.uniform(10.0, 1290.0), rng.uniform(10.0, 1290.0));
    ++result.sampled;
    const double d = oracle.outline_distance(p);
    const bool free = !oracle.blocked(p);
    if (d < edge_skip || (free && d < raster_skip)) {
      ++result.skipped;
      continue;
    }
    const auto [i, j] = raster.index(p);
    // The conservative raster must agree with the exact test away from edges.
    if (d > resolution * std::sqrt(2.0) && (raster.get(i, j) == 1) == free) {
      ++raster_inconsistent;
      std::printf("  raster disagrees with the exact test at (%.4f, %.4f): exact %s, raster cell %d, outline %.4g m away\n",
                  p.x(), p.y(), free ? "free" : "blocked", raster.get(i, j), d);
    }
    bool expected_free = false;
    if (free) {
      std::uint8_t best = raster.get(i, j);
      if (best == 1)  // a cell clipped by a nearby footprint: look at its free neighbours
        for (std::int64_t dj = -1; dj <= 1; ++dj)
          for (std::int64_t di = -1; di <= 1; ++di) {
            const std::uint8_t v = raster.get(i + di, j + dj);
            if (v != 1 && (best == 1 || v > best)) best = v;
          }
      if (best == 1) {
        ++undecided;
        ++result.skipped;
        continue;
      }
      expected_free = best == 3;
      if (!expected_free) ++unreachable_free;
    }
    const std::int64_t cell = locator.locate(p);
    result.add(p, expected_free, cell >= 0,
               free && !expected_free ? " (free but unreachable: closed courtyard)" : "");
  }
  std::cout << "city: classified in " << watch.seconds() << " s; free but unreachable points " << unreachable_free
            << ", raster undecided " << undecided << ", raster/exact inconsistencies " << raster_inconsistent
            << "\n";
  result.report("city");
  EXPECT_EQ(raster_inconsistent, 0u);
  EXPECT_GE(result.ratio(), 0.999);
}

// ---------------------------------------------------------------------------
// 3. Portal widths are true clearances

struct PortalView {
  Vec2 a, b;
  double width = 0;
  Vec2 mid() const { return (a + b) / 2; }
};

std::vector<PortalView> portals_of(const NavMesh& nav) {
  std::vector<PortalView> out;
  for (const Portal& p : nav.cells.portals)
    out.push_back({nav.cells.vertices[p.a], nav.cells.vertices[p.b], p.width});
  return out;
}

std::string describe(const std::vector<PortalView>& portals) {
  std::ostringstream s;
  for (const PortalView& p : portals)
    s << "  (" << p.a.x() << ", " << p.a.y() << ") - (" << p.b.x() << ", " << p.b.y() << ") width " << p.width
      << "\n";
  return s.str();
}

// Prints and returns whether some portal satisfies `match`.
bool any_portal(const std::vector<PortalView>& portals, const std::string& name,
                const std::function<bool(const PortalView&)>& match) {
  for (const PortalView& p : portals)
    if (match(p)) {
      std::cout << name << ": matching portal" << describe({p});
      return true;
    }
  return false;
}

constexpr double kWidthTolerance = 0.01;
constexpr double kPositionTolerance = 1e-3;  // single-precision model vertices

TEST(PipelinePortals, DoorBetweenTwoRooms) {
  // Rooms [0, 8] x [0, 6] and [8.2, 16.2] x [0, 6]; the wall between them,
  // x in [8, 8.2], has a 0.9 m door at y in [2.55, 3.45].
  ModelMaker m;
  m.begin_object("floor");
  m.floor(-0.2, -0.2, 16.4, 6.2);
  m.wall(-0.2, -0.2, 16.4, 0);
  m.wall(-0.2, 6, 16.4, 6.2);
  m.wall(-0.2, 0, 0, 6);
  m.wall(16.2, 0, 16.4, 6);
  m.wall(8, 0, 8.2, 2.55);
  m.wall(8, 3.45, 8.2, 6);
  const NavMesh nav = bake_timed(m.mesh(), "door");
  const std::vector<PortalView> portals = portals_of(nav);
  const Vec2 door_centre(8.1, 3.0);
  const bool found = any_portal(portals, "door", [&](const PortalView& p) {
    return std::abs(p.width - 0.9) <= kWidthTolerance && (p.mid() - door_centre).norm() <= 0.1 + kPositionTolerance;
  });
  EXPECT_TRUE(found) << "no 0.9 m portal across the door; portals:\n" << describe(portals);
}

TEST(PipelinePortals, GapBetweenTwoPillars) {
  // A 12 x 8 m room with two 0.5 m pillars 1.6 m high, 1.5 m apart face to
  // face: facing sides at x = 5.25 and x = 6.75, y in [3.75, 4.25].
  ModelMaker m;
  m.begin_object("floor");
  m.floor(-0.2, -0.2, 12.2, 8.2);
  m.wall(-0.2, -0.2, 12.2, 0);
  m.wall(-0.2, 8, 12.2, 8.2);
  m.wall(-0.2, 0, 0, 8);
  m.wall(12, 0, 12.2, 8);
  m.begin_object("pillar_west");
  m.box(4.75, 3.75, 5.25, 4.25, 0, 1.6);
  m.begin_object("pillar_east");
  m.box(6.75, 3.75, 7.25, 4.25, 0, 1.6);
  const NavMesh nav = bake_timed(m.mesh(), "pillars");
  const std::vector<PortalView> portals = portals_of(nav);
  auto on_face = [](const Vec2& q, double x) {
    return std::abs(q.x() - x) <= kPositionTolerance && q.y() >= 3.75 - kPositionTolerance &&
           q.y() <= 4.25 + kPositionTolerance;
  };
  const bool found = any_portal(portals, "pillars", [&](const PortalView& p) {
    return std::abs(p.width - 1.5) <= kWidthTolerance &&
           ((on_face(p.a, 5.25) && on_face(p.b, 6.75)) || (on_face(p.b, 5.25) && on_face(p.a, 6.75)));
  });
  EXPECT_TRUE(found) << "no 1.5 m portal between the pillars; portals:\n" << describe(portals);
}

TEST(PipelinePortals, InnerCornerOfAnLShapedCorridor) {
  // Corridor: x in [0, 12], y in [0, 2] then x in [10, 12], y in [0, 12].
  // Outer walls outside y = 0 and x = 12; inner walls outside y = 2 (x <= 10)
  // and x = 10 (y >= 2); both ends closed. Inner corner (10, 2): 2.0 m from
  // the outer face y = 0 and from the outer face x = 12.
  ModelMaker m;
  m.begin_object("floor");
  m.floor(-0.2, -0.2, 12.2, 2.2);
  m.floor(9.8, 2.2, 12.2, 12.2);
  m.wall(-0.2, -0.2, 12.2, 0);   // outer, south
  m.wall(12, 0, 12.2, 12.2);     // outer, east
  m.wall(0, 2, 10, 2.2);         // inner, along the horizontal leg
  m.wall(9.8, 2.2, 10, 12);      // inner, along the vertical leg
  m.wall(-0.2, 0, 0, 2.2);       // west end
  m.wall(9.8, 12, 12, 12.2);     // north end
  const NavMesh nav = bake_timed(m.mesh(), "L corridor");
  const std::vector<PortalView> portals = portals_of(nav);
  const Vec2 corner(10, 2);
  auto on_outer_wall = [](const Vec2& q) {
    return (std::abs(q.y()) <= kPositionTolerance && q.x() >= -kPositionTolerance && q.x() <= 12 + kPositionTolerance) ||
           (std::abs(q.x() - 12) <= kPositionTolerance && q.y() >= -kPositionTolerance && q.y() <= 12 + kPositionTolerance);
  };
  const bool found = any_portal(portals, "L corridor", [&](const PortalView& p) {
    const bool from_corner = ((p.a - corner).norm() <= kPositionTolerance && on_outer_wall(p.b)) ||
                             ((p.b - corner).norm() <= kPositionTolerance && on_outer_wall(p.a));
    return from_corner && std::abs(p.width - 2.0) <= kWidthTolerance;
  });
  EXPECT_TRUE(found) << "no 2.0 m portal from the inner corner to an outer wall; portals:\n" << describe(portals);
}

TEST(PipelinePortals, StraightCorridorIsNeverNarrowerThanItsWidth) {
  // Corridor x in [0, 20], y in [0, 2], closed at both ends.
  ModelMaker m;
  m.begin_object("floor");
  m.floor(-0.2, -0.2, 20.2, 2.2);
  m.wall(-0.2, -0.2, 20.2, 0);
  m.wall(-0.2, 2, 20.2, 2.2);
  m.wall(-0.2, 0, 0, 2);
  m.wall(20, 0, 20.2, 2);
  const NavMesh nav = bake_timed(m.mesh(), "straight corridor");
  ASSERT_FALSE(nav.cells.cells.empty());
  const std::vector<PortalView> portals = portals_of(nav);
  double narrowest = kInf;
  std::size_t crossing = 0;
  for (const PortalView& p : portals) {
    const double ylo = std::min(p.a.y(), p.b.y()), yhi = std::max(p.a.y(), p.b.y());
    if (std::abs(ylo) > kPositionTolerance || std::abs(yhi - 2) > kPositionTolerance) continue;
    ++crossing;
    narrowest = std::min(narrowest, p.width);
    EXPECT_GE(p.width, 2.0 - kWidthTolerance) << describe({p});
  }
  if (crossing > 0) {
    EXPECT_NEAR(narrowest, 2.0, kWidthTolerance) << describe(portals);
  }
  std::cout << "straight corridor: " << nav.cells.cells.size() << " cells, " << portals.size() << " portals, "
            << crossing << " crossing\n";
  if (nav.cells.cells.size() == 1) {
    const Aabb2 box = cell_polygon(nav.cells, nav.cells.cells[0]).bounds();
    EXPECT_NEAR(box.min.x(), 0, kPositionTolerance);
    EXPECT_NEAR(box.min.y(), 0, kPositionTolerance);
    EXPECT_NEAR(box.max.x(), 20, kPositionTolerance);
    EXPECT_NEAR(box.max.y(), 2, kPositionTolerance);
    EXPECT_NEAR(nav.cells.cells[0].area, 40, 0.01);
  }
  // Whatever the cells, together they cover the corridor.
  double area = 0;
  for (const ConvexCell& c : nav.cells.cells) area += c.area;
  EXPECT_NEAR(area, 40, 0.01);
}

// ---------------------------------------------------------------------------
// 4. Structure of the full pipeline's output on real models

void check_structure(const NavMesh& nav, const std::string& name) {
  const CellMesh& cm = nav.cells;
  ASSERT_FALSE(cm.cells.empty()) << name;

  // Convex cells whose areas add up to the navigable area.
  double cell_area = 0, polygon_area = 0, level_area = 0;
  std::size_t non_convex = 0, clockwise = 0, degenerate = 0;
  for (const ConvexCell& cell : cm.cells) {
    const Polygon2 polygon = cell_polygon(cm, cell);
    if (!is_convex(polygon)) ++non_convex;
    const double signed_area = polygon.signed_area();
    if (signed_area < -1e-9) ++clockwise;
    if (std::abs(signed_area) < 1e-9) ++degenerate;  // reported, not a failure
    cell_area += cell.area;
    polygon_area += polygon.area();
  }
  for (const LevelStages& level : nav.levels) level_area += level.navigable_area_m2;
  EXPECT_EQ(non_convex, 0u) << name;
  EXPECT_EQ(clockwise, 0u) << name << ": cells must be counter-clockwise";
  EXPECT_NEAR(cell_area, level_area, 1e-6 * level_area) << name << ": ConvexCell::area";
  EXPECT_NEAR(polygon_area, level_area, 1e-6 * level_area) << name << ": polygon areas";

  // Portals: both cells reference them, on one level.
  std::size_t unreferenced = 0, cross_level = 0;
  for (std::size_t p = 0; p < cm.portals.size(); ++p) {
    const Portal& portal = cm.portals[p];
    for (std::uint32_t c : portal.cells) {
      const auto& ep = cm.cells[c].edge_portal;
      if (std::find(ep.begin(), ep.end(), static_cast<std::int32_t>(p)) == ep.end()) ++unreferenced;
    }
    if (cm.cells[portal.cells[0]].level != cm.cells[portal.cells[1]].level) ++cross_level;
  }
  EXPECT_EQ(unreferenced, 0u) << name;
  EXPECT_EQ(cross_level, 0u) << name;

  // One root whose subtree holds every cell.
  const AbstractionTree& tree = nav.tree;
  ASSERT_EQ(tree.leaf_count, cm.cells.size()) << name;
  ASSERT_LT(tree.root, tree.nodes.size()) << name;
  std::size_t roots = 0;
  for (const AbstractNode& node : tree.nodes) roots += node.parent == AbstractNode::kNone ? 1 : 0;
  EXPECT_EQ(roots, 1u) << name;
  EXPECT_EQ(tree.nodes[tree.root].parent, AbstractNode::kNone) << name;
  std::vector<std::uint8_t> seen(tree.nodes.size(), 0);
  std::vector<std::uint32_t> stack{tree.root};
  std::size_t leaves = 0, revisits = 0;
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    if (seen[n]++) {
      ++revisits;
      continue;
    }
    if (n < tree.leaf_count) ++leaves;
    for (std::uint32_t c : tree.nodes[n].children) stack.push_back(c);
  }
  EXPECT_EQ(revisits, 0u) << name;
  EXPECT_EQ(leaves, cm.cells.size()) << name << ": cells not reached from the root";
  std::cout << name << ": " << cm.cells.size() << " cells (" << degenerate << " of area < 1e-9 m²), area "
            << polygon_area << " m² (levels " << level_area
            << " m²), " << cm.portals.size() << " portals, tree depth " << tree.depth << "\n";
}

TEST(PipelineStructure, Building) {
  check_structure(bake_timed(mesh::load_model(THRONG_ASSET_BUILDING), "building"), "building");
}

TEST(PipelineStructure, Stadium) {
  check_structure(bake_timed(mesh::load_model(std::string(THRONG_GENERATED_ASSETS) + "/stadium.glb"), "stadium"),
                  "stadium");
}

TEST(PipelineStructure, NavTestObj) {
  check_structure(bake_timed(mesh::load_model(std::string(THRONG_EXTERNAL_ASSETS) + "/nav_test.obj"), "nav_test"),
                  "nav_test");
}

TEST(PipelineStructure, DungeonObj) {
  check_structure(bake_timed(mesh::load_model(std::string(THRONG_EXTERNAL_ASSETS) + "/dungeon.obj"), "dungeon"),
                  "dungeon");
}

}  // namespace
}  // namespace throng::navmesh
