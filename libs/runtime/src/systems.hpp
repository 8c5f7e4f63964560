#pragma once
// The systems of the crowd step, in the order the step runs them
// (simulation.cpp). Each owns what only it needs between steps and works on
// the shared CrowdState; parallel loops write only their own agent's slot,
// so the result does not depend on the thread count.

#include "crowd_state.hpp"

#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/kinetic_delaunay.hpp"
#include "throng/planning/hierarchical_astar.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace throng::runtime::detail {

// Moves the agents whose release time has come into the crowd; an agent
// whose spot is taken waits, and the later agents of its flow behind it.
class ReleaseSystem {
 public:
  explicit ReleaseSystem(std::vector<AgentToRelease> pending) : pending_(std::move(pending)) {}
  void run(CrowdState& crowd);
  bool all_released() const { return released_ == pending_.size(); }
  std::size_t to_release() const { return pending_.size(); }

 private:
  bool spot_free(const CrowdState& crowd, const AgentToRelease& agent) const;
  std::vector<AgentToRelease> pending_;
  std::size_t released_ = 0;  // pending_[0 .. released_) are in the crowd or gone
};

// Agents heading for the nearest exit may switch to a less congested one
// when their exit is marked reconsider_when_congested.
class ExitChoiceSystem {
 public:
  explicit ExitChoiceSystem(const CrowdState& crowd);
  void run(CrowdState& crowd);

 private:
  void refresh_flows(const CrowdState& crowd);
  std::vector<std::size_t> deciding(const CrowdState& crowd) const;
  bool enabled_ = false;
  double next_look_s_;
  std::vector<std::size_t> exits_at_last_look_;
  std::vector<double> exit_flow_;  // [agents/s] per goal, over the last look interval
};

// Corridors for agents that need one: a shared field for goals, A* for points.
class PathPlanningSystem {
 public:
  explicit PathPlanningSystem(const World& world);
  std::size_t run(CrowdState& crowd);  // returns the agents planned for

 private:
  void plan(CrowdState& crowd, std::uint32_t slot, double now);
  tbb::enumerable_thread_specific<planning::HierarchicalPlanner> planners_;
};

// Preferred velocities: the corridor's heading at the preferred speed, the
// detour of a blocked agent, a tiny seeded perturbation, then the
// speed-density cap.
class PreferredVelocitySystem {
 public:
  explicit PreferredVelocitySystem(double wall_margin) : wall_margin_(wall_margin) {}
  void run(CrowdState& crowd) const;

 private:
  void walk(CrowdState& crowd, std::size_t slot) const;
  static void benchmark(CrowdState& crowd, std::size_t slot);
  Vec2 heading(const CrowdState& crowd, std::size_t slot) const;
  double wall_margin_;  // the local model's clearance from walls [m]
};

// The neighbour graph (kinetic Delaunay or k-d tree), filtered by walls.
class NeighbourSystem {
 public:
  explicit NeighbourSystem(const Parameters& parameters);
  void run(CrowdState& crowd);
  // Agents avoid, and look past, the walls of their cell and its neighbours.
  const crowd::WallCandidates* wall_candidates() const { return open_ ? nullptr : &wall_candidates_; }
  void remove_slot(std::size_t slot) { delaunay_.remove_slot(slot); }

 private:
  crowd::NeighbourGraph graph_;
  crowd::NeighbourQuery query_;
  bool open_ = true;
  crowd::KineticDelaunay delaunay_;
  std::vector<std::uint32_t> agent_cell_;
  crowd::WallCandidates wall_candidates_;
};

// The local model: every agent's new velocity from the same state.
class LocalModelSystem {
 public:
  explicit LocalModelSystem(const Parameters& parameters);
  crowd::AvoidanceStats run(CrowdState& crowd, const crowd::WallCandidates* wall_candidates);
  const crowd::AvoidanceParams& params() const { return params_; }
  void set_simd(bool simd) { params_.simd = simd; }

 private:
  crowd::LocalModel model_;
  crowd::AvoidanceParams params_;
};

// Then everyone moves: positions, velocities, cells, the corridor followed,
// and how long each agent has been held back.
class IntegrationSystem {
 public:
  void run(CrowdState& crowd) const;

 private:
  static void relocate(const World& world, Walker& w, const Vec2& p);
};

// Targets reached, in order (an agent may start on several); marks the
// agents that reached their final goal.
class GoalSystem {
 public:
  void run(CrowdState& crowd) const;
};

// An agent that has not moved a metre, nor reached a target, for
// stuck_after_s is stuck (and keeps trying).
class StuckSystem {
 public:
  void run(CrowdState& crowd) const;
};

// Agents that reached their final goal leave the crowd or stand there.
class ExitSystem {
 public:
  void run(CrowdState& crowd, NeighbourSystem& neighbours) const;
};

// The run's figures: kinematics before agents leave, then speeds, contacts,
// density and the counts.
class MetricsSystem {
 public:
  explicit MetricsSystem(bool count_contacts) : contacts_(count_contacts) {}
  void observe_motion(CrowdState& crowd);
  crowd::CollisionCount run(CrowdState& crowd) const;
  static void sample_density(CrowdState& crowd);
  static void recount(CrowdState& crowd);

 private:
  bool contacts_;
  std::vector<std::uint8_t> walking_now_;
};

}  // namespace throng::runtime::detail
