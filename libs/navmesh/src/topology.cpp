#include "throng/navmesh/topology.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace throng::navmesh {

// L&D 2004 §3.2: a cell is qualified by the number of its connected edges.
CellKind kind_of_arity(std::uint32_t arity) {
  switch (arity) {
    case 0:
      return CellKind::closed;
    case 1:
      return CellKind::dead_end;
    case 2:
      return CellKind::passage;
    default:
      return CellKind::crossroads;
  }
}

namespace {

std::uint32_t other_side(const Portal& portal, std::uint32_t cell) {
  return portal.cells[0] == cell ? portal.cells[1] : portal.cells[0];
}

// Arity counts distinct neighbouring cells, not portals: in a correct mesh two
// cells share at most one portal, but a stage upstream could split one.
std::uint32_t count_neighbours(const CellMesh& mesh, const std::vector<std::uint32_t>& portals, std::uint32_t cell) {
  std::vector<std::uint32_t> neighbours;
  neighbours.reserve(portals.size());
  for (std::uint32_t p : portals) {
    std::uint32_t other = other_side(mesh.portals[p], cell);
    if (other != cell) neighbours.push_back(other);
  }
  std::sort(neighbours.begin(), neighbours.end());
  auto last = std::unique(neighbours.begin(), neighbours.end());
  return static_cast<std::uint32_t>(last - neighbours.begin());
}

}  // namespace

Topology build_topology(const CellMesh& mesh) {
  const std::size_t cell_count = mesh.cells.size();
  Topology topology;
  topology.cell_portals.resize(cell_count);
  topology.arity.assign(cell_count, 0);
  for (std::size_t p = 0; p < mesh.portals.size(); ++p) {
    const Portal& portal = mesh.portals[p];
    if (portal.cells[0] >= cell_count || portal.cells[1] >= cell_count)
      throw std::invalid_argument("build_topology: portal " + std::to_string(p) + " names a missing cell");
    const auto id = static_cast<std::uint32_t>(p);
    topology.cell_portals[portal.cells[0]].push_back(id);
    if (portal.cells[1] != portal.cells[0]) topology.cell_portals[portal.cells[1]].push_back(id);
  }
  // Portals were visited in index order, so every list is already sorted.
  for (std::size_t c = 0; c < cell_count; ++c)
    topology.arity[c] = count_neighbours(mesh, topology.cell_portals[c], static_cast<std::uint32_t>(c));
  return topology;
}

}  // namespace throng::navmesh
