#include "throng/navmesh/refine_bottlenecks.hpp"

#include <stdexcept>

namespace throng::navmesh {

Triangulation refine_bottlenecks(const NavigableArea&, BakeContext&, RefinementStats*) {
  throw std::logic_error("refine_bottlenecks: not implemented yet");
}

}  // namespace throng::navmesh
