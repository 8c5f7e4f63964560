#pragma once
// The runtime: one crowd in one world, stepped. A step is a fixed pipeline
// of systems (docs/design.md lists them): release, exit choice, path
// planning, preferred velocities, neighbours, the local model (every new
// velocity from the same state), then integration, goals, stuck detection,
// exits and metrics. The same spec and seed give identical trajectories
// whatever the thread count. No file I/O: observers get every step.

#include "throng/crowd/agent_state.hpp"
#include "throng/runtime/frame.hpp"
#include "throng/runtime/report.hpp"
#include "throng/runtime/runtime_spec.hpp"
#include "throng/runtime/world.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace throng::runtime {

class GoalFields;
class Simulation;

// Told of every step once it is done (the recorder, the renderer, progress).
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const Simulation& simulation, const StepReport& report) = 0;
};

struct SimulationOptions {
  bool count_collisions = true;  // per step; off only for speed measurements
  bool simd = true;              // ClearPath's AVX2 kernel when the CPU has it (false: the scalar path)
};

class Simulation {
 public:
  // Releases the agents due at time 0. `world` must outlive this; `fields`
  // (optional) are the world's goal fields already built while placing the
  // agents, shared rather than built again.
  Simulation(RuntimeSpec spec, const World& world, SimulationOptions options = {},
             std::shared_ptr<GoalFields> fields = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Observers are told of each step in the order they were added; each
  // must outlive the simulation or its last step.
  void add_observer(StepObserver& observer);

  StepReport step();
  // The stop condition or the step cap was met.
  bool finished() const;

  std::uint64_t steps() const;
  double time_s() const;
  const RunCounts& counts() const;
  const RunMetrics& metrics() const;
  // The behaviour figures so far (computed on call: percentiles, reductions).
  BehaviourMetrics behaviour_metrics() const;
  // Time the last agent reached its final goal; negative while some agent
  // has not (or none was spawned).
  double evacuation_time_s() const;
  // Per world goal: agents that finished there.
  const std::vector<std::size_t>& finished_at_goal() const;
  // Agents that finished at a point target (per-agent destinations, rule waypoints).
  std::size_t finished_at_points() const;

  const crowd::AgentState& agents() const;
  // The crowd now, sorted by id.
  TrajectoryFrame frame() const;
  // Every agent released so far, by id, with its fate so far.
  std::vector<TrajectoryAgent> agent_table() const;
  // Ids of agents counted as stuck now, with their positions.
  std::vector<std::pair<std::uint32_t, Vec2>> stuck_agents() const;

  const Parameters& parameters() const;
  const World& world() const;

 private:
  struct Pipeline;
  std::unique_ptr<Pipeline> pipeline_;
};

}  // namespace throng::runtime
