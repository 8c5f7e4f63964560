#pragma once
// Shared work for many agents with one goal. An evacuation
// has thousands of agents and few exits: instead of one A* per agent, one
// Dijkstra from the goal over the roadmap's key-point graph gives every key
// point its distance to the goal and its next key point; an agent's path is
// then read off in time proportional to its length. Paths are the same
// optimum the flat planner finds (same graph, same costs).

#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/path.hpp"

#include <cstdint>
#include <vector>

namespace throng::planning {

class GoalField {
 public:
  // The field towards `goal` (inside `goal_cell`) for agents of `radius`:
  // portals narrower than 2·radius are closed. Immutable once built; any
  // number of threads may read paths from it.
  GoalField(const navmesh::NavMesh& navmesh, const Vec2& goal, std::uint32_t goal_cell, double radius);

  // The path from `start` in `start_cell` (found = false when the goal cannot
  // be reached from there). start_cell == goal_cell walks straight.
  PathResult path_from(const Vec2& start, std::uint32_t start_cell) const;

  // Distance along the roadmap from `start` to the goal (infinity when unreachable).
  double distance_from(const Vec2& start, std::uint32_t start_cell) const;

  std::size_t settled_key_points() const { return settled_; }

 private:
  // The best first key point of start_cell's portals, or none.
  std::uint32_t entry_key(const Vec2& start, std::uint32_t start_cell, double* distance) const;

  const navmesh::NavMesh& navmesh_;
  Vec2 goal_;
  std::uint32_t goal_cell_;
  double radius_;
  std::vector<double> distance_;     // per key point, to the goal
  std::vector<std::uint32_t> next_;  // per key point: the next key point, or `kToGoal`
  std::vector<std::uint32_t> via_cell_;  // per key point: the cell walked through to reach next_
  // A cell's portals: its leaf's boundary in the abstraction tree (sorted).
  const std::vector<std::uint32_t>& cell_portals(std::uint32_t cell) const {
    return navmesh_.tree.nodes[cell].boundary_portals;
  }
  std::size_t settled_ = 0;
};

}  // namespace throng::planning
