#pragma once
// Stages 2 and 3 (L&D §3.1): the constrained Delaunay triangulation of a
// level's obstacle segments (CGAL, exact predicates, intersecting segments
// split), the flood from seed points over faces without crossing
// constraints, dropping the constraints that do not bound the flooded area,
// and merging collinear consecutive segments.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/bake_context.hpp"
#include "throng/navmesh/bake_params.hpp"
#include "throng/navmesh/slice.hpp"
#include "throng/navmesh/triangulation.hpp"

#include <vector>

namespace throng::navmesh {

struct NavigableArea {
  std::vector<Segment2> boundary;  // kept and merged constraints: the walls of the area [m]
  std::vector<Vec2> seeds;         // one point inside each flooded region [m]
  double area_m2 = 0;              // exact free area of the flooded faces
  Triangulation cdt;               // the first CDT of all obstacle segments, navigable faces marked (for drawing)
};

// Seeds come from params.seeds (those whose z is within the level's height
// range, ± step) or, when there are none, from every connected region whose
// area exceeds params.min_region_area and that contains a floor sample of the
// level. Throws InputError when a given seed lies inside an obstacle or
// outside the level.
NavigableArea extract_navigable_area(const FloorLevel& level, const BakeParams& params, BakeContext& context);

}  // namespace throng::navmesh
