#include "throng/crowd/clearpath.hpp"

#include "clearpath_detail.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace throng::crowd {
namespace {

using clearpath::Piece;
using clearpath::PieceOptions;
using clearpath::VelocityLimits;

bool finite(const SelfAgent& a) {
  return a.position.allFinite() && a.velocity.allFinite() && std::isfinite(a.radius) && std::isfinite(a.max_speed) &&
         std::isfinite(a.max_acceleration);
}
bool finite(const Disc& d) { return d.position.allFinite() && d.velocity.allFinite() && std::isfinite(d.radius); }
bool finite(const Segment2& s) { return s.a.allFinite() && s.b.allFinite(); }

VelocityLimits limits_of(const SelfAgent& self, double dt) {
  VelocityLimits limits;
  limits.max_speed = std::max(self.max_speed, 0.0);
  limits.current = self.velocity;
  limits.max_change = std::max(self.max_acceleration, 0.0) * dt;
  // Only when the two discs meet; an agent already faster than it may be
  // slows down as fast as it can instead.
  limits.limit_change = self.velocity.norm() <= limits.max_speed + limits.max_change;
  return limits;
}

// Closest-to-preferred is a poor objective in a symmetric jam: when moving
// towards the goal is forbidden, standing still is always closest, so a
// ring of agents facing each other would stand forever. A blocked agent
// (less than a quarter of its preferred speed towards its goal) steps to
// the right instead; everyone sharing the rule turns a jam into a swirl.
Vec2 sidestep_if_blocked(std::span<const Piece> pieces, const VelocityLimits& limits, const Vec2& target,
                         const Vec2& chosen) {
  constexpr double kBlocked = 0.25;
  const double speed = target.norm();
  if (speed <= 0 || chosen.dot(target) >= kBlocked * speed * speed) return chosen;
  for (double degrees : {45.0, 90.0}) {
    const double a = -degrees * std::numbers::pi / 180;
    const Vec2 turned(target.x() * std::cos(a) - target.y() * std::sin(a),
                      target.x() * std::sin(a) + target.y() * std::cos(a));
    if (const auto v = clearpath::closest_allowed(pieces, limits, turned); v && v->dot(turned) >= kBlocked * speed * speed)
      return *v;
  }
  return chosen;
}

}  // namespace

LocalResult clearpath_velocity(const LocalProblem& problem, const AvoidanceParams& params, bool consistent_side) {
  const SelfAgent& self = problem.self;
  if (!finite(self) || !(params.dt > 0)) return {Vec2::Zero(), false, 0, 0};
  Vec2 target = self.preferred_velocity.allFinite() ? self.preferred_velocity : Vec2::Zero();

  thread_local std::vector<Disc> neighbours;
  thread_local std::vector<Segment2> walls;
  neighbours.clear();
  walls.clear();
  for (const Disc& d : problem.neighbours)
    if (finite(d)) neighbours.push_back(d);
  for (const Segment2& w : problem.walls)
    if (finite(w)) walls.push_back(w);

  // ClearPath-2 (§3.4): an agent that overlaps something wants to stand
  // still, so the smallest velocity that resolves the overlap is chosen.
  if (!consistent_side) {
    const bool colliding = std::any_of(neighbours.begin(), neighbours.end(),
                                       [&](const Disc& d) { return clearpath::overlaps(self, d); }) ||
                           std::any_of(walls.begin(), walls.end(),
                                       [&](const Segment2& w) { return clearpath::overlaps(self, w); });
    if (colliding) target = Vec2::Zero();
  }

  PieceOptions options;
  options.time_horizon = params.time_horizon > 0 ? params.time_horizon : params.dt;
  options.wall_time_horizon = params.wall_time_horizon > 0 ? params.wall_time_horizon : params.dt;
  options.dt = params.dt;
  options.consistent_side = consistent_side;
  options.margin = std::max(params.clearpath_margin, 0.0);
  VelocityLimits limits = limits_of(self, params.dt);

  thread_local std::vector<Piece> pieces;
  std::size_t active = neighbours.size();  // nearest first: dropping pops the farthest
  LocalResult result;
  for (;;) {
    pieces.clear();
    for (const Segment2& w : walls) pieces.push_back(clearpath::wall_piece(self, w, options));
    for (std::size_t i = 0; i < active; ++i) pieces.push_back(clearpath::agent_piece(self, neighbours[i], options));
    if (const auto v = clearpath::closest_allowed(pieces, limits, target)) {
      result.velocity = consistent_side ? sidestep_if_blocked(pieces, limits, target, *v) : *v;
      result.feasible = result.dropped == 0;
      return result;
    }
    // The guarantee must cover the whole step: ΔT never drops below dt.
    if (consistent_side && result.halvings < params.max_halvings && options.time_horizon / 2 >= params.dt) {
      // ClearPath-1 (§3.3): guarantee a shorter interval instead.
      options.time_horizon /= 2;
      options.wall_time_horizon /= 2;
      ++result.halvings;
    } else if (options.consistent_side) {
      options.consistent_side = false;  // keep the truncated cones, drop the side rule
    } else if (limits.limit_change) {
      limits.limit_change = false;  // an emergency stop beats a collision
    } else if (active > 0) {
      --active;  // §3.2: relax by dropping the farthest neighbour
      ++result.dropped;
    } else {
      break;
    }
  }
  // Walls alone leave nothing reachable: stop as well as possible.
  result.velocity = clearpath::clamp_to_limits(Vec2::Zero(), limits_of(self, params.dt));
  result.feasible = false;
  return result;
}

}  // namespace throng::crowd
