#pragma once
// What the runtime reports: per step (phase times, counts, what the local
// model did) and over the run (agent counts, collisions, behaviour figures).

#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/collisions.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace throng::runtime {

// Wall-clock seconds of one step's phases.
struct StepTimes {
  double spawning_s = 0;
  double planning_s = 0;      // paths and preferred velocities
  double neighbours_s = 0;
  double avoidance_s = 0;     // the local model
  double integration_s = 0;   // integration, relocation, goals, exits
  double metrics_s = 0;       // collision and clearance counts
  double total() const {
    return spawning_s + planning_s + neighbours_s + avoidance_s + integration_s + metrics_s;
  }
};

struct StepReport {
  std::uint64_t step = 0;   // steps done, this one included
  double time_s = 0;        // simulated time after the step
  std::size_t in_crowd = 0; // agents being simulated (standing exited agents included)
  std::size_t paths_planned = 0;
  std::size_t exited_now = 0;
  crowd::CollisionCount collisions;  // after the step (when counted)
  crowd::AvoidanceStats avoidance;
  StepTimes times;
};

// Run totals; counts always add up: spawned = exited + stuck + remaining.
struct RunCounts {
  std::size_t to_spawn = 0;  // agents the scene will release in all
  std::size_t spawned = 0;
  std::size_t exited = 0;     // reached their final goal
  std::size_t stuck = 0;      // in the crowd, no progress for stuck_after_s
  std::size_t remaining = 0;  // in the crowd, still walking
};

struct RunMetrics {
  std::size_t collisions = 0;        // agent pair-steps closer than r_i + r_j − 1e-4 m
  std::size_t wall_penetrations = 0; // agent-steps closer than r − 1e-4 m to a wall
  double max_penetration_m = 0;
  double min_clearance_m = 1e300;    // smallest surface gap seen (< 0: overlap); huge when never measured
  double speed_sum = 0;              // over agent-steps of walking agents [m/s]
  std::size_t speed_samples = 0;
  double mean_speed_mps() const { return speed_samples ? speed_sum / static_cast<double>(speed_samples) : 0; }
};

// A distribution's summary; `count` = 0: nothing was sampled (all zero).
struct MetricSpread {
  double p50 = 0, p95 = 0, mean = 0;
  std::size_t count = 0;  // agents or agent-steps sampled
};

// How the crowd behaved over the run (the SteerBench / Vadere figures;
// docs/runtime.md "Behaviour metrics" defines every figure). The
// contact and density figures are measured only with count_collisions.
struct BehaviourMetrics {
  bool contacts_measured = false;
  std::size_t collision_episodes = 0;     // agent pairs, once per stretch of steps in overlap
  std::size_t wall_contact_episodes = 0;  // agents, once per stretch of steps closer than r − 1e-4 m to a wall
  double max_overlap_m = 0;               // deepest agent–agent overlap
  double max_wall_overlap_m = 0;          // deepest agent–wall overlap
  std::optional<double> min_agent_clearance_m;  // smallest d_ij − r_i − r_j; empty: never within 1 m
  std::optional<double> min_wall_clearance_m;   // smallest wall distance − r; empty: never within 1 m
  MetricSpread path_length_ratio;   // arrived agents: walked / shortest length at spawn
  MetricSpread travel_time_ratio;   // arrived agents: travel time / free-flow time
  std::optional<double> speed_ratio;  // mean over walking agent-steps of |v| / preferred speed
  MetricSpread acceleration_mps2;   // walking agent-steps: |Δv| / dt
  MetricSpread heading_rate_deg_s;  // walking agent-steps above 0.1 m/s at both ends
  std::size_t speed_sign_flips = 0; // of the velocity along the preferred direction
  double walked_m = 0;              // by walking agents, all together
  double speed_sign_flips_per_m() const { return walked_m > 0 ? static_cast<double>(speed_sign_flips) / walked_m : 0; }
  double density_peak_per_m2 = 0;     // highest local density of any cell at any sampled step
  double density_area_above_4_m2 = 0; // cells whose peak exceeded 4 /m², as area
  double density_cell_m = 0.5;        // side of a density cell (doubled for worlds too large for the grid)
};

}  // namespace throng::runtime
