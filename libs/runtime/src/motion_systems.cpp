#include "systems.hpp"

#include <array>

namespace throng::runtime::detail {
namespace {

constexpr double kProgressDistance = 1.0;      // [m] moving this far from where it last progressed is progress
constexpr std::size_t kCorridorLookahead = 8;  // cells ahead (and 2 behind) in which an agent stays on its corridor
// Progress along the preferred velocity below this share of it counts as
// blocked (PreferredVelocitySystem's detours).
constexpr double kBlockedSpeedShare = 0.25;

}  // namespace

double straight_leg(const World& world, const Vec2& from, const Target& t, double radius) {
  const std::array<Vec2, 2> line{from, t.point};
  return length_until_within(line, radius, [&](const Vec2& q) { return target_distance(world, t, q); });
}

void IntegrationSystem::run(CrowdState& crowd) const {
  crowd::AgentState& agents = crowd.agents;
  const double dt = crowd.dt();
  for_each_slot(agents.size(), [&](std::size_t i) {
    const Vec2& v = crowd.step.new_velocity[i];
    agents.px[i] += v.x() * dt;
    agents.py[i] += v.y() * dt;
    agents.vx[i] = v.x();
    agents.vy[i] = v.y();
    Walker& w = crowd.walkers[i];
    if (!w.walking()) return;
    if (!crowd.world.open()) relocate(crowd.world, w, Vec2(agents.px[i], agents.py[i]));
    // Progress along the preferred velocity, not speed: two agents that
    // keep backing away from each other in an aisle are blocked too.
    const Vec2 pref(agents.pref_vx[i], agents.pref_vy[i]);
    if (v.dot(pref) < kBlockedSpeedShare * pref.squaredNorm())
      w.blocked_s += dt;
    else
      w.blocked_s = 0;
  });
}

// The cell under the agent, and where it is along its corridor; an agent
// that left its corridor asks for a new one.
void IntegrationSystem::relocate(const World& world, Walker& w, const Vec2& p) {
  const std::uint32_t cell = w.cell == planning::kNoCell ? world.locator->locate(Vec3(p.x(), p.y(), world.floor_z))
                                                         : world.locator->locate_from(p, w.cell);
  if (cell == planning::kNoCell || cell == w.cell) return;  // pressed against a wall edge: keep the last cell
  w.cell = cell;
  if (!w.has_path) return;
  const std::size_t ahead_end = std::min(w.cells.size(), w.at + 1 + kCorridorLookahead);
  for (std::size_t k = w.at + 1; k < ahead_end; ++k)
    if (w.cells[k] == cell) {
      w.at = k;
      return;
    }
  for (std::size_t k = w.at; k-- > 0 && k + 2 >= w.at;)
    if (w.cells[k] == cell) {
      w.at = k;
      return;
    }
  w.needs_path = true;
}

void GoalSystem::run(CrowdState& crowd) const {
  const crowd::AgentState& agents = crowd.agents;
  StepBuffers& step = crowd.step;
  step.reached.assign(agents.size(), 0);
  step.progressed.assign(agents.size(), 0);
  for_each_slot(agents.size(), [&](std::size_t i) {
    Walker& w = crowd.walkers[i];
    if (!w.walking()) return;
    const Vec2 p(agents.px[i], agents.py[i]);
    while (w.next < w.targets.size() && reached(crowd.world, w.target(), p, agents.radius[i])) {
      step.progressed[i] = 1;
      if (w.final_target()) {
        step.reached[i] = 1;
        break;
      }
      ++w.next;
      w.needs_path = true;
      w.path_failed_at = -INFINITY;
    }
    if (crowd.world.open() && step.progressed[i] && !step.reached[i])
      crowd.ledger.behaviour->set_leg(agents.id[i].value, w.next, straight_leg(crowd.world, p, w.target(), agents.radius[i]));
  });
  step.finished.clear();
  for (std::size_t i = 0; i < step.reached.size(); ++i)
    if (step.reached[i]) step.finished.push_back(static_cast<std::uint32_t>(i));
}

void StuckSystem::run(CrowdState& crowd) const {
  const crowd::AgentState& agents = crowd.agents;
  const double now = crowd.time() + crowd.dt();  // the end of this step
  const double stuck_after = crowd.parameters().stuck_after_s;
  for_each_slot(agents.size(), [&](std::size_t i) {
    Walker& w = crowd.walkers[i];
    if (!w.walking()) return;
    const Vec2 p(agents.px[i], agents.py[i]);
    if (crowd.step.progressed[i] || (p - w.anchor).norm() >= kProgressDistance) {
      w.anchor = p;
      w.anchor_time = now;
      w.stuck = false;
    } else if (now - w.anchor_time >= stuck_after) {
      w.stuck = true;
    }
  });
}

}  // namespace throng::runtime::detail
