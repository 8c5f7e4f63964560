// The forbidden velocity regions of ClearPath (Guy et al. 2009, §3.2),
// in the notation of docs/avoidance.md ("ClearPath as built").

#include "clearpath_detail.hpp"

#include <algorithm>
#include <cmath>

namespace throng::crowd::clearpath {
namespace {

// Below this distance [m] two centres count as coincident.
constexpr double kCoincident = 1e-12;

Vec2 rotate(const Vec2& v, double cos_a, double sin_a) {
  return {v.x() * cos_a - v.y() * sin_a, v.x() * sin_a + v.y() * cos_a};
}

// Inward normals of the cone sides: the cone lies clockwise of its left
// side and counter-clockwise of its right side.
Vec2 left_side_normal(const Vec2& left) { return {left.y(), -left.x()}; }
Vec2 right_side_normal(const Vec2& right) { return {-right.y(), right.x()}; }

// Direction from the agent towards a neighbour at (nearly) the same point:
// away from the relative velocity if there is one, else a fixed axis (two
// agents identical in position and velocity cannot be told apart).
Vec2 coincident_direction(const Vec2& relative_velocity) {
  const double speed = relative_velocity.norm();
  return speed > kCoincident ? Vec2(relative_velocity / speed) : Vec2::UnitX();
}

// Leave an overlap of depth `depth` within one step: the velocity's
// component towards the obstacle must be at most −depth/(share·dt), capped
// at what the agent can do (a deep overlap is left over several steps).
Piece overlap_piece(const Vec2& apex, const Vec2& towards, double depth, double share, double dt, double max_speed) {
  Piece piece;
  piece.count = 1;
  const double escape = std::min(depth / (share * dt), std::max(max_speed, 0.0) / share);
  piece.planes[0] = {apex - towards * escape, towards};
  return piece;
}

}  // namespace

bool overlaps(const SelfAgent& self, const Disc& other) {
  return (other.position - self.position).norm() <= std::max(self.radius, 0.0) + std::max(other.radius, 0.0);
}

bool overlaps(const SelfAgent& self, const Segment2& wall) {
  const Vec2 d = wall.b - wall.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((self.position - wall.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (wall.a + t * d - self.position).norm() <= std::max(self.radius, 0.0);
}

Piece agent_piece(const SelfAgent& self, const Disc& other, const PieceOptions& options) {
  const Vec2 p = other.position - self.position;
  const double d = p.norm();
  const double R = std::max(self.radius, 0.0) + std::max(other.radius, 0.0) + options.margin;
  const Vec2 apex = (self.velocity + other.velocity) / 2;
  const Vec2 relative = self.velocity - other.velocity;

  if (d <= R) {
    // Already overlapping (ClearPath-2's collision resolution; ClearPath-1
    // uses it too as a safety net): each agent takes half of the escape.
    // Inside the comfort margin only approaching is forbidden: demanding an
    // escape there too would leave no velocity at all to agents pressed
    // together in a queue, and the whole queue would stand.
    const Vec2 u = d > kCoincident ? Vec2(p / d) : Vec2(-coincident_direction(relative));
    return overlap_piece(apex, u, std::max(0.0, R - options.margin - d), 2.0, options.dt, self.max_speed);
  }

  const Vec2 u = p / d;
  const double sin_a = R / d;
  const double cos_a = std::sqrt(std::max(0.0, 1.0 - sin_a * sin_a));
  const Vec2 left = rotate(u, cos_a, sin_a);
  const Vec2 right = rotate(u, cos_a, -sin_a);
  // Type-I: reciprocal velocities w = v − apex collide within ΔT only
  // beyond M = apex + û·(d − R)/(2ΔT) (the line replacing the arc g_AB).
  const HalfPlane truncation{apex + u * ((d - R) / (2.0 * options.time_horizon)), u};
  const HalfPlane left_side{apex, left_side_normal(left)};
  const HalfPlane right_side{apex, right_side_normal(right)};

  Piece piece;
  if (!options.consistent_side) {
    piece.count = 3;
    piece.planes = {left_side, right_side, truncation};
    return piece;
  }
  // Type-II: pass on the side of the current relative velocity. Beyond the
  // truncation line only the far side of the chosen cone side is allowed,
  // so truncated cone ∪ wrong half is the convex region {T, chosen side}.
  // Both agents compute the same sign bit for bit (p, v differences are
  // antisymmetric). Near-ties pass on the right: in a jam, where relative
  // velocities are almost zero, a shared rule turns deadlocks into the
  // swirl the paper observes in Circle-1K.
  const double side = relative.dot(perp(u));
  piece.count = 2;
  piece.planes = {side > kSideTie ? left_side : right_side, truncation, HalfPlane{}};
  return piece;
}

Piece wall_piece(const SelfAgent& self, const Segment2& wall, const PieceOptions& options) {
  const double r = std::max(self.radius, 0.0) + options.wall_margin;
  const Vec2 a = wall.a - self.position;
  const Vec2 b = wall.b - self.position;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp(-a.dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Vec2 q = a + t * ab;  // closest point of the wall
  const double dist = q.norm();

  if (dist <= r) {
    Vec2 towards;
    if (dist > kCoincident) {
      towards = q / dist;
    } else {
      // Centre on the wall: leave on the side the agent came from.
      const Vec2 n = len2 > 0 ? Vec2(perp(ab) / std::sqrt(len2)) : Vec2::UnitX();
      towards = n.dot(self.velocity) >= 0 ? n : Vec2(-n);
    }
    return overlap_piece(Vec2::Zero(), towards, std::max(0.0, r - options.wall_margin - dist), 1.0, options.dt,
                         self.max_speed);
  }

  // Tangents from the agent to the capsule wall ⊕ disc(r): the extreme of
  // the end discs' tangents (the capsule spans less than π from outside).
  const auto tangents = [r](const Vec2& c, Vec2& left, Vec2& right) {
    const double n = c.norm();
    const double sin_b = std::min(1.0, r / n);
    const double cos_b = std::sqrt(std::max(0.0, 1.0 - sin_b * sin_b));
    left = rotate(c / n, cos_b, sin_b);
    right = rotate(c / n, cos_b, -sin_b);
  };
  Vec2 left_a, right_a, left_b, right_b;
  tangents(a, left_a, right_a);
  tangents(b, left_b, right_b);
  const Vec2 left = cross(left_a, left_b) > 0 ? left_b : left_a;
  const Vec2 right = cross(right_a, right_b) < 0 ? right_b : right_a;

  Piece piece;
  piece.count = 3;
  const Vec2 qn = q / dist;
  piece.planes = {HalfPlane{Vec2::Zero(), left_side_normal(left)}, HalfPlane{Vec2::Zero(), right_side_normal(right)},
                  HalfPlane{qn * ((dist - r) / options.wall_time_horizon), qn}};
  return piece;
}

}  // namespace throng::crowd::clearpath
