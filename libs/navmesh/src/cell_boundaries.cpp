#include "throng/navmesh/cell_boundaries.hpp"

#include <algorithm>

namespace throng::navmesh {
namespace {

bool is_wall(std::int32_t portal) { return portal == CellMesh::kNoPortal; }

// Per cell, the indices of its own wall edges in wall_edges() order.
std::vector<std::vector<std::uint32_t>> own_walls(const CellMesh& mesh) {
  std::vector<std::vector<std::uint32_t>> own(mesh.cells.size());
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < mesh.cells.size(); ++c)
    for (const std::int32_t portal : mesh.cells[c].edge_portal)
      if (is_wall(portal)) own[c].push_back(next++);
  return own;
}

}  // namespace

std::vector<Segment2> wall_edges(const CellMesh& mesh) {
  std::vector<Segment2> walls;
  for (const ConvexCell& cell : mesh.cells) {
    const std::size_t n = cell.vertices.size();
    for (std::size_t e = 0; e < n; ++e)
      if (is_wall(cell.edge_portal[e]))
        walls.push_back({mesh.vertices[cell.vertices[e]], mesh.vertices[cell.vertices[(e + 1) % n]]});
  }
  return walls;
}

CellBoundaries cell_boundaries(const CellMesh& mesh) {
  CellBoundaries b;
  b.corners_begin.assign(1, 0);
  for (const ConvexCell& cell : mesh.cells) {
    const std::size_t n = cell.vertices.size();
    for (std::size_t k = 0; k < n; ++k)
      if (is_wall(cell.edge_portal[(k + n - 1) % n]) != is_wall(cell.edge_portal[k]))
        b.corners.push_back(mesh.vertices[cell.vertices[k]]);
    b.corners_begin.push_back(static_cast<std::uint32_t>(b.corners.size()));
  }
  const std::vector<std::vector<std::uint32_t>> own = own_walls(mesh);
  b.walls_begin.assign(1, 0);
  std::vector<std::uint32_t> list;
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    list = own[c];
    for (const std::int32_t portal : mesh.cells[c].edge_portal) {
      if (is_wall(portal)) continue;
      for (const std::uint32_t other : mesh.portals[static_cast<std::size_t>(portal)].cells)
        if (other != c) list.insert(list.end(), own[other].begin(), own[other].end());
    }
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    b.near_walls.insert(b.near_walls.end(), list.begin(), list.end());
    b.walls_begin.push_back(static_cast<std::uint32_t>(b.near_walls.size()));
  }
  return b;
}

}  // namespace throng::navmesh
