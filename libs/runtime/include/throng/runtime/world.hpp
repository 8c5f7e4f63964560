#pragma once
// The static side of a run: the navmesh with its cell locator and the
// boundaries of its cells, the walls, and every goal as an area with a
// target point on the navigable area. Open worlds have no navmesh: their
// walls are the only obstacles. Read-only while the crowd runs.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/cell_boundaries.hpp"
#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/cell_locator.hpp"
#include "throng/runtime/goal_kind.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace throng::runtime {

struct GoalSite {
  std::string name;
  GoalKind kind = GoalKind::exit;
  Polygon2 area;                           // [m] where an agent counts as arrived
  Vec2 target = Vec2::Zero();              // [m] where paths lead: on the navigable area
  std::uint32_t cell = planning::kNoCell;  // the target's cell (kNoCell in open worlds)
  bool reconsider_when_congested = false;  // agents choosing the nearest exit may switch away from this one
};

struct World {
  std::unique_ptr<navmesh::NavMesh> navmesh;  // null for open worlds
  std::unique_ptr<planning::CellLocator> locator;
  std::vector<Segment2> walls;            // navmesh::wall_edges, or the open world's walls
  navmesh::CellBoundaries boundaries;     // per cell (empty when open); indices into walls
  std::vector<GoalSite> goals;
  Aabb2 bounds;        // [m] walkable area (open: the walls)
  double floor_z = 0;  // [m] of the one level

  bool open() const { return !navmesh; }
};

// Fills walls, boundaries, locator, bounds and floor_z from the navmesh.
// Throws InputError when the navmesh has more than one level.
void attach_navmesh(World& world, std::unique_ptr<navmesh::NavMesh> navmesh);

// True when p is inside or on the boundary of the polygon.
bool in_area(const Polygon2& polygon, const Vec2& p);
// 0 inside, else the distance to the nearest edge [m].
double distance_to_area(const Polygon2& polygon, const Vec2& p);

}  // namespace throng::runtime
