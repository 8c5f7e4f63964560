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

#include "clearpath_lanes.hpp"
#include "throng/crowd/avoidance.hpp"

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace throng::crowd::clearpath {

// kMargin, kParallel: clearpath_lanes.hpp.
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
  double wall_margin = 0;          // [m] added to the radius against walls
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
// pieces cover every reachable velocity. Ties go to the lowest line index
// (piece·3 + plane), then to the lower parameter along the line.
std::optional<Vec2> closest_allowed(std::span<const Piece> pieces, const VelocityLimits& limits, const Vec2& target);

// True when v lies inside some piece (Piece::contains with kMargin).
bool forbidden(std::span<const Piece> pieces, const Vec2& v);

// clearpath_velocity as a sequence of closest_allowed problems: the first
// attempt, ΔT halvings and relaxations (§3.2–3.3), then ClearPath-1's
// sidestep for blocked agents. The scalar path answers each problem in
// turn; the batch driver answers many agents' problems at once on the SIMD
// lanes. Every decision is made here, so both give the same velocity.
class AgentSolver {
 public:
  // False when the agent cannot be solved (done; result() stands still).
  bool start(const LocalProblem& problem, const AvoidanceParams& params, bool consistent_side);
  bool done() const { return stage_ == Stage::done; }
  // The problem to answer next: closest_allowed(pieces(), limits(), query()).
  std::span<const Piece> pieces() const { return pieces_; }
  const VelocityLimits& limits() const { return limits_; }
  const Vec2& query() const { return query_; }
  void answer(const std::optional<Vec2>& velocity);
  const LocalResult& result() const { return result_; }

 private:
  enum class Stage { search, sidestep_45, sidestep_90, done };
  void build_pieces();
  bool misses_reachable(const Piece& piece) const;
  void answer_search(const std::optional<Vec2>& velocity);
  void answer_sidestep(const std::optional<Vec2>& velocity);
  void relax();
  void finish(const Vec2& velocity);

  SelfAgent self_;
  bool consistent_side_ = true;
  double dt_ = 0;
  int max_halvings_ = 0;
  std::vector<Disc> neighbours_;  // the finite ones, nearest first
  std::vector<Segment2> walls_;
  std::size_t active_ = 0;  // neighbours not dropped
  PieceOptions options_;
  VelocityLimits limits_;
  std::vector<Piece> pieces_;
  Vec2 target_ = Vec2::Zero();  // the preferred velocity (ClearPath-2: zero when overlapping)
  Vec2 query_ = Vec2::Zero();   // the target of the current problem
  Vec2 chosen_ = Vec2::Zero();  // the search's answer, while sidestepping
  Stage stage_ = Stage::done;
  LocalResult result_;
};

}  // namespace throng::crowd::clearpath
