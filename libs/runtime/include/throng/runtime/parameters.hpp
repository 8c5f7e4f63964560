#pragma once
// The runtime's parameters: what a scene's [simulation] table sets
// (docs/scene-format.md gives every key with its unit and default).

#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/neighbours.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace throng::runtime {

enum class StopCondition { all_exited, duration };
// What happens to an agent that reaches its final goal: it counts as exited
// either way.
enum class OnExit { remove, stand };
// How preferred velocities are set. `walk`: along the corridor (straight to
// the target in open worlds) at the preferred speed, with detours for
// blocked agents. `benchmark`: RVO2's benchmark rule, (goal − p)·min(1,
// v_pref/|goal − p|), no detours, arrived agents settling on their goal:
// how the avoidance benchmarks measure local models on their own.
enum class PreferredVelocityRule { walk, benchmark };

struct Parameters {
  double dt = 0.1;  // [s] [Limit: > 0]
  StopCondition stop = StopCondition::all_exited;
  std::optional<double> duration_s;  // [s] [Limit: > 0] required by stop = duration; a cap otherwise
  std::uint64_t max_steps = 0;       // 0: no cap
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
  crowd::LocalModel local_model = crowd::LocalModel::clearpath1;
  crowd::NeighbourGraph neighbour_graph = crowd::NeighbourGraph::delaunay;
  std::size_t max_neighbours = 10;     // [Limit: >= 1]
  double neighbour_distance_m = 15.0;  // [m] [Limit: > 0]
  double time_horizon_s = 2.0;         // [s] [Limit: > 0] ΔT against agents
  double wall_time_horizon_s = 1.0;    // [s] [Limit: > 0] ΔT against walls
  OnExit on_exit = OnExit::remove;
  double stuck_after_s = 60.0;  // [s] [Limit: > 0] no progress this long: counted as stuck
  // Preferred speeds capped by Weidmann's speed-density relation at each
  // agent's local density (crowd/density_speed.hpp).
  bool density_speed = true;
  // Agents facing oncoming people turn to their right (crowd/keep_right.hpp).
  bool keep_right = true;
  PreferredVelocityRule preferred_velocity = PreferredVelocityRule::walk;
};

}  // namespace throng::runtime
