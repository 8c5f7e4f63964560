#include "systems.hpp"

#include <algorithm>
#include <set>

namespace throng::runtime::detail {
namespace {

// Every kReconsiderEvery seconds, each at its own moment, an agent that
// chose its exit as the nearest compares, over its candidates, the walking
// time plus the time to get through the queue (the agents heading there that
// are nearer to it than it would be, over the exit's recent flow, at least
// kMinExitFlow), and switches when another is kSwitchGain cheaper.
constexpr double kReconsiderEvery = 5.0;  // [s]
constexpr double kMinExitFlow = 1.0;      // [agents/s] before an exit has shown its flow
constexpr double kSwitchGain = 0.8;

bool heading_to_goal(const Walker& w) {
  return w.walking() && w.final_target() && w.target().goal >= 0 && w.cell != planning::kNoCell;
}

bool candidate(const ExitRule& rule, std::size_t goal) {
  return rule.candidates.empty() ||
         std::find(rule.candidates.begin(), rule.candidates.end(), goal) != rule.candidates.end();
}

// Per exit, the sorted remaining path lengths of everyone heading there: the
// queue an agent joins is those ahead of it, and a switch shows at once.
struct Queues {
  std::vector<std::vector<double>> ahead;
  double before(std::size_t goal, double distance) const {
    const auto& list = ahead[goal];
    return static_cast<double>(std::lower_bound(list.begin(), list.end(), distance) - list.begin());
  }
  void move(std::size_t from, double was, std::size_t to, double is) {
    ahead[from].erase(std::lower_bound(ahead[from].begin(), ahead[from].end(), was));
    ahead[to].insert(std::upper_bound(ahead[to].begin(), ahead[to].end(), is), is);
  }
};

}  // namespace

ExitChoiceSystem::ExitChoiceSystem(const CrowdState& crowd)
    : next_look_s_(kReconsiderEvery),
      exits_at_last_look_(crowd.world.goals.size(), 0),
      exit_flow_(crowd.world.goals.size(), kMinExitFlow) {
  const World& world = crowd.world;
  enabled_ = !world.open() && std::any_of(world.goals.begin(), world.goals.end(),
                                          [](const GoalSite& g) { return g.reconsider_when_congested; });
  if (!enabled_) return;
  // Fields of every exit someone may switch to, one per radius class, built
  // before the parallel loops read them.
  std::set<double> classes;
  for (const AgentToRelease& a : crowd.spec.agents) classes.insert(radius_class(a.params.radius));
  for (const double radius : classes)
    for (std::size_t e = 0; e < world.goals.size(); ++e)
      if (world.goals[e].kind == GoalKind::exit) crowd.fields.get(static_cast<std::int32_t>(e), radius);
}

// The flow each exit has shown lately, refreshed every kReconsiderEvery.
void ExitChoiceSystem::refresh_flows(const CrowdState& crowd) {
  const double now = crowd.time();
  if (now + 1e-9 < next_look_s_) return;
  const double span = now - (next_look_s_ - kReconsiderEvery);
  next_look_s_ = now + kReconsiderEvery;
  const std::vector<std::size_t>& finished = crowd.ledger.finished_at_goal;
  for (std::size_t g = 0; g < finished.size(); ++g) {
    exit_flow_[g] = span > 0 ? std::max(kMinExitFlow, static_cast<double>(finished[g] - exits_at_last_look_[g]) / span)
                             : kMinExitFlow;
    exits_at_last_look_[g] = finished[g];
  }
}

// Each agent decides once every kReconsiderEvery, at its own moment (its id
// sets the phase): a crowd deciding all at once, from one snapshot, swings
// from one exit to the other as a herd.
std::vector<std::size_t> ExitChoiceSystem::deciding(const CrowdState& crowd) const {
  const auto period = static_cast<std::uint64_t>(std::lround(kReconsiderEvery / crowd.dt()));
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < crowd.walkers.size(); ++i) {
    const Walker& w = crowd.walkers[i];
    if (!heading_to_goal(w) || !crowd.spec.spawners[w.spawner].nearest ||
        !crowd.world.goals[static_cast<std::size_t>(w.target().goal)].reconsider_when_congested)
      continue;
    if ((crowd.agents.id[i].value + crowd.steps) % period == 0 && crowd.time() >= kReconsiderEvery) out.push_back(i);
  }
  return out;
}

void ExitChoiceSystem::run(CrowdState& crowd) {
  if (!enabled_) return;
  refresh_flows(crowd);
  const std::vector<std::size_t> agents = deciding(crowd);
  if (agents.empty()) return;
  const World& world = crowd.world;
  std::vector<double> remaining(crowd.walkers.size(), 0);
  tbb::parallel_for(std::size_t{0}, crowd.walkers.size(), [&](std::size_t i) {
    const Walker& w = crowd.walkers[i];
    if (heading_to_goal(w))
      remaining[i] = crowd.fields.get(w.target().goal, crowd.agents.radius[i])
                         .distance_from(Vec2(crowd.agents.px[i], crowd.agents.py[i]), w.cell);
  });
  Queues queues{std::vector<std::vector<double>>(world.goals.size())};
  for (std::size_t i = 0; i < crowd.walkers.size(); ++i)
    if (heading_to_goal(crowd.walkers[i]))
      queues.ahead[static_cast<std::size_t>(crowd.walkers[i].target().goal)].push_back(remaining[i]);
  for (auto& list : queues.ahead) std::sort(list.begin(), list.end());
  // In slot order, one after the other: deterministic, and each sees the
  // choices made before it.
  for (const std::size_t i : agents) {
    Walker& w = crowd.walkers[i];
    const Vec2 p(crowd.agents.px[i], crowd.agents.py[i]);
    const double speed = std::max(0.1, crowd.agents.preferred_speed[i]);
    const auto current = static_cast<std::size_t>(w.target().goal);
    const double here = remaining[i];
    const double now_cost = here / speed + queues.before(current, here) / exit_flow_[current];
    std::size_t best = current;
    double best_cost = now_cost, best_walk = here;
    for (std::size_t g = 0; g < world.goals.size(); ++g) {
      if (g == current || world.goals[g].kind != GoalKind::exit || !candidate(crowd.spec.spawners[w.spawner], g)) continue;
      const double walk = crowd.fields.get(static_cast<std::int32_t>(g), crowd.agents.radius[i]).distance_from(p, w.cell);
      const double c = walk / speed + queues.before(g, walk) / exit_flow_[g];
      if (c < best_cost) best_cost = c, best = g, best_walk = walk;
    }
    if (best == current || !(best_cost < kSwitchGain * now_cost)) continue;
    queues.move(current, here, best, best_walk);
    w.targets.back() = {world.goals[best].target, static_cast<std::int32_t>(best), world.goals[best].cell};
    w.needs_path = true;
    w.path_failed_at = -INFINITY;
  }
}

}  // namespace throng::runtime::detail
