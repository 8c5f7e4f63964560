#pragma once
// ClearPath (Guy et al. 2009, §3): per-agent collision avoidance over
// truncated reciprocal velocity obstacles (FVO). ClearPath-1 adds the
// consistent-side constraint and halves ΔT when infeasible; ClearPath-2
// keeps the truncated cones only and resolves overlaps.

#include "throng/crowd/avoidance.hpp"

namespace throng::crowd {

LocalResult clearpath_velocity(const LocalProblem& problem, const AvoidanceParams& params, bool consistent_side);

}  // namespace throng::crowd
