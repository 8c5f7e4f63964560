#include "systems.hpp"

#include <algorithm>
#include <cmath>

namespace throng::runtime::detail {

// After integration, before finished agents leave: their last step counts.
void MetricsSystem::observe_motion(CrowdState& crowd) {
  walking_now_.resize(crowd.agents.size());
  for (std::size_t i = 0; i < crowd.agents.size(); ++i) walking_now_[i] = crowd.walkers[i].walking() ? 1 : 0;
  crowd.ledger.behaviour->observe_motion(crowd.agents, walking_now_);
}

crowd::CollisionCount MetricsSystem::run(CrowdState& crowd) const {
  RunMetrics& m = crowd.ledger.metrics;
  for (std::size_t i = 0; i < crowd.agents.size(); ++i) {
    if (!crowd.walkers[i].walking()) continue;
    m.speed_sum += std::hypot(crowd.agents.vx[i], crowd.agents.vy[i]);
    ++m.speed_samples;
  }
  crowd::CollisionCount collisions;
  if (contacts_) {
    // Agent pairs here; walls in the behaviour pass, which measures them anyway.
    collisions = crowd::count_collisions(crowd.agents, nullptr);
    collisions.wall_penetrations = crowd.ledger.behaviour->observe_contacts(crowd.agents, crowd.wall_index(), collisions);
    m.collisions += collisions.pairs;
    m.wall_penetrations += collisions.wall_penetrations;
    m.max_penetration_m = std::max(m.max_penetration_m, collisions.max_penetration_m);
    m.min_clearance_m = std::min(m.min_clearance_m, collisions.min_clearance_m);
    sample_density(crowd);
  }
  recount(crowd);
  return collisions;
}

// Density samples: every recorded frame, as the density map.
void MetricsSystem::sample_density(CrowdState& crowd) {
  if (crowd.steps % std::max<std::size_t>(1, crowd.spec.density_every) == 0)
    crowd.ledger.behaviour->sample_density(crowd.agents);
}

void MetricsSystem::recount(CrowdState& crowd) {
  RunCounts& counts = crowd.ledger.counts;
  counts.stuck = counts.remaining = 0;
  for (const Walker& w : crowd.walkers) {
    if (!w.walking()) continue;
    if (w.stuck)
      ++counts.stuck;
    else
      ++counts.remaining;
  }
}

}  // namespace throng::runtime::detail
