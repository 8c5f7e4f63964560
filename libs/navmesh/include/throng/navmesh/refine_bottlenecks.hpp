#pragma once
// Stage 4 (L&D §3.1, "Minimal distance between corners and walls"): the CDT
// of the navigable area's boundary is refined until every free segment from
// a corner to a wall is the true clearance between them.
//
// Rule: for a navigable triangle (A, B, C) with BC constrained, AC free, AB
// constrained or free, A an environment point (C_p), and the orthogonal
// projection P_A of A falling strictly inside BC: split BC at P_A (the halves
// become constraints, P_A joins D_p) and re-triangulate locally. Repeat until
// no triangle satisfies the rule. D_p points are never projected again, which
// makes it terminate.

#include "throng/navmesh/bake_context.hpp"
#include "throng/navmesh/bake_params.hpp"
#include "throng/navmesh/navigable_area.hpp"
#include "throng/navmesh/triangulation.hpp"

namespace throng::navmesh {

struct RefinementStats {
  std::size_t iterations = 0;     // passes over the triangles
  std::size_t projections = 0;    // points added to D_p
};

// Returns the refined triangulation; faces reachable from area.seeds are
// marked navigable, the others are not.
Triangulation refine_bottlenecks(const NavigableArea& area, BakeContext& context, RefinementStats* stats = nullptr);

}  // namespace throng::navmesh
