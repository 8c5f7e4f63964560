#pragma once
// ClearPath's geometry in velocity space, shared by the scalar and the SIMD
// solver and by the tests.
//
// Every neighbour and wall contributes one convex forbidden region, a
// "piece": the velocities v with (v − point)·normal > 0 for each of its
// half-planes. The potentially colliding region (PCR) is the union of the
// pieces; its boundary edges (BE) lie on the pieces' lines. By Lemma 1 the
// answer, when the preferred velocity is forbidden, lies on one of those
// lines: along each line the other pieces cut out open intervals (a convex
// piece meets a line in one interval), and the closest allowed parameter is
// found between them. Classifying whole intervals rather than intersection
// points keeps every decision away from the points where lines cross, which
// is what makes the inside/outside test fragile in floating point.

#include "throng/crowd/avoidance.hpp"

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace throng::crowd::clearpath {

// Tolerances (all in m/s in velocity space; velocities are O(1) m/s).
// A velocity counts as allowed only if it is at least kMargin outside every
// piece, so touching a cone side never lets a collision through rounding.
inline constexpr double kMargin = 1e-9;
// Below this, a line is taken as parallel to a half-plane's boundary.
inline constexpr double kParallel = 1e-12;
// ClearPath-1 passes a neighbour on the side of the current sideways
// relative speed (v_A − v_B)·p⊥_AB; below this [m/s] it passes on the right.
inline constexpr double kSideTie = 0.05;

struct HalfPlane {
  Vec2 point = Vec2::Zero();
  Vec2 normal = Vec2::UnitX();  // unit, pointing into the forbidden side
};

struct Piece {
  std::array<HalfPlane, 3> planes{};
  int count = 0;  // half-planes in use
  bool contains(const Vec2& v, double margin = kMargin) const {
    for (int k = 0; k < count; ++k)
      if ((v - planes[k].point).dot(planes[k].normal) <= -margin) return false;
    return true;
  }
};

// The velocities the agent can reach this step: |v| ≤ max_speed and, when
// the two discs meet, |v − v_current| ≤ max_acceleration·dt.
struct VelocityLimits {
  double max_speed = 0;
  Vec2 current = Vec2::Zero();
  double max_change = 0;
  bool limit_change = false;
};

struct PieceOptions {
  double time_horizon = 2.0;       // ΔT against agents [s]
  double wall_time_horizon = 1.0;  // ΔT against walls [s]
  double dt = 0.1;                 // step, for resolving overlaps [s]
  bool consistent_side = true;     // ClearPath-1's type-II constraint
  double margin = 0;               // [m] added to every radius sum (see AvoidanceParams)
};

// The piece of one neighbouring agent (reciprocal: apex (v_A + v_B)/2).
Piece agent_piece(const SelfAgent& self, const Disc& other, const PieceOptions& options);
// The piece of one wall segment (static: apex 0, the agent takes it all).
Piece wall_piece(const SelfAgent& self, const Segment2& wall, const PieceOptions& options);
// True when the agent already overlaps the neighbour or the wall.
bool overlaps(const SelfAgent& self, const Disc& other);
bool overlaps(const SelfAgent& self, const Segment2& wall);

// The reachable velocity closest to `target`.
Vec2 clamp_to_limits(const Vec2& target, const VelocityLimits& limits);

// The allowed, reachable velocity closest to `target`, or nullopt when the
// pieces cover every reachable velocity.
std::optional<Vec2> closest_allowed(std::span<const Piece> pieces, const VelocityLimits& limits, const Vec2& target);

}  // namespace throng::crowd::clearpath
