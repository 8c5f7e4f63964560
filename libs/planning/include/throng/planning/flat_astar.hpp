#pragma once
// The reference planner: A* over the roadmap of the full
// cell graph. Nodes are the key points; edges are the straight paths inside
// every convex cell; start and goal join the key points of their cells;
// Euclidean heuristic; portals narrower than the agent are closed. Its
// answer is the optimum that the hierarchical planner is measured against.

#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/path.hpp"

#include <memory>

namespace throng::planning {

// One planner per thread: it owns its scratch (open list, node pool); the
// navmesh is shared read-only and must outlive the planner.
class FlatPlanner {
 public:
  explicit FlatPlanner(const navmesh::NavMesh& navmesh);
  ~FlatPlanner();
  FlatPlanner(FlatPlanner&&) noexcept;
  FlatPlanner& operator=(FlatPlanner&&) noexcept;

  PathResult find_path(const PathRequest& request);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace throng::planning
