#include "throng/navmesh/navigable_area.hpp"

#include <stdexcept>

namespace throng::navmesh {

NavigableArea extract_navigable_area(const FloorLevel&, const BakeParams&, BakeContext&) {
  throw std::logic_error("extract_navigable_area: not implemented yet");
}

}  // namespace throng::navmesh
