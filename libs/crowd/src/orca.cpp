#include "throng/crowd/orca.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>
#include <vector>

namespace throng::crowd {
namespace {

// Lengths below this are treated as zero: no direction is derived from them [m, m/s].
constexpr double kTinyLength = 1e-10;
// |sin| of the angle below which two LP lines count as parallel.
constexpr double kParallelSine = 1e-12;

// A directed line of the linear programs; admissible velocities lie on its left.
struct OrcaLine {
  Vec2 point;
  Vec2 direction;  // unit
};

// The line bounding {v : normal·v >= offset} (normal unit).
OrcaLine half_plane(const Vec2& normal, double offset) { return {offset * normal, Vec2(normal.y(), -normal.x())}; }

// How far v lies outside the line's half-plane (negative inside).
double violation(const OrcaLine& line, const Vec2& v) { return cross(line.direction, line.point - v); }

bool is_tiny(const Vec2& v) { return v.squaredNorm() <= kTinyLength * kTinyLength; }

double positive_or(double value, double fallback) { return std::isfinite(value) && value > 0 ? value : fallback; }

bool finite(const SelfAgent& a) {
  return a.position.allFinite() && a.velocity.allFinite() && a.preferred_velocity.allFinite() &&
         std::isfinite(a.radius) && std::isfinite(a.max_speed) && std::isfinite(a.max_acceleration);
}

bool finite(const Disc& d) { return d.position.allFinite() && d.velocity.allFinite() && std::isfinite(d.radius); }

bool finite(const Segment2& s) { return s.a.allFinite() && s.b.allFinite(); }

// ---------------------------------------------------------------------------
// Truncated velocity obstacles.
//
// The capsule C = [a, b] ⊕ disc(r), positions relative to the agent, which is
// outside it. Its velocity obstacle over horizon τ is V = ∪_{s ≥ 1/τ} s·C: the
// velocities that reach C within τ. V is convex, with support function
//   h_V(n) = (max(n·a, n·b) + r) / τ   where max(n·a, n·b) + r ≤ 0,
// unbounded for other n. For any velocity v, the normal minimising
// h_V(n) − n·v gives the ORCA half-plane: when v is outside V it is the
// tangent at v's projection onto V, when v is inside V the tangent at the
// nearest boundary point. The minimum lies at an end of the admissible arc of
// normals (a leg of the cone), at the nearest point of a cut-off end disc, or
// where the two discs' terms cross (the flat sides), so these few candidates
// are exact. A disc neighbour is the capsule with a = b.

struct Support {
  Vec2 normal;    // unit, pointing out of V
  double offset;  // V ⊂ {x : normal·x ≤ offset}
};

double capsule_excess(const Vec2& n, const Vec2& a, const Vec2& b, double r) {
  return std::max(n.dot(a), n.dot(b)) + r;
}

// The normals n with n·p ≤ −r (|p| > r) form an arc around −p̂ whose ends
// are the outward normals of the two tangent legs.
struct LegNormals {
  Vec2 left;
  Vec2 right;
};

LegNormals leg_normals(const Vec2& p, double r) {
  const double distance = p.norm();
  const Vec2 away = -p / distance;
  const double cos_half = r / distance;
  const double sin_half = std::sqrt(std::max(0.0, 1 - cos_half * cos_half));
  return {cos_half * away - sin_half * perp(away), cos_half * away + sin_half * perp(away)};
}

Support nearest_support(const Vec2& a, const Vec2& b, double r, double horizon, const Vec2& v) {
  const auto excess = [&](const Vec2& n) { return capsule_excess(n, a, b, r); };
  // The capsule's arc is the intersection of the two discs' arcs: each end
  // is the one of the two candidates that lies inside the other arc.
  const LegNormals at_a = leg_normals(a, r);
  const LegNormals at_b = leg_normals(b, r);
  const Vec2 right = excess(at_a.right) <= excess(at_b.right) ? at_a.right : at_b.right;
  const Vec2 left = excess(at_a.left) <= excess(at_b.left) ? at_a.left : at_b.left;

  // Right leg first: exact ties (head-on) then pass on the right, as RVO2.
  Support best{right, 0};
  double best_gap = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Vec2& n, bool on_arc) {
    const double e = excess(n);
    if (!on_arc && e > 0) return;
    const double offset = std::min(e, 0.0) / horizon;
    const double gap = offset - n.dot(v);
    if (gap < best_gap) {
      best_gap = gap;
      best = {n, offset};
    }
  };
  consider(right, true);
  consider(left, true);
  for (const Vec2& centre : {Vec2(a / horizon), Vec2(b / horizon)})
    if (!is_tiny(v - centre)) consider((v - centre).normalized(), false);
  if (!is_tiny(b - a)) {
    const Vec2 side = perp(b - a).normalized();
    consider(side, false);
    consider(-side, false);
  }
  return best;
}

// ---------------------------------------------------------------------------
// Half-planes.

// Deterministic escape for two agents at one point with one velocity: the
// neighbour's own call reverses it whenever anything tells them apart.
Vec2 escape_direction(const SelfAgent& self, const Disc& other) {
  const auto key_self = std::tuple(self.velocity.x(), self.velocity.y(), self.radius);
  const auto key_other = std::tuple(other.velocity.x(), other.velocity.y(), other.radius);
  return key_self < key_other ? Vec2(-1, 0) : Vec2(1, 0);
}

// Reciprocal: the agent takes half of the change u that takes the relative
// velocity out of the obstacle, the neighbour is expected to take the other half.
OrcaLine agent_line(const SelfAgent& self, const Disc& other, const AvoidanceParams& params) {
  const Vec2 relative_position = other.position - self.position;
  const Vec2 relative_velocity = self.velocity - other.velocity;
  const double combined_radius = std::max(self.radius, 0.0) + std::max(other.radius, 0.0);
  const double horizon = positive_or(params.time_horizon, AvoidanceParams{}.time_horizon);
  const double dt = positive_or(params.dt, AvoidanceParams{}.dt);

  if (relative_position.norm() > combined_radius && !is_tiny(relative_position)) {
    const Support s =
        nearest_support(relative_position, relative_position, combined_radius, horizon, relative_velocity);
    const double change = s.offset - s.normal.dot(relative_velocity);  // |u|, signed along the normal
    return half_plane(s.normal, s.normal.dot(self.velocity) + change / 2);
  }
  // Already overlapping: leave the overlap within one step (the cut-off disc
  // of horizon dt), as RVO2.
  const Vec2 w = relative_velocity - relative_position / dt;
  Vec2 normal;
  if (!is_tiny(w))
    normal = w.normalized();
  else if (!is_tiny(relative_position))
    normal = -relative_position.normalized();
  else
    normal = escape_direction(self, other);
  const double change = combined_radius / dt - w.dot(normal);
  return half_plane(normal, normal.dot(self.velocity) + change / 2);
}

// Non-reciprocal: a wall does not move, the agent takes all of the change.
OrcaLine wall_line(const SelfAgent& self, const Segment2& wall, const AvoidanceParams& params) {
  const double radius = std::max(self.radius, 0.0);
  const Vec2 from_wall = self.position - wall.closest_point(self.position);
  const double distance = from_wall.norm();

  if (distance > radius && !is_tiny(from_wall)) {
    const double horizon = positive_or(params.wall_time_horizon, AvoidanceParams{}.wall_time_horizon);
    const Support s = nearest_support(wall.a - self.position, wall.b - self.position, radius, horizon, self.velocity);
    return half_plane(s.normal, s.offset);
  }
  // Within its radius of the wall: move out within one step. On the wall
  // itself, leave by the segment's left side (deterministic).
  const double dt = positive_or(params.dt, AvoidanceParams{}.dt);
  Vec2 normal;
  if (!is_tiny(from_wall))
    normal = from_wall / distance;
  else if (!is_tiny(wall.direction()))
    normal = perp(wall.direction()).normalized();
  else
    normal = Vec2(1, 0);
  return half_plane(normal, (radius - distance) / dt);
}

// ---------------------------------------------------------------------------
// Linear programs (2D incremental, then 3D least penetration), in the
// fixed order of `lines`.

// The velocity on line `index`, inside the speed circle and every earlier
// line, closest to `target` (or, with `along_target`, furthest along the unit
// vector `target`). False, result untouched, when no such velocity exists.
bool solve_on_line(std::span<const OrcaLine> lines, std::size_t index, double max_speed, const Vec2& target,
                   bool along_target, Vec2& result) {
  const OrcaLine& line = lines[index];
  const double along = line.point.dot(line.direction);
  const double discriminant = along * along + max_speed * max_speed - line.point.squaredNorm();
  if (discriminant < 0) return false;  // the line misses the speed circle
  const double half_chord = std::sqrt(discriminant);
  double t_min = -along - half_chord;
  double t_max = -along + half_chord;

  for (std::size_t i = 0; i < index; ++i) {
    const double denominator = cross(line.direction, lines[i].direction);
    const double numerator = cross(lines[i].direction, line.point - lines[i].point);
    if (std::abs(denominator) <= kParallelSine) {
      if (numerator < 0) return false;  // parallel, and this line lies wholly outside line i
      continue;
    }
    const double t = numerator / denominator;
    if (denominator > 0)
      t_max = std::min(t_max, t);
    else
      t_min = std::max(t_min, t);
    if (t_min > t_max) return false;
  }

  double t;
  if (along_target)
    t = target.dot(line.direction) > 0 ? t_max : t_min;
  else
    t = std::clamp(line.direction.dot(target - line.point), t_min, t_max);
  result = line.point + t * line.direction;
  return true;
}

// Returns how many leading lines the result satisfies (lines.size() when all):
// on failure, result is the optimum of the lines before the failing one.
std::size_t solve_2d(std::span<const OrcaLine> lines, double max_speed, const Vec2& target, bool along_target,
                     Vec2& result) {
  if (along_target)
    result = target * max_speed;
  else if (target.squaredNorm() > max_speed * max_speed)
    result = target.normalized() * max_speed;
  else
    result = target;

  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (violation(lines[i], result) <= 0) continue;
    const Vec2 previous = result;
    if (!solve_on_line(lines, i, max_speed, target, along_target, result)) {
      result = previous;
      return i;
    }
  }
  return lines.size();
}

// Lines [0, hard_count) stay hard; over the others, minimise the largest
// violation (the 3D program, solved as a 2D one on each line's bisectors).
// `result` must satisfy lines before `begin`.
void solve_least_penetration(std::span<const OrcaLine> lines, std::size_t hard_count, std::size_t begin,
                             double max_speed, Vec2& result) {
  double worst = 0;
  std::vector<OrcaLine> projected;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    if (violation(lines[i], result) <= worst) continue;
    projected.assign(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(hard_count));
    for (std::size_t j = hard_count; j < i; ++j) {
      OrcaLine bisector;
      const double determinant = cross(lines[i].direction, lines[j].direction);
      if (std::abs(determinant) <= kParallelSine) {
        if (lines[i].direction.dot(lines[j].direction) > 0) continue;  // same direction: j adds nothing
        bisector.point = (lines[i].point + lines[j].point) / 2;
      } else {
        bisector.point = lines[i].point + (cross(lines[j].direction, lines[i].point - lines[j].point) / determinant) *
                                              lines[i].direction;
      }
      bisector.direction = (lines[j].direction - lines[i].direction).normalized();
      projected.push_back(bisector);
    }
    const Vec2 previous = result;
    // Furthest into line i's side, all equal-violation bisectors respected.
    if (solve_2d(projected, max_speed, perp(lines[i].direction), true, result) < projected.size())
      result = previous;  // only by rounding: keep the best so far
    worst = violation(lines[i], result);
  }
}

Vec2 clamp_speed(const Vec2& v, double max_speed) {
  if (!v.allFinite()) return Vec2::Zero();
  const double speed = v.norm();
  return speed > max_speed ? Vec2(v * (max_speed / speed)) : v;
}

}  // namespace

LocalResult orca_velocity(const LocalProblem& problem, const AvoidanceParams& params) {
  const SelfAgent& self = problem.self;
  if (!finite(self)) return {Vec2::Zero(), false, 0, 0};
  const double max_speed = std::max(self.max_speed, 0.0);

  // Walls first, then agents nearest first: the fixed order of the programs.
  std::vector<OrcaLine> lines;
  lines.reserve(problem.walls.size() + problem.neighbours.size());
  for (const Segment2& wall : problem.walls)
    if (finite(wall)) lines.push_back(wall_line(self, wall, params));
  const std::size_t wall_count = lines.size();
  for (const Disc& other : problem.neighbours)
    if (finite(other)) lines.push_back(agent_line(self, other, params));

  Vec2 velocity;
  const std::size_t satisfied = solve_2d(lines, max_speed, self.preferred_velocity, false, velocity);
  const bool feasible = satisfied == lines.size();
  if (!feasible) {
    if (satisfied < wall_count)  // the walls alone conflict: least wall penetration, agents ignored
      solve_least_penetration(std::span(lines).first(wall_count), 0, satisfied, max_speed, velocity);
    else
      solve_least_penetration(lines, wall_count, satisfied, max_speed, velocity);
  }
  return {clamp_speed(velocity, max_speed), feasible, 0, 0};
}

}  // namespace throng::crowd
