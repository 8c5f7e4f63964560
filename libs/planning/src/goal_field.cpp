#include "throng/planning/goal_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace throng::planning {

namespace {
constexpr double kUnreached = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kToGoal = kNone - 1;  // next_ of a key point of the goal cell: walk straight to the goal
}  // namespace

GoalField::GoalField(const navmesh::NavMesh& n, const Vec2& goal, std::uint32_t goal_cell, double radius)
    : navmesh_(n), goal_(goal), goal_cell_(goal_cell), radius_(radius) {
  const auto& mesh = n.cells;
  const auto& keys = n.roadmap.key_points;
  const std::uint32_t k = std::max<std::uint32_t>(n.roadmap.keys_per_portal, 1);
  distance_.assign(keys.size(), kUnreached);
  next_.assign(keys.size(), kNone);
  via_cell_.assign(keys.size(), kNone);
  const auto open = [&](std::uint32_t portal) { return mesh.portals[portal].width >= 2 * radius; };

  // Dijkstra from the goal: seeded by the key points of the goal cell's open
  // portals, relaxed across each cell between the key points of its portals
  // (the straight paths of the roadmap, L&D 2004 §3.3).
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::uint32_t p : cell_portals(goal_cell))
    if (open(p))
      for (std::uint32_t key = p * k; key < p * k + k; ++key) {
        distance_[key] = (keys[key].position - goal).norm();
        next_[key] = kToGoal;
        via_cell_[key] = goal_cell;
        queue.push({distance_[key], key});
      }
  while (!queue.empty()) {
    const auto [d, key] = queue.top();
    queue.pop();
    if (d > distance_[key]) continue;
    ++settled_;
    const std::uint32_t portal = keys[key].portal;
    for (std::uint32_t cell : mesh.portals[portal].cells)
      for (std::uint32_t q : cell_portals(cell)) {
        if (q == portal || !open(q)) continue;
        for (std::uint32_t other = q * k; other < q * k + k; ++other) {
          const double candidate = d + (keys[other].position - keys[key].position).norm();
          if (candidate < distance_[other]) {
            distance_[other] = candidate;
            next_[other] = key;
            via_cell_[other] = cell;
            queue.push({candidate, other});
          }
        }
      }
  }
}

std::uint32_t GoalField::entry_key(const Vec2& start, std::uint32_t start_cell, double* distance) const {
  const auto& keys = navmesh_.roadmap.key_points;
  const std::uint32_t k = std::max<std::uint32_t>(navmesh_.roadmap.keys_per_portal, 1);
  std::uint32_t best = kNone;
  double best_distance = kUnreached;
  for (std::uint32_t p : cell_portals(start_cell))
    for (std::uint32_t key = p * k; key < p * k + k; ++key) {
      if (distance_[key] == kUnreached) continue;
      // Leaving the start cell through this key point must not re-enter it
      // first: the key point's path starts in the other cell.
      if (via_cell_[key] == start_cell && next_[key] != kToGoal) continue;
      const double d = (keys[key].position - start).norm() + distance_[key];
      if (d < best_distance) best_distance = d, best = key;
    }
  if (distance) *distance = best_distance;
  return best;
}

double GoalField::distance_from(const Vec2& start, std::uint32_t start_cell) const {
  if (start_cell == goal_cell_) return (goal_ - start).norm();
  double d = kUnreached;
  entry_key(start, start_cell, &d);
  return d;
}

PathResult GoalField::path_from(const Vec2& start, std::uint32_t start_cell) const {
  PathResult result;
  result.cells.push_back(start_cell);
  result.waypoints.push_back(start);
  if (start_cell == goal_cell_) {
    result.found = true;
  } else {
    std::uint32_t key = entry_key(start, start_cell, nullptr);
    if (key == kNone) return PathResult{};
    const auto& mesh = navmesh_.cells;
    const auto& keys = navmesh_.roadmap.key_points;
    std::uint32_t cell = start_cell;
    for (std::size_t guard = 0; key != kToGoal && guard <= keys.size(); ++guard) {
      // via_cell_ is the cell the path goes on through after this key point;
      // when it is the cell we are in (a tie between equally short routes),
      // the key point is passed by without crossing its portal.
      const std::uint32_t portal = keys[key].portal, target = via_cell_[key];
      if (target != cell) {
        const auto& sides = mesh.portals[portal].cells;
        if (sides[0] != cell && sides[1] != cell) return PathResult{};  // cannot happen on a consistent field
        result.portals.push_back(portal);
        result.cells.push_back(target);
        result.waypoints.push_back(keys[key].position);
        cell = target;
      }
      ++result.expanded_nodes;
      key = next_[key];
    }
    result.found = key == kToGoal && cell == goal_cell_;
    if (!result.found) return PathResult{};
  }
  result.waypoints.push_back(goal_);
  for (std::size_t i = 1; i < result.waypoints.size(); ++i)
    result.roadmap_length += (result.waypoints[i] - result.waypoints[i - 1]).norm();
  return result;
}

}  // namespace throng::planning
