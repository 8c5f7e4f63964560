#pragma once
// A small stepper for the open-space scenarios: preferred velocities toward
// each agent's waypoint by the RVO2 benchmark rule (PEERS.md), neighbours by
// the chosen graph, one local model, explicit Euler integration. Same
// scenario, options and seed → identical trajectories whatever the thread count.

#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/collisions.hpp"
#include "throng/crowd/kinetic_delaunay.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/open_scenarios.hpp"
#include "throng/crowd/walls.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace throng::crowd {

struct OpenWorldOptions {
  LocalModel model = LocalModel::clearpath1;
  NeighbourGraph graph = NeighbourGraph::delaunay;  // see docs/benchmarks.md for why
  NeighbourQuery query;
  AvoidanceParams avoidance;  // its dt is replaced by the scenario's
  std::uint64_t seed = 1;     // of the preferred-velocity perturbation
  bool count_collisions = true;
};

// One step. The three timed phases are what RVO2's doStep() covers: the goal
// bookkeeping and preferred velocities, and the collision count, are not in them.
struct StepReport {
  std::size_t step = 0;     // steps done, this one included
  std::size_t arrived = 0;  // agents that reached their final goal
  CollisionCount collisions;  // after the step; empty when not counted
  AvoidanceStats avoidance;
  double neighbours_s = 0, avoidance_s = 0, integration_s = 0;  // wall-clock [s]
};

class OpenWorld {
 public:
  // Throws std::invalid_argument when the goals do not match the agents (one
  // non-empty list each), dt is not positive or an agent breaks a limit.
  OpenWorld(OpenScenario scenario, OpenWorldOptions options = {});

  StepReport step();

  bool all_arrived() const { return arrived_ == agents_.size(); }
  std::size_t arrived() const { return arrived_; }
  const AgentState& agents() const { return agents_; }
  std::size_t steps() const { return steps_; }
  double time_s() const { return static_cast<double>(steps_) * scenario_.dt; }
  const OpenScenario& scenario() const { return scenario_; }
  const OpenWorldOptions& options() const { return options_; }
  // Per slot (= agent id: agents are never removed): the index of the
  // waypoint being walked to; goals[slot].size() once arrived.
  std::span<const std::size_t> waypoint_index() const { return waypoint_; }

 private:
  void set_preferred_velocities();
  void find_neighbours();
  void integrate();
  void advance_waypoints();

  OpenScenario scenario_;
  OpenWorldOptions options_;
  AgentState agents_;
  WallIndex walls_;
  KineticDelaunay delaunay_;
  NeighbourLists neighbours_;
  std::vector<Vec2> new_velocity_;
  std::vector<std::size_t> waypoint_;
  std::vector<Rng> perturbation_;  // one stream per agent
  std::size_t arrived_ = 0;
  std::size_t steps_ = 0;
};

}  // namespace throng::crowd
