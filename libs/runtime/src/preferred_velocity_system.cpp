#include "systems.hpp"

#include "throng/crowd/density_speed.hpp"
#include "throng/crowd/keep_right.hpp"
#include "throng/planning/steering.hpp"

#include <numbers>

namespace throng::runtime::detail {
namespace {

constexpr double kPerturbation = 1e-4;    // [m/s] breaks exact symmetries (as RVO2's benchmarks do)
constexpr double kSteeringSlack = 0.01;   // [m] beyond radius and the local model's wall margin
// Gridlock breaking: an agent that has made less progress than a share of
// its preferred velocity for kBlockedFor seconds (IntegrationSystem) walks a
// random heading within ±kDetourAngle of its preferred one for kDetourFor
// seconds. Dense jams at doors (agents pressed together on all sides, each
// allowed only to stand) otherwise never dissolve.
constexpr double kBlockedFor = 1.0;  // [s]
constexpr double kDetourFor = 1.0;   // [s]
constexpr double kDetourAngle = std::numbers::pi;  // any heading: stepping back is what frees a clogged door

Vec2 rotated(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

// Steered with the clearance the local model keeps from walls, so that the
// heading never asks for what the model forbids, except through a passage
// too narrow for it (seat rows), which is walked at its middle.
Vec2 PreferredVelocitySystem::heading(const CrowdState& crowd, std::size_t i) const {
  const Walker& w = crowd.walkers[i];
  const double radius = crowd.agents.radius[i];
  const Vec2 p(crowd.agents.px[i], crowd.agents.py[i]);
  double steering_radius = radius + wall_margin_ + kSteeringSlack;
  if (w.has_path && w.at < w.corridor.portals.size()) {
    const planning::CorridorPortal& next = w.corridor.portals[w.at];
    steering_radius = std::min(steering_radius, std::max(radius, (next.left - next.right).norm() / 2));
  }
  if (w.has_path && w.at + 1 < w.cells.size())
    return planning::corner_aware_direction(w.corridor, w.at, crowd.world.boundaries.corners_of(w.cell), p,
                                            steering_radius, w.min_angle_rad);
  if (w.has_path) return planning::final_approach(w.corridor, w.cells.size() == 1, p, steering_radius);
  return Vec2::Zero();
}

void PreferredVelocitySystem::walk(CrowdState& crowd, std::size_t i) const {
  crowd::AgentState& agents = crowd.agents;
  Walker& w = crowd.walkers[i];
  if (!w.walking()) {
    agents.pref_vx[i] = agents.pref_vy[i] = 0;
    return;
  }
  const double now = crowd.time();
  const Target& t = w.target();
  const Vec2 p(agents.px[i], agents.py[i]);
  Vec2 direction = heading(crowd, i);
  const Vec2 to_target = t.point - p;
  const double distance = to_target.norm();
  if (direction.squaredNorm() == 0 && distance > 0) direction = to_target / distance;
  double speed = agents.preferred_speed[i];
  // A point goal is walked up to, not through; a goal area is entered at speed.
  if (t.goal < 0 && w.final_target()) speed = std::min(speed, distance / crowd.dt());
  if (w.detour_until < now && w.blocked_s >= kBlockedFor) {
    w.detour_until = now + kDetourFor;
    w.detour_angle = w.perturbation.uniform(-kDetourAngle, kDetourAngle);
    w.blocked_s = 0;
  }
  if (w.detour_until >= now) direction = rotated(direction, w.detour_angle);
  Vec2 v = direction * speed;
  const double angle = w.perturbation.uniform(0, 2 * std::numbers::pi);
  v += w.perturbation.uniform(0, kPerturbation) * Vec2(std::cos(angle), std::sin(angle));
  agents.pref_vx[i] = v.x();
  agents.pref_vy[i] = v.y();
}

// (goal − p)·min(1, v_pref/|goal − p|) plus ≤ kPerturbation in a random
// direction; an arrived agent settles on the goal point itself rather than
// wherever it touched the goal, so the neighbouring goals stay free.
void PreferredVelocitySystem::benchmark(CrowdState& crowd, std::size_t i) {
  crowd::AgentState& agents = crowd.agents;
  Walker& w = crowd.walkers[i];
  const Vec2 to_goal = w.target().point - Vec2(agents.px[i], agents.py[i]);
  const double distance = to_goal.norm();
  if (!w.walking()) {
    const double speed = std::min(agents.preferred_speed[i], distance / crowd.dt());  // no overshoot
    const Vec2 settle = distance > 0 ? Vec2(to_goal * (speed / distance)) : Vec2(0, 0);
    agents.pref_vx[i] = settle.x();
    agents.pref_vy[i] = settle.y();
    return;
  }
  Vec2 v = distance > 0 ? Vec2(to_goal * std::min(1.0, agents.preferred_speed[i] / distance)) : Vec2(0, 0);
  const double angle = w.perturbation.uniform(0, 2 * std::numbers::pi);
  const double size = w.perturbation.uniform(0, kPerturbation);
  v += size * Vec2(std::cos(angle), std::sin(angle));
  agents.pref_vx[i] = v.x();
  agents.pref_vy[i] = v.y();
}

void PreferredVelocitySystem::run(CrowdState& crowd) const {
  if (crowd.parameters().preferred_velocity == PreferredVelocityRule::benchmark) {
    for_each_slot(crowd.agents.size(), [&](std::size_t i) { benchmark(crowd, i); });
  } else {
    for_each_slot(crowd.agents.size(), [&](std::size_t i) { walk(crowd, i); });
  }
  if (crowd.parameters().keep_right) crowd::apply_keep_right(crowd.agents);
  if (crowd.parameters().density_speed) crowd::apply_density_speed(crowd.agents);
}

}  // namespace throng::runtime::detail
