#pragma once
// Hierarchical path planning over the abstraction tree (L&D 2004 §3.3).
// Descend from the root: split every node that holds the start or the goal
// cell (but is not it), every node whose traversals the bake did not store
// (Roadmap::node_has_paths) and every node with a stored traversal narrower
// than the agent; keep the others whole. (The paper
// descends from C_top, the lowest node holding both cells; the shortest way
// often leaves C_top — measured: 2-22 % longer on average, up to 10x in the
// worst case — and the nodes above C_top hold both cells anyway, so starting
// at the root only adds their other children, whole, as ways around.) The kept nodes'
// precomputed paths between their boundary key points form a small graph;
// start and goal join the key points of their cells; A* over it; the
// abstract paths are then expanded, through the stored references, into the
// sequence of portals to cross. Its answer is never shorter than the flat
// optimum and exists whenever the flat one does.

#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/path.hpp"

#include <memory>

namespace throng::planning {

class HierarchicalPlanner {
 public:
  explicit HierarchicalPlanner(const navmesh::NavMesh& navmesh);
  ~HierarchicalPlanner();
  HierarchicalPlanner(HierarchicalPlanner&&) noexcept;
  HierarchicalPlanner& operator=(HierarchicalPlanner&&) noexcept;

  PathResult find_path(const PathRequest& request);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace throng::planning
