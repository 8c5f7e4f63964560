#pragma once
// What a path query asks and what a planner answers. A path is first of all
// its corridor: the sequence of portals (free segments) to cross (L&D 2004
// §3.3: "the resulting path is furnished as a sequence of free segments").

#include "throng/core/vec.hpp"

#include <cstdint>
#include <vector>

namespace throng::planning {

struct PathRequest {
  Vec2 start = Vec2::Zero(), goal = Vec2::Zero();  // [m]
  std::uint32_t start_cell = 0, goal_cell = 0;      // from a CellLocator
  double radius = 0.25;  // [m] agent radius: portals narrower than 2·radius are closed
};

struct PathResult {
  bool found = false;
  std::vector<std::uint32_t> cells;    // from start_cell to goal_cell
  std::vector<std::uint32_t> portals;  // portals[i] joins cells[i] and cells[i+1]
  std::vector<Vec2> waypoints;         // start, the key points used, goal: the roadmap path
  double roadmap_length = 0;           // [m] length of the waypoints' polyline
  std::size_t expanded_nodes = 0;      // A* nodes taken off the open list
};

}  // namespace throng::planning
