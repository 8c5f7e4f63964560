#include "systems.hpp"

namespace throng::runtime::detail {

void ExitSystem::run(CrowdState& crowd, NeighbourSystem& neighbours) const {
  const std::vector<std::uint32_t>& finished = crowd.step.finished;
  Ledger& ledger = crowd.ledger;
  const double now = crowd.time();
  for (const std::uint32_t i : finished) {
    const Walker& w = crowd.walkers[i];
    TrajectoryAgent& row = ledger.table[crowd.agents.id[i].value];
    row.fate = AgentFate::exited;
    row.end_step = crowd.steps;
    ledger.behaviour->arrived(row.id, w.targets.size(), static_cast<double>(row.end_step - row.spawn_step) * crowd.dt());
    const std::int32_t goal = w.target().goal;
    if (goal >= 0) {
      ++ledger.finished_at_goal[static_cast<std::size_t>(goal)];
      row.exit = goal;
    } else {
      ++ledger.finished_at_points;
    }
    ++ledger.counts.exited;
    ledger.last_exit_s = now;
  }
  if (crowd.parameters().on_exit == OnExit::stand) {
    for (const std::uint32_t i : finished) {
      crowd.walkers[i].arrived = true;
      crowd.walkers[i].stuck = false;
    }
    return;
  }
  for (auto it = finished.rbegin(); it != finished.rend(); ++it) {  // the last slot moves into each freed one
    const std::uint32_t i = *it;
    crowd.agents.remove_slot(i);
    neighbours.remove_slot(i);
    crowd.walkers[i] = std::move(crowd.walkers.back());
    crowd.walkers.pop_back();
  }
}

}  // namespace throng::runtime::detail
