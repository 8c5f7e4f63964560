#include "throng/planning/steering.hpp"

#include <algorithm>
#include <vector>

namespace throng::planning {
namespace {

constexpr double kCornerReach = 0.5;       // [m] beyond the radius: a corner this near bends the heading
constexpr double kCornerClearance = 0.01;  // [m] beyond the radius, where the pulled path starts
constexpr std::size_t kCornerWindow = 6;   // portals string-pulled near a corner

Vec2 unit_towards(const std::vector<Vec2>& line, const Vec2& goal, const Vec2& from) {
  const Vec2 d = (line.size() > 1 ? line[1] : goal) - from;
  const double n = d.norm();
  return n > 1e-9 ? Vec2(d / n) : Vec2(Vec2::Zero());
}

// Where the body would just clear every corner, so that a corner the agent
// is pressed against still bends the path. Between corners closer together
// than the body (a narrow row's end) no such place exists: the position.
Vec2 clear_of_corners(std::span<const Vec2> corners, const Vec2& p, double radius) {
  Vec2 start = p;
  for (const Vec2& c : corners) {
    const double d = (start - c).norm();
    if (d > 1e-9 && d < radius + kCornerClearance) start = c + (start - c) * ((radius + kCornerClearance) / d);
  }
  for (const Vec2& c : corners)
    if ((start - c).norm() < radius) return p;
  return start;
}

}  // namespace

Vec2 corner_aware_direction(const Corridor& corridor, std::size_t at, std::span<const Vec2> corners,
                            const Vec2& p, double radius, double min_angle_rad) {
  const double reach = radius + kCornerReach;
  const bool near = std::any_of(corners.begin(), corners.end(),
                                [&](const Vec2& c) { return (c - p).squaredNorm() < reach * reach; });
  if (!near) return visual_direction(corridor, at, p, radius, min_angle_rad).direction;
  thread_local Corridor window;  // reused: this runs per agent and step
  window.start = clear_of_corners(corners, p, radius);
  const std::size_t end = std::min(corridor.portals.size(), at + kCornerWindow);
  window.portals.assign(corridor.portals.begin() + static_cast<std::ptrdiff_t>(at),
                        corridor.portals.begin() + static_cast<std::ptrdiff_t>(end));
  if (end == corridor.portals.size()) {
    window.goal = corridor.goal;
    window.goal_corners = corridor.goal_corners;
  } else {
    const CorridorPortal& last = window.portals.back();
    window.goal = (last.left + last.right) / 2;
    window.goal_corners.clear();
  }
  window.start_corners.assign(corners.begin(), corners.end());
  return unit_towards(string_pull(window, radius), window.goal, p);
}

Vec2 final_approach(const Corridor& corridor, bool single_cell, const Vec2& p, double radius) {
  Corridor last;
  last.start = p;
  last.goal = corridor.goal;
  last.start_corners = single_cell ? corridor.start_corners : corridor.goal_corners;
  last.goal_corners = last.start_corners;
  return unit_towards(string_pull(last, radius), last.goal, p);
}

}  // namespace throng::planning
