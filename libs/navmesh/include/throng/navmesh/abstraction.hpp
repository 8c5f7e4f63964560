#pragma once
// Stage 6b (L&D §3.2): the topological abstraction tree. With
// p(c) = arity(c)·(arity(c) − 1) and add(c1, c2) = p(c1 ∪ c2) − p(c1) − p(c2),
// repeat until one closed cell remains per connected part:
//  1. collapse every chain of interconnected dead-end and passage cells into
//     one abstract cell, built as a balanced binary tree;
//  2. merge dead ends into their adjacent crossroads (back to 1 if new dead
//     ends appear);
//  3. merge passages into an adjacent crossroads;
//  4. among pairs of adjacent crossroads, merge all pairs with minimal add
//     (back to 1 if dead ends or passages appear).
// The closed cells of disconnected parts are joined under one root.

#include "throng/navmesh/cells.hpp"
#include "throng/navmesh/topology.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace throng::navmesh {

struct AbstractNode {
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> children;         // empty for a leaf (a convex cell)
  std::uint32_t parent = kNone;
  std::uint32_t height = 0;                    // 0 for leaves; 1 + max over children
  std::vector<std::uint32_t> boundary_portals; // portals between this node's cells and the rest
};

struct AbstractionTree {
  std::uint32_t leaf_count = 0;       // nodes [0, leaf_count) are the cells, same indices
  std::vector<AbstractNode> nodes;
  std::uint32_t root = AbstractNode::kNone;
  std::uint32_t depth = 0;            // height of the root
};

AbstractionTree build_abstraction(const CellMesh& mesh, const Topology& topology);

}  // namespace throng::navmesh
