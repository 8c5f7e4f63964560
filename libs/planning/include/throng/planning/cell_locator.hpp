#pragma once
// Point location in a baked navmesh: which
// convex cell holds a point, and 2D ray casts through the cells, used for
// visibility between agents and walls. Immutable after construction: any
// number of threads may share one CellLocator.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/navmesh.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace throng::planning {

inline constexpr std::uint32_t kNoCell = 0xffffffffu;

struct RayCast {
  bool clear = false;                // q was reached without crossing a wall
  std::uint32_t end_cell = kNoCell;  // the cell holding q when clear, else the cell where the wall was hit
  Vec2 hit = Vec2::Zero();           // where the ray met the wall (when not clear)
  std::uint32_t cells_visited = 0;
};

class CellLocator {
 public:
  // Keeps a reference: the navmesh must outlive the locator.
  explicit CellLocator(const navmesh::NavMesh& navmesh);

  // The cell holding p on the level whose floor height is nearest to p.z()
  // (among levels with a cell under p), or kNoCell. Points on a shared edge
  // go to the lower-numbered cell.
  std::uint32_t locate(const Vec3& p) const;
  // The cell of `level` holding p, or kNoCell.
  std::uint32_t locate(const Vec2& p, std::uint32_t level) const;
  // Walks from `hint` towards p across portals (cheap when p moved a little
  // since the hint was valid); falls back to the grid when the walk leaves
  // the level or hits a wall.
  std::uint32_t locate_from(const Vec2& p, std::uint32_t hint) const;

  // Walks the segment p -> q from p's cell `start` through portals. Clear
  // when q is reached without crossing a wall edge.
  RayCast cast_ray(std::uint32_t start, const Vec2& p, const Vec2& q) const;

  bool contains(std::uint32_t cell, const Vec2& p) const;  // p inside or on the boundary
  const navmesh::NavMesh& navmesh() const { return navmesh_; }

 private:
  // One uniform bucket grid per level: bucket (ix, iy) lists, in increasing
  // order, the cells whose bounds overlap it, so the first match is the
  // lowest-numbered cell.
  struct LevelGrid {
    Aabb2 bounds;
    double bucket = 1;  // [m] side of a square bucket
    std::uint32_t nx = 0, ny = 0;
    std::vector<std::uint32_t> first;  // CSR offsets per bucket (nx * ny + 1)
    std::vector<std::uint32_t> cells;
  };
  // Where a point is relative to a cell, with the edge tolerance.
  enum class Side { outside, boundary, inside };
  // Which way cast_ray's symbolic perturbation shifts the ray (by an
  // infinitesimal amount, so vertices on the ray get a side).
  enum class Shift { left, right };
  struct RayWalk {
    RayCast cast;
    bool missed_start = false;    // the shifted ray does not meet the start cell
    bool touched_vertex = false;  // the wall was met at a vertex on the ray
  };

  static LevelGrid build_grid(const std::vector<Aabb2>& cell_bounds, const std::vector<std::uint32_t>& cells);
  Side classify(std::uint32_t cell, const Vec2& p) const;
  std::uint32_t grid_locate(const LevelGrid& grid, const Vec2& p) const;
  std::uint32_t neighbour(std::uint32_t cell, std::size_t edge) const;
  std::optional<std::uint32_t> walk_towards(const Vec2& p, std::uint32_t hint) const;
  RayWalk walk_ray(std::uint32_t start, const Vec2& p, const Vec2& q, Shift shift) const;

  const navmesh::NavMesh& navmesh_;
  std::vector<LevelGrid> levels_;
  std::vector<Aabb2> cell_bounds_;  // quick rejection before the edge tests
  std::vector<Vec2> centroids_;     // vertex means: strictly inside, where locate_from's walk starts
};

}  // namespace throng::planning
