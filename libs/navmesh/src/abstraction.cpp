#include "throng/navmesh/abstraction.hpp"

#include <stdexcept>

namespace throng::navmesh {

AbstractionTree build_abstraction(const CellMesh&, const Topology&) {
  throw std::logic_error("build_abstraction: not implemented yet");
}

}  // namespace throng::navmesh
