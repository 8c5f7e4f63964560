#pragma once
// Optimal reciprocal collision avoidance (van den Berg, Guy, Lin, Manocha,
// "Reciprocal n-body collision avoidance", 2011): one half-plane per
// neighbour and wall, a 2D linear program for the velocity closest to the
// preferred one, and a 3D linear program (least penetration) when the 2D
// one is infeasible. The baseline ClearPath is measured against.

#include "throng/crowd/avoidance.hpp"

namespace throng::crowd {

LocalResult orca_velocity(const LocalProblem& problem, const AvoidanceParams& params);

}  // namespace throng::crowd
