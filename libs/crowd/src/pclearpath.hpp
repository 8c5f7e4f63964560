#pragma once
// P-ClearPath (Guy et al. 2009, §4): ClearPath for a whole crowd, the
// agents' first attempts solved four at a time by the AVX2 kernel.

#include "clearpath_detail.hpp"
#include "throng/crowd/avoidance.hpp"

#include <optional>
#include <span>
#include <vector>

namespace throng::crowd::clearpath {

// The CPU runs AVX2, which the functions below need.
bool simd_available();

// One agent's closest_allowed problem.
struct LaneProblem {
  std::span<const Piece> pieces;
  VelocityLimits limits;
  Vec2 target = Vec2::Zero();
};
// out[i] = closest_allowed(problems[i]) bit for bit, for problems that all
// have the same number of pieces (at most kMaxSimdPieces), each piece with
// 1 to 3 planes: starts tested four lanes at a time, then the forbidden
// ones packed into fresh lanes for the search.
void closest_allowed_batch(std::span<const LaneProblem> problems, std::span<std::optional<Vec2>> out);

// out[i] = clearpath_velocity(problems[i], params, consistent_side), bit
// for bit, the problems' searches batched on the lanes (any number of
// problems; the more share a piece count, the fuller the lanes).
void clearpath_batch(std::span<const LocalProblem> problems, const AvoidanceParams& params, bool consistent_side,
                     std::span<LocalResult> out);

// What solve_local(clearpath1 or clearpath2, ...) gives each agent slot,
// bit for bit, for every agent of `agents` (solve_velocities' gather:
// non-finite agents are skipped and ignored by the others). `results`,
// when given, must hold agents.size() entries. Needs simd_available().
void solve_batched(bool consistent_side, const AgentState& agents, const NeighbourLists& neighbours,
                   const WallIndex* walls, const AvoidanceParams& params, std::vector<Vec2>& new_velocity,
                   std::vector<LocalResult>* results);

}  // namespace throng::crowd::clearpath
