#include "throng/planning/corridor.hpp"

#include <stdexcept>

namespace throng::planning {

Corridor make_corridor(const navmesh::NavMesh&, const PathResult&) { throw std::logic_error("not implemented yet"); }
std::vector<Vec2> string_pull(const Corridor&, double) { throw std::logic_error("not implemented yet"); }
double polyline_length(const std::vector<Vec2>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}
VisualDirection visual_direction(const Corridor&, std::size_t, const Vec2&, double, double) {
  throw std::logic_error("not implemented yet");
}

}  // namespace throng::planning
