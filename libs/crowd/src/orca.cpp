#include "throng/crowd/orca.hpp"

namespace throng::crowd {

LocalResult orca_velocity(const LocalProblem& problem, const AvoidanceParams&) {
  return {problem.self.preferred_velocity, false, 0, 0};  // replaced by the ORCA implementation
}

}  // namespace throng::crowd
