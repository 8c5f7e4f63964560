#pragma once
// Stage 7 (L&D §3.3, "Roadmap generation and abstraction"): k key points on
// every portal; inside every convex cell a straight path joins each pair of
// key points on different portals; every abstract node stores the shortest
// paths between the key points on its boundary portals as chains of
// references to its children's paths, never as copies.

#include "throng/core/vec.hpp"
#include "throng/navmesh/abstraction.hpp"
#include "throng/navmesh/bake_params.hpp"
#include "throng/navmesh/cells.hpp"

#include <cstdint>
#include <vector>

namespace throng::navmesh {

struct KeyPoint {
  Vec2 position = Vec2::Zero();  // [m]
  std::uint32_t portal = 0;
};

// One path between two key points across one node of the tree. A leaf's path
// is the straight segment; an abstract node's path is its parts, in order.
struct RoadmapPath {
  std::uint32_t from = 0, to = 0;  // key point indices; stored once per unordered pair (from < to)
  double length = 0;               // [m]
  std::uint32_t first_part = 0, part_count = 0;  // range in Roadmap::parts (abstract nodes only)
};

// A reference to a child's path, walked from->to or reversed.
struct PathRef {
  std::uint32_t node = 0;  // child node
  std::uint32_t path = 0;  // index into Roadmap::paths
  bool reversed = false;
};

struct Roadmap {
  std::uint32_t keys_per_portal = 1;
  std::vector<KeyPoint> key_points;            // portal p owns [p·k, p·k + k)
  std::vector<RoadmapPath> paths;
  std::vector<PathRef> parts;
  std::vector<std::uint32_t> node_first_path;  // per tree node, with a final sentinel: node n owns
                                               // paths [node_first_path[n], node_first_path[n+1])
  // Per tree node: 1 when its traversals are stored (always for cells). A
  // node with more than BakeParams::max_node_boundary_keys boundary key
  // points, or with such a node below it, stores none: planning splits it.
  std::vector<std::uint8_t> node_has_paths;
  std::size_t memory_bytes() const;
};

Roadmap build_roadmap(const CellMesh& mesh, const AbstractionTree& tree, const BakeParams& params);

}  // namespace throng::navmesh
