#include "throng/planning/cell_locator.hpp"

#include <stdexcept>

namespace throng::planning {

CellLocator::CellLocator(const navmesh::NavMesh& navmesh) : navmesh_(navmesh) {}
std::uint32_t CellLocator::locate(const Vec3&) const { throw std::logic_error("locate: not implemented yet"); }
std::uint32_t CellLocator::locate(const Vec2&, std::uint32_t) const { throw std::logic_error("locate: not implemented yet"); }
std::uint32_t CellLocator::locate_from(const Vec2&, std::uint32_t) const {
  throw std::logic_error("locate_from: not implemented yet");
}
RayCast CellLocator::cast_ray(std::uint32_t, const Vec2&, const Vec2&) const {
  throw std::logic_error("cast_ray: not implemented yet");
}
bool CellLocator::contains(std::uint32_t, const Vec2&) const { throw std::logic_error("contains: not implemented yet"); }

}  // namespace throng::planning
