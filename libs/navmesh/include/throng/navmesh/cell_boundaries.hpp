#pragma once
// What bounds each convex cell, as the runtime needs it: the wall edges an
// agent in the cell must avoid (its own and its portal neighbours'), and its
// corners where a wall meets a portal (door jambs, row ends), where a body
// can graze what the funnel-cone does not see. Computed once per navmesh.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/cells.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace throng::navmesh {

// Every wall edge of the mesh once (each belongs to the one cell it bounds),
// in cell order, then edge order: the indices CellBoundaries refer to.
std::vector<Segment2> wall_edges(const CellMesh& mesh);

struct CellBoundaries {
  std::vector<std::uint32_t> walls_begin;  // cells + 1 offsets into near_walls
  std::vector<std::uint32_t> near_walls;   // indices into wall_edges(), sorted per cell
  std::vector<std::uint32_t> corners_begin;  // cells + 1 offsets into corners
  std::vector<Vec2> corners;

  std::span<const Vec2> corners_of(std::uint32_t cell) const {
    return {corners.data() + corners_begin[cell], corners_begin[cell + 1] - corners_begin[cell]};
  }
};

CellBoundaries cell_boundaries(const CellMesh& mesh);

}  // namespace throng::navmesh
