#include "throng/navmesh/bake.hpp"
#include <stdexcept>
namespace throng::navmesh {
NavMesh bake(const mesh::TriangleMesh&, const BakeParams&, BakeContext&) { throw std::logic_error("todo"); }
}
