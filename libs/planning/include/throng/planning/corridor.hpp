#pragma once
// From a portal sequence to motion (L&D 2004 §4.2): the
// corridor as oriented portals, the full string-pulled polyline for output
// and measurement, and the visual trajectory optimisation that gives an
// agent the direction to walk from where it stands.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/path.hpp"

#include <cstdint>
#include <vector>

namespace throng::planning {

// A portal as the walker sees it, facing the next cell: `left` and `right`
// ends.
struct CorridorPortal {
  Vec2 left = Vec2::Zero(), right = Vec2::Zero();
  std::uint32_t portal = 0;
};

struct Corridor {
  Vec2 start = Vec2::Zero(), goal = Vec2::Zero();
  std::vector<CorridorPortal> portals;  // in walking order
  // Both ends of every wall edge (an edge that is no portal) of the start
  // and of the goal cell, each point once. Between those cells the portal
  // ends are the only corners a path can bend around; inside them a wall
  // need not end at a portal of the corridor (a wall meeting a portal at an
  // acute angle, a wall ending at a side portal). Empty: not known.
  std::vector<Vec2> start_corners{}, goal_corners{};
};

// Orients the portals of a planner's result and collects the wall corners
// of its start and goal cells.
Corridor make_corridor(const navmesh::NavMesh& navmesh, const PathResult& path);

// The shortest polyline from start to goal through the portals, each portal
// shrunk by `radius` at both ends (a portal narrower than 2·radius is used
// at its middle), keeping `radius` from every portal end and from every
// start or goal cell corner it passes. A cell corner nearer than `radius` to
// the start or the goal is ignored (no path can keep the radius from it).
// Starts with start, ends with goal.
std::vector<Vec2> string_pull(const Corridor& corridor, double radius);

double polyline_length(const std::vector<Vec2>& points);

// L&D 2004 §4.2: from `position`, intersect the visibility cones towards
// portals first, first+1, ... (each shrunk by radius), stop when the cone
// becomes empty or its angle falls below `min_angle_rad`, and head along the
// bisector of the last valid cone (towards the goal once every portal is
// passed and the goal is inside the cone). Returns a unit direction (zero at
// the goal).
struct VisualDirection {
  Vec2 direction = Vec2::Zero();
  std::size_t portals_seen = 0;  // how many portals the final cone passes through
};
VisualDirection visual_direction(const Corridor& corridor, std::size_t first_portal, const Vec2& position,
                                 double radius, double min_angle_rad);

}  // namespace throng::planning
