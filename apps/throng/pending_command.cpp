#include "commands.hpp"

#include <map>

namespace throng::app {

int run_pending(const std::string& command) {
  static const std::map<std::string, std::string> arrives_with = {
      {"bake", "the bake pipeline (slice, CDT, bottlenecks, convex cells, abstraction tree, roadmap)"},
      {"path", "hierarchical path planning over a baked .navmesh"},
      {"render", "off-screen OSMesa rendering of finished runs"},
      {"bench", "the scenario and kernel benchmarks"},
  };
  const auto it = arrives_with.find(command);
  throw NotAvailable{command, it == arrives_with.end() ? "a later version" : it->second};
}

}  // namespace throng::app
