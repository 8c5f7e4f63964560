#pragma once
// The crowd at one instant, as the runtime hands it to its observers (the
// trajectory writers, the renderer), and the fate of every agent.

#include <cstdint>
#include <vector>

namespace throng::runtime {

// One agent in one frame. Floats: centimetre resolution over tens of km.
struct TrajectorySample {
  std::uint32_t id = 0;            // AgentId::value, stable for the whole run
  float x = 0, y = 0, z = 0;       // [m] centre on the floor
  float vx = 0, vy = 0;            // [m/s]
};

struct TrajectoryFrame {
  std::uint64_t frame = 0;  // step / every
  std::uint64_t step = 0;   // simulation steps done
  double time_s = 0;        // step · dt
  std::vector<TrajectorySample> agents;  // the agents in the crowd, in increasing id order
};

// How each agent's run ended.
enum class AgentFate : std::uint8_t { remaining = 0, exited = 1, stuck = 2 };

// Per agent ever spawned, indexed by id.
struct TrajectoryAgent {
  std::uint32_t id = 0;
  std::uint32_t group = 0;       // the spawner's group
  float radius = 0.25f;          // [m]
  float preferred_speed = 1.34f; // [m/s]
  std::uint64_t spawn_step = 0;
  std::uint64_t end_step = 0;    // when it exited or was declared stuck; the last step when remaining
  std::int32_t exit = -1;        // index into TrajectoryFile::exit_names when exited, else -1
  AgentFate fate = AgentFate::remaining;
};

}  // namespace throng::runtime
