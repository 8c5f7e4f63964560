#include "systems.hpp"

namespace throng::runtime::detail {
namespace {

constexpr double kReplanInterval = 2.0;  // [s] an agent without a path tries again this often

}  // namespace

PathPlanningSystem::PathPlanningSystem(const World& world)
    : planners_([&world] { return planning::HierarchicalPlanner(*world.navmesh); }) {}

std::size_t PathPlanningSystem::run(CrowdState& crowd) {
  if (crowd.world.open()) return 0;
  const double now = crowd.time();
  std::vector<std::uint32_t> todo;
  for (std::size_t i = 0; i < crowd.walkers.size(); ++i) {
    const Walker& w = crowd.walkers[i];
    if (w.walking() && w.needs_path && now - w.path_failed_at >= kReplanInterval)
      todo.push_back(static_cast<std::uint32_t>(i));
  }
  // Fields first (serially, in order), so the parallel loop only reads them.
  for (const std::uint32_t i : todo)
    if (crowd.walkers[i].target().goal >= 0) crowd.fields.get(crowd.walkers[i].target().goal, crowd.agents.radius[i]);
  tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t k) { plan(crowd, todo[k], now); });
  return todo.size();
}

void PathPlanningSystem::plan(CrowdState& crowd, std::uint32_t i, double now) {
  Walker& w = crowd.walkers[i];
  const crowd::AgentState& agents = crowd.agents;
  const Vec2 p(agents.px[i], agents.py[i]);
  const Target& t = w.target();
  planning::PathResult path;
  if (w.cell != planning::kNoCell) {
    if (t.goal >= 0)
      path = crowd.fields.get(t.goal, agents.radius[i]).path_from(p, w.cell);
    else
      path = planners_.local().find_path({p, t.point, w.cell, t.cell, radius_class(agents.radius[i])});
  }
  w.needs_path = false;
  w.has_path = path.found;
  w.at = 0;
  if (!path.found) {
    w.path_failed_at = now;
    w.needs_path = true;
    w.corridor = {};
    w.cells.clear();
    return;
  }
  w.corridor = planning::make_corridor(*crowd.world.navmesh, path);
  w.cells = std::move(path.cells);
  // The first path of a leg is its shortest length, for path_length_ratio.
  const std::uint32_t id = agents.id[i].value;
  BehaviourAccumulator& behaviour = *crowd.ledger.behaviour;
  if (behaviour.wants_leg(id, w.next)) {
    const std::vector<Vec2> line = planning::string_pull(w.corridor, agents.radius[i]);
    behaviour.set_leg(id, w.next, length_until_within(line, agents.radius[i], [&](const Vec2& q) {
                        return target_distance(crowd.world, t, q);
                      }));
  }
}

}  // namespace throng::runtime::detail
