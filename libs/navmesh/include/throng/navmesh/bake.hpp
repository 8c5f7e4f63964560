#pragma once
// The whole bake, stage after stage:
// slice → extract_navigable_area → refine_bottlenecks → merge_cells →
// build_topology → build_abstraction → build_roadmap.

#include "throng/mesh/triangle_mesh.hpp"
#include "throng/navmesh/bake_context.hpp"
#include "throng/navmesh/navmesh.hpp"

namespace throng::navmesh {

NavMesh bake(const mesh::TriangleMesh& mesh, const BakeParams& params, BakeContext& context);

}  // namespace throng::navmesh
