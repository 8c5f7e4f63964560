#include "throng/navmesh/bake_context.hpp"

namespace throng::navmesh {

void BakeContext::add_time(const std::string& stage, double seconds) {
  for (auto& t : times_)
    if (t.stage == stage) {
      t.seconds += seconds;
      return;
    }
  times_.push_back({stage, seconds});
}

double BakeContext::count(const std::string& name) const {
  const auto it = counts_.find(name);
  return it == counts_.end() ? 0.0 : it->second;
}

}  // namespace throng::navmesh
