#pragma once
// Point location in a baked navmesh (issue: path planning, item 4): which
// convex cell holds a point, and 2D ray casts through the cells, used for
// visibility between agents and walls. Immutable after construction: any
// number of threads may share one CellLocator.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/navmesh.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace throng::planning {

inline constexpr std::uint32_t no_cell = 0xffffffffu;

struct RayCast {
  bool clear = false;              // q was reached without crossing a wall
  std::uint32_t end_cell = no_cell;  // the cell holding q when clear, else the cell where the wall was hit
  Vec2 hit = Vec2::Zero();         // where the ray met the wall (when not clear)
  std::uint32_t cells_visited = 0;
};

class CellLocator {
 public:
  // Keeps a reference: the navmesh must outlive the locator.
  explicit CellLocator(const navmesh::NavMesh& navmesh);

  // The cell holding p on the level whose floor height is nearest to p.z()
  // (among levels with a cell under p), or no_cell. Points on a shared edge
  // go to the lower-numbered cell.
  std::uint32_t locate(const Vec3& p) const;
  // The cell of `level` holding p, or no_cell.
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
  struct LevelGrid {
    Aabb2 bounds;
    double bucket = 1;
    std::uint32_t nx = 0, ny = 0;
    std::vector<std::uint32_t> first;  // CSR offsets per bucket
    std::vector<std::uint32_t> cells;
  };
  const navmesh::NavMesh& navmesh_;
  std::vector<LevelGrid> levels_;
  std::vector<std::vector<std::uint32_t>> portal_cells_;  // unused placeholder for implementers
};

}  // namespace throng::planning
