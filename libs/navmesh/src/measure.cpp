#include "throng/navmesh/measure.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace throng::navmesh {

namespace {

// Walls bucketed on a uniform grid so a point only looks at nearby walls.
class WallGrid {
 public:
  WallGrid(std::vector<Segment2> walls, double bucket) : walls_(std::move(walls)), bucket_(bucket) {
    for (std::uint32_t i = 0; i < walls_.size(); ++i) {
      const Segment2& s = walls_[i];
      // (std::minmax of two temporaries would return dangling references.)
      const long x0 = std::min(key(s.a.x()), key(s.b.x())), x1 = std::max(key(s.a.x()), key(s.b.x()));
      const long y0 = std::min(key(s.a.y()), key(s.b.y())), y1 = std::max(key(s.a.y()), key(s.b.y()));
      for (long x = x0; x <= x1; ++x)
        for (long y = y0; y <= y1; ++y) buckets_[pack(x, y)].push_back(i);
    }
  }
  // True when no wall is closer than r (r <= bucket size).
  bool clear(const Vec2& p, double r) const {
    const long cx = key(p.x()), cy = key(p.y());
    for (long x = cx - 1; x <= cx + 1; ++x)
      for (long y = cy - 1; y <= cy + 1; ++y) {
        const auto it = buckets_.find(pack(x, y));
        if (it == buckets_.end()) continue;
        for (std::uint32_t i : it->second)
          if (walls_[i].distance(p) < r) return false;
      }
    return true;
  }

 private:
  long key(double v) const { return static_cast<long>(std::floor(v / bucket_)); }
  static std::uint64_t pack(long x, long y) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y);
  }
  std::vector<Segment2> walls_;
  double bucket_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets_;
};

bool inside_convex(const CellMesh& m, const ConvexCell& c, const Vec2& p) {
  for (std::size_t i = 0, n = c.vertices.size(); i < n; ++i)
    if (cross(m.vertices[c.vertices[(i + 1) % n]] - m.vertices[c.vertices[i]], p - m.vertices[c.vertices[i]]) < 0)
      return false;
  return true;
}

}  // namespace

std::vector<Segment2> wall_segments(const CellMesh& m) {
  std::vector<Segment2> walls;
  for (const ConvexCell& c : m.cells)
    for (std::size_t i = 0, n = c.vertices.size(); i < n; ++i)
      if (c.edge_portal[i] == CellMesh::kNoPortal)
        walls.push_back({m.vertices[c.vertices[i]], m.vertices[c.vertices[(i + 1) % n]]});
  return walls;
}

double eroded_area(const CellMesh& m, double radius, double spacing) {
  double total = 0;
  for (std::uint32_t level = 0; level < m.level_heights.size(); ++level) {
    CellMesh one;
    one.vertices = m.vertices;
    for (const ConvexCell& c : m.cells)
      if (c.level == level) one.cells.push_back(c);
    const WallGrid grid(wall_segments(one), std::max(radius, 1.0));
    std::size_t samples = 0;
    for (const ConvexCell& c : one.cells) {
      Aabb2 box;
      for (auto v : c.vertices) box.add(m.vertices[v]);
      // Samples on a global lattice, so that shared cell edges count once.
      const long x0 = static_cast<long>(std::ceil(box.min.x() / spacing - 0.5));
      const long x1 = static_cast<long>(std::floor(box.max.x() / spacing - 0.5));
      const long y0 = static_cast<long>(std::ceil(box.min.y() / spacing - 0.5));
      const long y1 = static_cast<long>(std::floor(box.max.y() / spacing - 0.5));
      for (long y = y0; y <= y1; ++y)
        for (long x = x0; x <= x1; ++x) {
          const Vec2 p((static_cast<double>(x) + 0.5) * spacing, (static_cast<double>(y) + 0.5) * spacing);
          if (inside_convex(m, c, p) && grid.clear(p, radius)) ++samples;
        }
    }
    total += static_cast<double>(samples) * spacing * spacing;
  }
  return total;
}

}  // namespace throng::navmesh
