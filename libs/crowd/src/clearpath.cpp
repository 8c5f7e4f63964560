#include "throng/crowd/clearpath.hpp"

namespace throng::crowd {

LocalResult clearpath_velocity(const LocalProblem& problem, const AvoidanceParams&, bool) {
  return {problem.self.preferred_velocity, false, 0, 0};
}

}  // namespace throng::crowd
