#include "throng/navmesh/topology.hpp"

#include <stdexcept>

namespace throng::navmesh {

CellKind kind_of_arity(std::uint32_t) { throw std::logic_error("kind_of_arity: not implemented yet"); }
Topology build_topology(const CellMesh&) { throw std::logic_error("build_topology: not implemented yet"); }

}  // namespace throng::navmesh
