#pragma once

namespace throng::runtime {

// An exit ends an agent's route; a waypoint is passed on the way.
enum class GoalKind { exit, waypoint };

}  // namespace throng::runtime
