#include "throng/navmesh/slice.hpp"

#include <stdexcept>

namespace throng::navmesh {

SliceResult slice(const mesh::TriangleMesh&, const BakeParams&, BakeContext&) {
  throw std::logic_error("slice: not implemented yet");
}

}  // namespace throng::navmesh
