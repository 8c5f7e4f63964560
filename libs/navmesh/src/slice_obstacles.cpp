// Slice, sub-stage obstacles (L&D 2004 §3.1): every triangle that is not
// floor of a level is clipped to the level's slab [floor + step, floor +
// head] and projected to XY; with the floor borders (slice_borders.cpp) the
// outlines become each level's obstacle segments.

#include "slice_stages.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

namespace throng::navmesh::slicing {
namespace {

constexpr double kMinSegmentLength = 1e-6;   // [m] shorter projected edges carry no outline
constexpr double kVerticalTolerance = 1e-6;  // [m] a triangle this thin in XY is a vertical face
// Parts of a face's segment (as fractions of it) nearer than this overlap:
// the two triangles of a face meet at the same fraction up to rounding.
constexpr double kIntervalGap = 1e-12;

// The part of a triangle between two horizontal planes, as a convex polygon.
struct SlabPolygon {
  std::array<Vec3, 8> vertices;
  std::size_t size = 0;
  void push(const Vec3& v) { vertices[size++] = v; }
};

bool lexicographic_less(const Vec3& a, const Vec3& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

// A vertex of a triangle with its height above the level's floor there.
struct Lifted {
  Vec3 p;
  double above;  // [m] height over the floor under p
};

// Where edge a-b is `level` metres above the floor (the height over the
// floor is linear along the edge). Computed from the endpoints in a fixed
// order, so the two triangles sharing an edge get the same point and the
// projected outline stays closed.
Vec3 crossing(Lifted a, Lifted b, double level) {
  if (lexicographic_less(b.p, a.p)) std::swap(a, b);
  const double t = (level - a.above) / (b.above - a.above);
  return a.p + t * (b.p - a.p);
}

// Walks the triangle's edges: every vertex inside the slab [lo, hi] above the
// floor and every crossing of its bounds, in order along the edge, is a
// vertex of the clipped polygon (the triangle and the slab are both convex).
SlabPolygon clip_to_slab(const std::array<Lifted, 3>& triangle, double lo, double hi) {
  SlabPolygon polygon;
  for (std::size_t e = 0; e < 3; ++e) {
    const Lifted& a = triangle[e];
    const Lifted& b = triangle[(e + 1) % 3];
    if (a.above >= lo && a.above <= hi) polygon.push(a.p);
    const bool crosses_lo = (a.above < lo && b.above > lo) || (a.above > lo && b.above < lo);
    const bool crosses_hi = (a.above < hi && b.above > hi) || (a.above > hi && b.above < hi);
    const bool upward = b.above > a.above;
    if (crosses_lo && (upward || !crosses_hi)) polygon.push(crossing(a, b, lo));
    if (crosses_hi) polygon.push(crossing(a, b, hi));
    if (crosses_lo && !upward && crosses_hi) polygon.push(crossing(a, b, lo));
  }
  return polygon;
}

// A vertical face projects to part of the segment p-q (two of the
// triangle's projected vertices): [s0, s1] along it. Faces split into
// triangles share p-q, so their parts merge back into one exact segment.
struct FaceInterval {
  std::uint32_t level;
  Vec2 p, q;
  double s0, s1;
};

struct LevelSegment {
  std::uint32_t level;
  Segment2 segment;
};

struct ObstacleParts {
  std::vector<LevelSegment> segments;
  std::vector<FaceInterval> intervals;
};

// The projected extreme pair of a triangle that is a segment in XY, or
// nothing when the triangle has area in XY.
std::optional<std::pair<Vec2, Vec2>> vertical_face(const std::array<Vec3, 3>& triangle) {
  std::size_t best = 0;
  double best_length = -1;
  for (std::size_t e = 0; e < 3; ++e) {
    const double length = (triangle[(e + 1) % 3] - triangle[e]).head<2>().squaredNorm();
    if (length > best_length) best_length = length, best = e;
  }
  const Vec2 p = triangle[best].head<2>(), q = triangle[(best + 1) % 3].head<2>();
  const Vec2 r = triangle[(best + 2) % 3].head<2>();
  const double length = std::sqrt(best_length);
  if (length > 0 && std::abs(cross(q - p, r - p)) / length > kVerticalTolerance) return std::nullopt;
  return std::make_pair(p, q);
}

void emit_projection(std::uint32_t level, const std::array<Vec3, 3>& triangle, const SlabPolygon& polygon,
                     ObstacleParts& out) {
  if (polygon.size < 2) return;
  if (const auto face = vertical_face(triangle)) {
    auto [p, q] = *face;
    const Vec2 pq = q - p;
    const double length2 = pq.squaredNorm();
    if (length2 <= kMinSegmentLength * kMinSegmentLength) return;
    double s0 = 1, s1 = 0;
    for (std::size_t k = 0; k < polygon.size; ++k) {
      const double s = std::clamp((polygon.vertices[k].head<2>() - p).dot(pq) / length2, 0.0, 1.0);
      s0 = std::min(s0, s);
      s1 = std::max(s1, s);
    }
    const bool swap = std::tie(q.x(), q.y()) < std::tie(p.x(), p.y());
    if (swap)
      out.intervals.push_back({level, q, p, 1 - s1, 1 - s0});
    else
      out.intervals.push_back({level, p, q, s0, s1});
    return;
  }
  for (std::size_t k = 0; k < polygon.size; ++k) {
    const Segment2 edge{polygon.vertices[k].head<2>(), polygon.vertices[(k + 1) % polygon.size].head<2>()};
    if (edge.length() > kMinSegmentLength) out.segments.push_back({level, edge});
  }
}

// What the obstacle pass reads: the grid, the samples and their levels, all
// in local coordinates except the triangles' vertices, which are world.
struct ObstacleInput {
  const mesh::TriangleMesh& mesh;
  const Grid& grid;
  const ColumnFloors& floors;
  const Levels& levels;
  const std::vector<FloorPlane>& planes;
  Vec3 origin;
  double step, head;
};

// The levels with floor among the cells under a box, with their lowest floor there.
struct LevelRange {
  std::uint32_t level;
  double lo;
};

void floor_ranges_under(const ObstacleInput& in, const Aabb2& box, std::vector<LevelRange>& out) {
  out.clear();
  const Grid& grid = in.grid;
  const std::size_t i0 = grid.x_index(box.min.x()), i1 = grid.x_index(box.max.x());
  const std::size_t j0 = grid.y_index(box.min.y()), j1 = grid.y_index(box.max.y());
  for (std::size_t j = j0; j <= j1; ++j)
    for (std::size_t i = i0; i <= i1; ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = in.floors.begin(c); s < in.floors.end(c); ++s) {
        const std::uint32_t k = in.levels.of_sample(s);
        if (k == kNoLevel) continue;
        const double h = in.floors.height[s];
        auto found = std::find_if(out.begin(), out.end(), [k](const LevelRange& r) { return r.level == k; });
        if (found == out.end())
          out.push_back({k, h});
        else
          found->lo = std::min(found->lo, h);
      }
    }
}

// The floor of `level` at a point, in local height: among the samples of the
// cell under it and its eight neighbours (a vertex on a wall's foot or on the
// floor's edge lies on a cell boundary), the highest at most a step above the
// point, which is the floor it stands on or rises from; else the lowest.
// Taking the highest makes a stair's riser a step over the tread above it,
// not a wall over the floor under the stair. None when the level has no
// floor there.
std::optional<double> level_floor_at(const ObstacleInput& in, std::uint32_t level, const Vec3& world) {
  const Grid& grid = in.grid;
  const double z = world.z() - in.origin.z();
  std::optional<double> below, above;
  const std::size_t ci = grid.x_index(world.x()), cj = grid.y_index(world.y());
  for (std::size_t j = cj > 0 ? cj - 1 : 0; j <= std::min(cj + 1, grid.ny - 1); ++j)
    for (std::size_t i = ci > 0 ? ci - 1 : 0; i <= std::min(ci + 1, grid.nx - 1); ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = in.floors.begin(c); s < in.floors.end(c); ++s) {
        if (in.levels.of_sample(s) != level) continue;
        const double h = in.floors.height[s];
        if (h <= z + in.step + kHeightTolerance)
          below = std::max(below.value_or(h), h);
        else
          above = std::min(above.value_or(h), h);
      }
    }
  return below ? below : above;
}

// L&D 2004 §3.1: what stands in [floor + step, floor + head] above a level
// is an obstacle, seen from above. The slab follows the floor under each
// vertex (linear in between), so a riser of a staircase, a step high over
// its own tread, is no obstacle however the stair turns, and a wall beside a
// ramp is cut at the heights people pass it at. Where a vertex has no floor
// of the level near it, the lowest floor under the triangle stands in.
void slice_triangle(const ObstacleInput& in, std::size_t t, double z_min_all, double z_max_all,
                    std::vector<LevelRange>& ranges, ObstacleParts& out) {
  std::array<Vec3, 3> triangle;
  for (std::size_t k = 0; k < 3; ++k) triangle[k] = in.mesh.positions[in.mesh.triangles[t][k]].cast<double>();
  const auto [z_lo, z_hi] = std::minmax({triangle[0].z(), triangle[1].z(), triangle[2].z()});
  if (z_hi < z_min_all || z_lo > z_max_all) return;
  Aabb2 box;
  for (const Vec3& v : triangle) box.add(Vec2(v.head<2>()));
  // Half a cell around the triangle: the first floor cell beside a wall is
  // within half a cell of it, whichever side of a cell centre the wall is.
  box.min.array() -= in.grid.cell / 2;
  box.max.array() += in.grid.cell / 2;
  floor_ranges_under(in, box, ranges);
  for (const LevelRange& range : ranges) {
    std::array<Lifted, 3> lifted;
    bool on_floor = in.planes[t].walkable;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::optional<double> floor = level_floor_at(in, range.level, triangle[k]);
      lifted[k] = {triangle[k], triangle[k].z() - in.origin.z() - floor.value_or(range.lo)};
      on_floor = on_floor && floor && std::abs(lifted[k].above) <= in.step + kHeightTolerance;
    }
    if (on_floor) continue;  // floor of this level: walked on, not around
    const auto [lo, hi] = std::minmax({lifted[0].above, lifted[1].above, lifted[2].above});
    if (hi < in.step || lo > in.head) continue;
    emit_projection(range.level, triangle, clip_to_slab(lifted, in.step, in.head), out);
  }
}

ObstacleParts slice_triangles(const ObstacleInput& in) {
  // Fixed chunks, each writing its own slot: the output order does not depend on the threads.
  constexpr std::size_t kChunk = 64;
  const std::size_t triangles = in.mesh.triangle_count();
  const std::size_t chunks = (triangles + kChunk - 1) / kChunk;
  double z_min_all = std::numeric_limits<double>::infinity(), z_max_all = -z_min_all;
  for (const FloorLevel& level : in.levels.levels) {
    z_min_all = std::min(z_min_all, level.min_height + in.step);
    z_max_all = std::max(z_max_all, level.max_height + in.head);
  }
  std::vector<ObstacleParts> parts(chunks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<LevelRange> ranges;
    for (std::size_t chunk = range.begin(); chunk != range.end(); ++chunk)
      for (std::size_t t = chunk * kChunk; t < std::min(triangles, (chunk + 1) * kChunk); ++t)
        slice_triangle(in, t, z_min_all, z_max_all, ranges, parts[chunk]);
  });
  ObstacleParts all;
  for (ObstacleParts& part : parts) {
    all.segments.insert(all.segments.end(), part.segments.begin(), part.segments.end());
    all.intervals.insert(all.intervals.end(), part.intervals.begin(), part.intervals.end());
  }
  return all;
}

Vec2 along(const FaceInterval& f, double s) {
  if (s <= 0) return f.p;
  if (s >= 1) return f.q;
  return f.p + s * (f.q - f.p);
}

// Overlapping parts of one vertical face (its two triangles) become one segment.
void merge_face_intervals(std::vector<FaceInterval>& intervals, std::vector<FloorLevel>& levels) {
  const auto key = [](const FaceInterval& f) { return std::make_tuple(f.level, f.p.x(), f.p.y(), f.q.x(), f.q.y()); };
  std::sort(intervals.begin(), intervals.end(), [&](const FaceInterval& a, const FaceInterval& b) {
    return std::tuple_cat(key(a), std::make_tuple(a.s0, a.s1)) < std::tuple_cat(key(b), std::make_tuple(b.s0, b.s1));
  });
  for (std::size_t a = 0; a < intervals.size();) {
    FaceInterval merged = intervals[a];
    std::size_t b = a + 1;
    for (; b < intervals.size() && key(intervals[b]) == key(merged); ++b) {
      if (intervals[b].s0 > merged.s1 + kIntervalGap) {
        levels[merged.level].obstacles.push_back({along(merged, merged.s0), along(merged, merged.s1)});
        merged = intervals[b];
      } else {
        merged.s1 = std::max(merged.s1, intervals[b].s1);
      }
    }
    levels[merged.level].obstacles.push_back({along(merged, merged.s0), along(merged, merged.s1)});
    a = b;
  }
}

// Same segment in either direction once, in a fixed order.
void normalise_segments(std::vector<Segment2>& segments) {
  const auto key = [](const Segment2& s) { return std::make_tuple(s.a.x(), s.a.y(), s.b.x(), s.b.y()); };
  for (Segment2& s : segments)
    if (std::tie(s.b.x(), s.b.y()) < std::tie(s.a.x(), s.a.y())) std::swap(s.a, s.b);
  std::erase_if(segments, [](const Segment2& s) { return s.length() <= kMinSegmentLength; });
  std::sort(segments.begin(), segments.end(), [&](const Segment2& a, const Segment2& b) { return key(a) < key(b); });
  segments.erase(std::unique(segments.begin(), segments.end(),
                             [&](const Segment2& a, const Segment2& b) { return key(a) == key(b); }),
                 segments.end());
}

void add_obstacles(const ObstacleInput& in, std::vector<FloorLevel>& levels) {
  ObstacleParts parts = slice_triangles(in);
  for (const LevelSegment& s : parts.segments) levels[s.level].obstacles.push_back(s.segment);
  merge_face_intervals(parts.intervals, levels);
}

}  // namespace

void extract_obstacles(const mesh::TriangleMesh& mesh, const Grid& grid, const FloorSamples& samples,
                       Levels& levels, const Vec3& origin, const BakeParams& params, BakeContext& context) {
  StageTimer timer(context, "slice.obstacles");
  add_obstacles({mesh, grid, samples.floors, levels, samples.planes, origin, params.step_height, params.head_height},
                levels.levels);
  add_borders(grid, samples.floors, levels, params.step_height);
  std::size_t segments = 0;
  for (FloorLevel& level : levels.levels) {
    normalise_segments(level.obstacles);
    segments += level.obstacles.size();
  }
  context.set_count("obstacle_segments", static_cast<double>(segments));
  log_counts(context, "slice.obstacles", {"obstacle_segments"});
}

}  // namespace throng::navmesh::slicing
