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

// A blocked agent makes less than this fraction of its preferred speed
// towards its goal (see AgentSolver::answer_search).
constexpr double kBlocked = 0.25;
// [m] keeps walls right at the reach (rounding must not drop a relevant one).
constexpr double kWallSlack = 1e-6;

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

// `target` turned clockwise (to the right) by `degrees`.
Vec2 turned_right(const Vec2& target, double degrees) {
  const double a = -degrees * std::numbers::pi / 180;
  return {target.x() * std::cos(a) - target.y() * std::sin(a), target.x() * std::sin(a) + target.y() * std::cos(a)};
}

}  // namespace

namespace clearpath {

bool AgentSolver::start(const LocalProblem& problem, const AvoidanceParams& params, bool consistent_side) {
  self_ = problem.self;
  consistent_side_ = consistent_side;
  result_ = {};
  stage_ = Stage::done;
  if (!finite(self_) || !(params.dt > 0)) {
    result_ = {Vec2::Zero(), false, 0, 0};
    return false;
  }
  dt_ = params.dt;
  max_halvings_ = params.max_halvings;
  target_ = self_.preferred_velocity.allFinite() ? self_.preferred_velocity : Vec2::Zero();

  neighbours_.clear();
  walls_.clear();
  for (const Disc& d : problem.neighbours)
    if (finite(d)) neighbours_.push_back(d);
  for (const Segment2& w : problem.walls)
    if (finite(w)) walls_.push_back(w);

  // ClearPath-2 (§3.4): an agent that overlaps something wants to stand
  // still, so the smallest velocity that resolves the overlap is chosen.
  if (!consistent_side) {
    const bool colliding = std::any_of(neighbours_.begin(), neighbours_.end(),
                                       [&](const Disc& d) { return overlaps(self_, d); }) ||
                           std::any_of(walls_.begin(), walls_.end(), [&](const Segment2& w) { return overlaps(self_, w); });
    if (colliding) target_ = Vec2::Zero();
  }

  options_.time_horizon = params.time_horizon > 0 ? params.time_horizon : params.dt;
  options_.wall_time_horizon = params.wall_time_horizon > 0 ? params.wall_time_horizon : params.dt;
  options_.dt = params.dt;
  options_.consistent_side = consistent_side;
  options_.margin = std::max(params.clearpath_margin, 0.0);
  options_.wall_margin = std::max(params.clearpath_wall_margin, 0.0);
  limits_ = limits_of(self_, params.dt);
  active_ = neighbours_.size();
  build_pieces();
  query_ = target_;
  stage_ = Stage::search;
  return true;
}

// Walls first, then the neighbours nearest first (the line indices, and so
// the tie-breaks, follow this order); dropped neighbours are the farthest.
// A piece that misses every reachable velocity cannot hold the answer,
// which is always reachable: it is left out (in crowds behind walls most
// are, and the search costs the square of the pieces).
void AgentSolver::build_pieces() {
  pieces_.clear();
  const auto keep = [&](const Piece& piece) {
    if (!misses_reachable(piece)) pieces_.push_back(piece);
  };
  // A wall farther than the agent can get within the wall horizon at the
  // fastest reachable speed forbids nothing reachable: skip building it.
  const double fastest = limits_.limit_change ? std::min(limits_.max_speed, limits_.current.norm() + limits_.max_change)
                                              : limits_.max_speed;
  const double reach =
      std::max(self_.radius, 0.0) + options_.wall_margin + fastest * options_.wall_time_horizon + kWallSlack;
  for (const Segment2& w : walls_)
    if (w.distance(self_.position) <= reach) keep(wall_piece(self_, w, options_));
  for (std::size_t i = 0; i < active_; ++i) keep(agent_piece(self_, neighbours_[i], options_));
}

// Some half-plane of the piece leaves out a disc holding every reachable
// velocity: the speed disc, or (when the acceleration limits) the disc of
// velocities within one step's change of the current one.
bool AgentSolver::misses_reachable(const Piece& piece) const {
  const auto outside = [&](const Vec2& centre, double radius) {
    for (int k = 0; k < piece.count; ++k) {
      const HalfPlane& h = piece.planes[k];
      if ((centre - h.point).dot(h.normal) + radius < -2 * kMargin) return true;  // normals are unit
    }
    return false;
  };
  return outside(Vec2::Zero(), limits_.max_speed) || (limits_.limit_change && outside(limits_.current, limits_.max_change));
}

void AgentSolver::answer(const std::optional<Vec2>& velocity) {
  switch (stage_) {
    case Stage::search: answer_search(velocity); return;
    case Stage::sidestep_45:
    case Stage::sidestep_90: answer_sidestep(velocity); return;
    case Stage::done: return;
  }
}

void AgentSolver::finish(const Vec2& velocity) {
  result_.velocity = velocity;
  result_.feasible = result_.dropped == 0;
  stage_ = Stage::done;
}

void AgentSolver::answer_search(const std::optional<Vec2>& velocity) {
  if (!velocity) {
    relax();
    return;
  }
  // Closest-to-preferred is a poor objective in a symmetric jam: when moving
  // towards the goal is forbidden, standing still is always closest, so a
  // ring of agents facing each other would stand forever. A blocked
  // ClearPath-1 agent (less than a quarter of its preferred speed towards
  // its goal) steps to the right instead, 45° then 90°; everyone sharing
  // the rule turns a jam into a swirl.
  const double speed = target_.norm();
  if (!consistent_side_ || speed <= 0 || velocity->dot(target_) >= kBlocked * speed * speed) {
    finish(*velocity);
    return;
  }
  chosen_ = *velocity;
  stage_ = Stage::sidestep_45;
  query_ = turned_right(target_, 45.0);
}

void AgentSolver::answer_sidestep(const std::optional<Vec2>& velocity) {
  const double speed = target_.norm();
  if (velocity && velocity->dot(query_) >= kBlocked * speed * speed) {
    finish(*velocity);
  } else if (stage_ == Stage::sidestep_45) {
    stage_ = Stage::sidestep_90;
    query_ = turned_right(target_, 90.0);
  } else {
    finish(chosen_);
  }
}

// Nothing reachable is allowed: relax one constraint and search again.
void AgentSolver::relax() {
  // The guarantee must cover the whole step: ΔT never drops below dt.
  if (consistent_side_ && result_.halvings < max_halvings_ && options_.time_horizon / 2 >= dt_) {
    // ClearPath-1 (§3.3): guarantee a shorter interval instead.
    options_.time_horizon /= 2;
    options_.wall_time_horizon /= 2;
    ++result_.halvings;
  } else if (options_.consistent_side) {
    options_.consistent_side = false;  // keep the truncated cones, drop the side rule
  } else if (limits_.limit_change) {
    limits_.limit_change = false;  // an emergency stop beats a collision
  } else if (active_ > 0) {
    --active_;  // §3.2: relax by dropping the farthest neighbour
    ++result_.dropped;
  } else {
    // Walls alone leave nothing reachable: stop as well as possible.
    result_.velocity = clamp_to_limits(Vec2::Zero(), limits_of(self_, dt_));
    result_.feasible = false;
    stage_ = Stage::done;
    return;
  }
  build_pieces();
}

}  // namespace clearpath

LocalResult clearpath_velocity(const LocalProblem& problem, const AvoidanceParams& params, bool consistent_side) {
  thread_local clearpath::AgentSolver solver;  // keeps its buffers' capacity
  solver.start(problem, params, consistent_side);
  while (!solver.done()) solver.answer(clearpath::closest_allowed(solver.pieces(), solver.limits(), solver.query()));
  return solver.result();
}

}  // namespace throng::crowd
