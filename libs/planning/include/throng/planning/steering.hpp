#pragma once
// The heading of an agent that follows a corridor, beside the funnel-cone
// (visual_direction) that gives it away from corners. The funnel-cone keeps
// the radius from the ends of the portals ahead, but not from the corners of
// the cell the agent stands in: in a doorway or at a corridor's bend, the
// heading to the next portal can graze the jamb the agent stands beside, and
// a crowd pressing on it jams there.

#include "throng/core/geometry.hpp"
#include "throng/planning/corridor.hpp"

#include <cstddef>
#include <span>

namespace throng::planning {

// The direction from `position` in the cell holding the corridor's portal
// `at` (the next one to cross), whose corners (where a wall meets a portal)
// are `cell_corners`. Within radius + 0.5 m of such a corner it is the first
// leg of the string-pulled path through the next few portals, which keeps
// the radius from the corners; elsewhere the funnel-cone's. Unit, or zero.
Vec2 corner_aware_direction(const Corridor& corridor, std::size_t at, std::span<const Vec2> cell_corners,
                            const Vec2& position, double radius, double min_angle_rad);

// In the goal's cell no portal is left to steer by, but the straight line to
// the goal can graze a corner of the cell (a door jamb, when the goal is in
// the opening): the direction to the first bend of the path that keeps the
// radius from the corners of that cell (the start cell's when the corridor
// has one cell). Unit, or zero.
Vec2 final_approach(const Corridor& corridor, bool single_cell, const Vec2& position, double radius);

}  // namespace throng::planning
