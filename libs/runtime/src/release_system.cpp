#include "systems.hpp"

namespace throng::runtime::detail {
namespace {

constexpr std::uint64_t kPerturbationStream = 0x5045'0000'0000ull;
constexpr std::uint64_t kBenchmarkStream = 0;  // the avoidance benchmarks' streams: the agent's id

TrajectoryAgent table_row(crowd::AgentId id, const crowd::AgentParams& params, std::uint64_t step) {
  TrajectoryAgent row;
  row.id = id.value;
  row.group = params.group;
  row.radius = static_cast<float>(params.radius);
  row.preferred_speed = static_cast<float>(params.preferred_speed);
  row.spawn_step = step;
  row.end_step = step;
  return row;
}

}  // namespace

void ReleaseSystem::run(CrowdState& crowd) {
  const double now = crowd.time() + 1e-9;
  Ledger& ledger = crowd.ledger;
  while (released_ < pending_.size() && pending_[released_].release_s <= now) {
    AgentToRelease& p = pending_[released_];
    if (!spot_free(crowd, p)) break;
    const crowd::AgentId id = crowd.agents.add(p.params);
    Walker w;
    w.targets = std::move(p.targets);
    w.cell = p.cell;
    w.min_angle_rad = p.min_angle_rad;
    w.spawner = p.spawner;
    w.anchor = p.params.position;
    w.anchor_time = crowd.time();
    const bool benchmark = crowd.parameters().preferred_velocity == PreferredVelocityRule::benchmark;
    w.perturbation = Rng(crowd.parameters().seed, (benchmark ? kBenchmarkStream : kPerturbationStream) + id.value);
    ledger.behaviour->add_agent(id.value, p.params);
    if (crowd.world.open() && !w.targets.empty())
      ledger.behaviour->set_leg(id.value, 0, straight_leg(crowd.world, p.params.position, w.targets[0], p.params.radius));
    crowd.walkers.push_back(std::move(w));
    ledger.table.push_back(table_row(id, p.params, crowd.steps));
    ++ledger.counts.spawned;
    ++released_;
    // An agent released on its goal is done at once (checked with the others).
  }
}

// Agents released later than the run's start may find their spot taken.
bool ReleaseSystem::spot_free(const CrowdState& crowd, const AgentToRelease& p) const {
  const crowd::AgentState& agents = crowd.agents;
  if (p.release_s <= 0 || agents.empty()) return true;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const double dx = agents.px[i] - p.params.position.x(), dy = agents.py[i] - p.params.position.y();
    const double reach = agents.radius[i] + p.params.radius;
    if (dx * dx + dy * dy < reach * reach) return false;
  }
  return true;
}

}  // namespace throng::runtime::detail
