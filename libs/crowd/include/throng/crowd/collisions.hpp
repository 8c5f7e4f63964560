#pragma once
// Collision metrics of a crowd, defined as RVO2's reference figures were
// measured (docs/benchmarks.md): a pair collides when its centres are closer
// than r_i + r_j − tolerance; an agent penetrates a wall when its centre is
// closer than r − tolerance to it.

#include <cstddef>
#include <limits>

namespace throng::crowd {

class AgentState;
class WallIndex;

// min_clearance_m is exact when some pair is closer than this (surface to
// surface); beyond it the grid does not look and reports +infinity.
inline constexpr double kClearanceSearch = 1.0;  // [m]

struct CollisionCount {
  std::size_t pairs = 0;                 // colliding agent pairs
  double max_penetration_m = 0;          // largest r_i + r_j − d over colliding pairs, 0 when none
  double min_clearance_m = std::numeric_limits<double>::infinity();  // smallest d − r_i − r_j (< 0: overlap)
  std::size_t wall_penetrations = 0;     // agents too close to a wall
};

// Exact counts by uniform grid hashing: O(n), parallel (TBB), the same result
// whatever the thread count. Agents whose position or radius is not finite
// are skipped. `walls` may be null.
CollisionCount count_collisions(const AgentState& agents, const WallIndex* walls, double tolerance = 1e-4);

}  // namespace throng::crowd
