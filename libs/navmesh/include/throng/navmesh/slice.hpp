#pragma once
// Stage 1, slice (L&D §3.1): from the 3D model to 2D obstacle segments per
// floor level. Embree casts vertical rays on a grid to find walkable floor
// (surfaces within the walkable slope); neighbouring samples whose heights
// differ by at most the step height belong to the same level. For each level
// the geometry inside the slab [floor + step, floor + head] is clipped,
// projected to the XY plane, and its outline becomes obstacle segments; where
// the floor of the level ends, or climbs or drops more than the step height
// between grid cells, a border segment is added.

#include "throng/core/geometry.hpp"
#include "throng/mesh/triangle_mesh.hpp"
#include "throng/navmesh/bake_context.hpp"
#include "throng/navmesh/bake_params.hpp"

#include <vector>

namespace throng::navmesh {

struct FloorLevel {
  double height = 0;                 // [m] median floor height of the level
  double min_height = 0, max_height = 0;  // [m] range of its floor samples
  double floor_area = 0;             // [m²] grid cells of floor times cell area
  std::vector<Segment2> obstacles;   // obstacle outlines and floor borders, XY [m]
  std::vector<Vec2> samples;         // XY of floor samples: candidate automatic seeds
  Aabb2 bounds;                      // of the level's floor
};

struct SliceResult {
  std::vector<FloorLevel> levels;  // sorted by height, then by bounds.min
};

// Throws InputError when the model has no walkable floor at all.
SliceResult slice(const mesh::TriangleMesh& mesh, const BakeParams& params, BakeContext& context);

}  // namespace throng::navmesh
