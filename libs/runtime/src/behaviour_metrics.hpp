#pragma once
// The runtime's behaviour metrics (BehaviourMetrics, docs/runtime.md
// "Behaviour metrics"), accumulated as the run goes. Memory is bounded by
// the agents, never by the steps: per-agent figures are kept per agent id,
// per agent-step ones go into fixed histograms. The result does not depend
// on the thread count: parallel loops write only their agent's record, and
// what they share (histogram counts, episode counts, minima, maxima) is
// reduced exactly.

#include "throng/runtime/peak_density.hpp"
#include "throng/core/geometry.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/collisions.hpp"
#include "throng/crowd/walls.hpp"
#include "throng/runtime/report.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace throng::runtime::detail {

// Percentiles of a nonnegative quantity sampled too often to keep. Bins:
// [0, 1e-4), then 64 log-spaced bins per decade up to 1e6 (each 3.7 %
// wide), then [1e6, inf). A percentile is interpolated geometrically inside
// its bin (linearly in the first), so its relative error stays under 3.7 %.
class LogHistogram {
 public:
  static constexpr double kLow = 1e-4, kHigh = 1e6;
  static constexpr int kPerDecade = 64, kDecades = 10;
  static constexpr std::size_t kBins = kPerDecade * kDecades + 2;

  void add(double value);
  void merge(const LogHistogram& other);
  std::uint64_t count() const { return count_; }
  // q in [0, 1]; 0 when empty.
  double percentile(double q) const;

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
};

// Exact percentile (linear between order statistics) of `values`, sorted.
double sorted_percentile(std::span<const double> values, double q);

// The length of `line` up to its first point within `reach` of a target
// (`distance` gives a point's distance to it): what an agent walks before
// it counts as arrived. The whole length when no point is within reach.
template <class Distance>
double length_until_within(std::span<const Vec2> line, double reach, const Distance& distance) {
  if (line.empty() || distance(line[0]) <= reach) return 0;
  double length = 0;
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Vec2 a = line[k - 1], b = line[k];
    if (distance(b) <= reach) {  // enters on this segment: bisect for where
      double lo = 0, hi = 1;
      for (int it = 0; it < 40; ++it) {
        const double mid = (lo + hi) / 2;
        (distance(a + mid * (b - a)) <= reach ? hi : lo) = mid;
      }
      return length + hi * (b - a).norm();
    }
    length += (b - a).norm();
  }
  return length;
}

class BehaviourAccumulator {
 public:
  struct Options {
    double dt = 0.1;
    bool contacts = true;         // contacts and density (off for speed measurements)
    Aabb2 density_box;            // where agents can be; the density grid covers it
    double tolerance = 1e-4;      // [m] as crowd::count_collisions
  };
  explicit BehaviourAccumulator(const Options& options);

  // An agent entered the crowd (ids are dense, in order of entry).
  void add_agent(std::uint32_t id, const crowd::AgentParams& params);
  // Leg k of a route is its walk to its k-th target. The shortest length of
  // a leg is what the first path found for it measures; legs passed without
  // one (targets reached at once) count 0. Distinct ids may be set
  // concurrently.
  bool wants_leg(std::uint32_t id, std::size_t leg) const { return leg >= tracks_[id].legs; }
  void set_leg(std::uint32_t id, std::size_t leg, double length_m);
  // The agent reached its last target after travel_s; legs: its route's.
  void arrived(std::uint32_t id, std::size_t legs, double travel_s);

  // After integration, before finished agents leave: the kinematics of the
  // agents whose flag is set (walking).
  void observe_motion(const crowd::AgentState& agents, std::span<const std::uint8_t> walking);
  // After the step, given crowd::count_collisions' agent pairs in the same
  // state: pair episodes; then one pass over agents and walls for wall
  // contact episodes, depth and clearance. Returns the agents in wall
  // contact, which is count_collisions' wall_penetrations: the runtime asks
  // only this pass, not both, for it.
  std::size_t observe_contacts(const crowd::AgentState& agents, const crowd::WallIndex* walls,
                               const crowd::CollisionCount& counted);
  // Local density at this instant, into each cell's peak.
  void sample_density(const crowd::AgentState& agents);

  // Agent–agent overlap depth and clearance are left to RunMetrics (the
  // same figures, already kept there); the caller fills them in.
  BehaviourMetrics result() const;

 private:
  struct Track {
    double preferred_speed = 0;
    double vx = 0, vy = 0;  // the velocity at the last observed step
    double walked_m = 0;
    double speed_ratio_sum = 0, acceleration_sum = 0, heading_rate_sum = 0;
    std::uint32_t speed_samples = 0, heading_samples = 0, flips = 0;
    std::int8_t last_sign = 0;  // of the velocity along the preferred direction
    bool wall_contact = false;
    bool arrived = false;
    std::uint32_t legs = 0;  // legs with a shortest length
    double shortest_m = 0;
    double travel_s = 0;
  };
  struct Tally {  // per thread, merged in result()
    LogHistogram acceleration, heading_rate;
  };
  struct WallPass {  // one step's walls
    std::size_t contacts = 0, episodes = 0;
    double max_overlap_m = 0;
    double min_clearance_m = std::numeric_limits<double>::infinity();
  };

  // Overlapping agent pairs as (smaller id, larger id) keys, sorted.
  std::vector<std::uint64_t> overlapping_pairs(const crowd::AgentState& agents) const;

  Options options_;
  std::vector<Track> tracks_;  // by agent id
  mutable tbb::enumerable_thread_specific<Tally> tallies_;
  std::vector<std::uint64_t> pairs_before_;  // overlapping at the last step
  std::size_t pair_episodes_ = 0, wall_episodes_ = 0;
  double max_wall_overlap_m_ = 0, min_wall_clearance_m_ = std::numeric_limits<double>::infinity();
  PeakDensityGrid density_;
};

}  // namespace throng::runtime::detail
