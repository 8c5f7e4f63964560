#include "throng/navmesh/roadmap.hpp"

#include <stdexcept>

namespace throng::navmesh {

std::size_t Roadmap::memory_bytes() const { throw std::logic_error("Roadmap::memory_bytes: not implemented yet"); }

Roadmap build_roadmap(const CellMesh&, const AbstractionTree&, const BakeParams&) {
  throw std::logic_error("build_roadmap: not implemented yet");
}

}  // namespace throng::navmesh
