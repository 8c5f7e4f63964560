#pragma once
// Stage 5 (L&D §3.1, "Convex cell optimisation"): navigable triangles are
// merged into convex cells. Free segments are visited by decreasing length;
// the two cells sharing one are merged iff the union is convex and the shared
// segment is at least as long as every free segment bounding the union. What remains
// free between cells are the portals; their lengths mark the bottlenecks.

#include "throng/core/vec.hpp"
#include "throng/navmesh/bake_context.hpp"
#include "throng/navmesh/triangulation.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace throng::navmesh {

// A free segment shared by two cells. Collinear, contiguous edges between the
// same two cells form one portal.
struct Portal {
  std::uint32_t a = 0, b = 0;              // end vertices (CellMesh::vertices)
  std::array<std::uint32_t, 2> cells{};    // cells[0] has a -> b counter-clockwise on its boundary
  double width = 0;                        // |b - a| [m]
};

struct ConvexCell {
  std::vector<std::uint32_t> vertices;  // counter-clockwise loop (collinear vertices allowed)
  // Per edge vertices[i] -> vertices[i+1]: the portal it belongs to, or kNoPortal for a wall.
  std::vector<std::int32_t> edge_portal;
  std::uint32_t level = 0;
  double area = 0;  // [m²]
};

struct CellMesh {
  static constexpr std::int32_t kNoPortal = -1;

  std::vector<Vec2> vertices;          // [m]
  std::vector<double> level_heights;   // [m] floor height per level
  std::vector<ConvexCell> cells;
  std::vector<Portal> portals;
};

// Cells of one level's refined triangulation (navigable faces only).
CellMesh merge_cells(const Triangulation& triangulation, std::uint32_t level, double level_height,
                     BakeContext& context);

// All levels in one mesh: vertices, cells and portals renumbered, levels kept.
CellMesh combine_levels(const std::vector<CellMesh>& levels);

}  // namespace throng::navmesh
