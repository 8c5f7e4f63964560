#pragma once
// Measurements of a baked mesh used by tests and benchmarks.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/cells.hpp"

#include <vector>

namespace throng::navmesh {

// Segments of the cells' walls (edges that are not portals), each once.
std::vector<Segment2> wall_segments(const CellMesh& mesh);

// Area of the navigable region left when it is shrunk by `radius` (the
// positions an agent's centre can take), estimated by sampling a grid of
// `spacing` metres: Recast reports its navigable area this way, eroded by
// the agent radius. Levels are measured separately and summed.
double eroded_area(const CellMesh& mesh, double radius, double spacing);

}  // namespace throng::navmesh
