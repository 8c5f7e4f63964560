#pragma once
// The clearance pass: after every agent chose its velocity independently,
// make sure no two agents (and no agent and wall) come closer than touching
// during the step. ClearPath-1's constraints assume each neighbour takes
// half of the avoidance; where their choices do not add up (dense jams,
// infeasible solves that dropped neighbours), the pass slows the agents of
// each conflicting pair to the time of contact. Slowing only shortens an
// agent's straight path, so after a few rounds every conflict is resolved;
// agents still in conflict stop, and agents that stand still never collide.

#include "throng/core/vec.hpp"

#include <cstddef>
#include <vector>

namespace throng::crowd {

class AgentState;
class WallIndex;

struct ClearanceStats {
  std::size_t slowed = 0;   // agents whose velocity was scaled down
  std::size_t stopped = 0;  // of those, agents brought to a stop
  int rounds = 0;
};

// Scales velocity[i] (the new velocities of `agents`, to be integrated over
// dt) so that no pair goes from apart to overlapping, an overlapping pair
// does not get closer, and no agent gets closer than its radius to a wall.
// Deterministic whatever the thread count.
ClearanceStats enforce_clearance(const AgentState& agents, const WallIndex* walls, double dt,
                                 std::vector<Vec2>& velocity);

}  // namespace throng::crowd
