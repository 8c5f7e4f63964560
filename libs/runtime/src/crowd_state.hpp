#pragma once
// What the runtime's systems share: the crowd (AgentState and, in the same
// slots, what each walker follows), the clock, the run's ledger, and the
// buffers one system fills for the next within a step. Plain data: the
// systems (systems.hpp) hold the logic.

#include "behaviour_metrics.hpp"

#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"
#include "throng/planning/corridor.hpp"
#include "throng/runtime/frame.hpp"
#include "throng/runtime/goal_fields.hpp"
#include "throng/runtime/report.hpp"
#include "throng/runtime/runtime_spec.hpp"
#include "throng/runtime/world.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace throng::runtime::detail {

// Everything the runtime keeps per agent in the crowd beyond AgentState,
// in the same slots (moved along when an agent leaves).
struct Walker {
  std::vector<Target> targets;
  std::size_t next = 0;  // targets[next] is being walked to
  planning::Corridor corridor;
  std::vector<std::uint32_t> cells;  // the corridor's cells, in walking order
  std::size_t at = 0;                // cells[at] holds the agent
  bool has_path = false;
  bool needs_path = true;
  double path_failed_at = -INFINITY;
  std::uint32_t cell = planning::kNoCell;
  double min_angle_rad = 0;
  Vec2 anchor = Vec2::Zero();  // where it last made progress
  double anchor_time = 0;
  bool stuck = false;
  double blocked_s = 0;       // how long it has walked slower than its preferred velocity allows
  double detour_until = -1;   // [s] until then it walks `detour_angle` off its heading
  double detour_angle = 0;
  bool arrived = false;  // standing at its final goal (on_exit = stand)
  std::uint32_t spawner = 0;
  Rng perturbation{0};

  bool walking() const { return !arrived; }
  const Target& target() const { return targets[next]; }
  bool final_target() const { return next + 1 == targets.size(); }
};

// What the run has produced so far, beyond the crowd itself.
struct Ledger {
  std::vector<TrajectoryAgent> table;  // by id
  std::vector<std::size_t> finished_at_goal;
  std::size_t finished_at_points = 0;
  RunCounts counts;
  RunMetrics metrics;
  std::unique_ptr<BehaviourAccumulator> behaviour;
  double last_exit_s = -1;
};

// Filled by one system for the next within a step.
struct StepBuffers {
  crowd::NeighbourLists neighbours;
  std::vector<Vec2> new_velocity;
  std::vector<char> reached;       // per slot: reached its final goal this step
  std::vector<char> progressed;    // per slot: reached a target this step
  std::vector<std::uint32_t> finished;  // the slots of `reached`, in slot order
};

struct CrowdState {
  const RuntimeSpec& spec;
  const World& world;
  GoalFields& fields;
  const crowd::WallIndex walls;
  crowd::AgentState agents;
  std::vector<Walker> walkers;
  std::uint64_t steps = 0;
  Ledger ledger;
  StepBuffers step;

  CrowdState(const RuntimeSpec& s, const World& w, GoalFields& f) : spec(s), world(w), fields(f), walls(w.walls) {}
  const Parameters& parameters() const { return spec.parameters; }
  double dt() const { return spec.parameters.dt; }
  double time() const { return static_cast<double>(steps) * spec.parameters.dt; }
  const crowd::WallIndex* wall_index() const { return walls.empty() ? nullptr : &walls; }
};

// 0 inside a goal area (or at a point), else the distance to it [m].
inline double target_distance(const World& world, const Target& t, const Vec2& p) {
  if (t.goal < 0) return (t.point - p).norm();
  return distance_to_area(world.goals[static_cast<std::size_t>(t.goal)].area, p);
}

// A point is reached within the radius; a goal area when the body touches it.
inline bool reached(const World& world, const Target& t, const Vec2& p, double radius) {
  return target_distance(world, t, p) <= radius;
}

// The straight walk from `from` until `t` is reached (open worlds plan nothing).
double straight_leg(const World& world, const Vec2& from, const Target& t, double radius);

template <class Body>
void for_each_slot(std::size_t n, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
  });
}

}  // namespace throng::runtime::detail
