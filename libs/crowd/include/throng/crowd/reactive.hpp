#pragma once
// The reactive navigation of Lamarche & Donikian (2004, §4): a personal
// space that repels, collision prediction by the quadratic in t, reaction
// modules (turn left / right, accelerate, decelerate, accept) rated by a
// quality function η, and a security module that keeps a reaction time.

#include "throng/crowd/avoidance.hpp"

namespace throng::crowd {

LocalResult reactive_velocity(const LocalProblem& problem, const AvoidanceParams& params);

}  // namespace throng::crowd
