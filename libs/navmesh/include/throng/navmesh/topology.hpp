#pragma once
// Stage 6a (L&D §3.2): the graph of cells joined by portals, and each cell's
// arity: 0 closed, 1 dead end, 2 passage, more a crossroads.

#include "throng/navmesh/cells.hpp"

#include <cstdint>
#include <vector>

namespace throng::navmesh {

enum class CellKind : std::uint8_t { closed, dead_end, passage, crossroads };

CellKind kind_of_arity(std::uint32_t arity);

struct Topology {
  std::vector<std::vector<std::uint32_t>> cell_portals;  // portals of each cell
  std::vector<std::uint32_t> arity;                      // distinct neighbouring cells
};

Topology build_topology(const CellMesh& mesh);

}  // namespace throng::navmesh
