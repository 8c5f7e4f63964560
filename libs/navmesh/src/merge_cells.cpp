#include "throng/navmesh/cells.hpp"

#include <stdexcept>

namespace throng::navmesh {

CellMesh merge_cells(const Triangulation&, std::uint32_t, double, BakeContext&) {
  throw std::logic_error("merge_cells: not implemented yet");
}

CellMesh combine_levels(const std::vector<CellMesh>&) { throw std::logic_error("combine_levels: not implemented yet"); }

}  // namespace throng::navmesh
