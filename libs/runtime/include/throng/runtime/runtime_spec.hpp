#pragma once
// What the runtime is asked to simulate, as plain data: the agents to
// release (placed, with their routes), how each spawner's agents may change
// exit, and the parameters. Scene files become this in libs/scenario.

#include "throng/core/geometry.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/planning/cell_locator.hpp"
#include "throng/runtime/parameters.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace throng::runtime {

// A goal of the world (goal >= 0, reached inside its area) or a point
// (goal < 0, reached within the agent's radius).
struct Target {
  Vec2 point = Vec2::Zero();
  std::int32_t goal = -1;
  std::uint32_t cell = planning::kNoCell;
};

// An agent placed but not yet in the crowd.
struct AgentToRelease {
  double release_s = 0;
  crowd::AgentParams params;
  std::uint32_t spawner = 0;
  std::uint32_t cell = planning::kNoCell;
  double min_angle_rad = 0;  // the funnel-cone's narrowest cone
  std::vector<Target> targets;  // in walking order; the last is the final goal
};

// Per spawner: whether its agents chose the nearest exit, and may so switch
// to a less congested one, and among which exits (goal indices; empty: any).
struct ExitRule {
  bool nearest = false;
  std::vector<std::uint32_t> candidates;
};

struct RuntimeSpec {
  Parameters parameters;
  std::vector<AgentToRelease> agents;  // in release order (time, then spawner, then index)
  std::vector<ExitRule> spawners;      // indexed by AgentToRelease::spawner
  std::size_t density_every = 1;       // [steps] between density samples (the recorded frames)
};

}  // namespace throng::runtime
