#include "throng/crowd/reactive.hpp"

namespace throng::crowd {

LocalResult reactive_velocity(const LocalProblem& problem, const AvoidanceParams&) {
  return {problem.self.preferred_velocity, false, 0, 0};  // replaced by the reactive model
}

}  // namespace throng::crowd
