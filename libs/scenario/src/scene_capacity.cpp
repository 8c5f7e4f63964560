// Whether a spawner's agents can start in its region at all: the checks that
// need only the region and the agents' radius (not the navmesh).
#include "throng/scenario/scene.hpp"
#include "toml_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace throng::scenario {

double smallest_radius(const SceneSpec& scene, const SpawnerSpec& spawner) {
  double radius = std::numeric_limits<double>::infinity();
  for (const ProfileShare& share : spawner.profiles)
    if (const ProfileSpec* p = scene.find_profile(share.profile)) radius = std::min(radius, p->radius.lowest());
  return radius;
}

std::string capacity_problem(const SpawnerSpec& spawner, std::size_t count, double radius) {
  using detail::format_measure;
  using detail::format_number;
  const std::string agents = std::to_string(count) + " agents";
  const std::string two_radii = " less than two radii (radius " + format_number(radius) + " m): agents would overlap";
  auto packing = [&](const char* shape, double region_area, double region_perimeter) -> std::string {
    const std::size_t most = packing_capacity(region_area, region_perimeter, radius);
    if (count <= most) return {};
    return agents + " do not fit in the " + shape + " of " + format_measure(region_area) + " m² (at most " +
           std::to_string(most) + " at radius " + format_number(radius) + " m, hexagonal packing)";
  };
  if (const auto* box = std::get_if<BoxRegion>(&spawner.region)) return packing("box", area(*box), perimeter(*box));
  if (const auto* polygon = std::get_if<Polygon2>(&spawner.region))
    return packing("polygon", polygon->area(), perimeter(*polygon));
  if (const auto* seats = std::get_if<SeatsRegion>(&spawner.region)) {
    if (count <= seats->positions.size()) return {};
    return agents + " but only " + std::to_string(seats->positions.size()) + " seats in " + seats->file.string();
  }
  if (const auto* grid = std::get_if<GridRegion>(&spawner.region)) {
    if (count > grid->capacity())
      return agents + " but the grid has only " + std::to_string(grid->capacity()) + " places";
    if (count > 1 && grid->spacing < 2 * radius) return "spacing " + format_number(grid->spacing) + " m is" + two_radii;
    return {};
  }
  const auto& circle = std::get<CircleRegion>(spawner.region);
  if (count < 2) return {};
  const double gap = 2 * circle.radius * std::sin(std::numbers::pi / static_cast<double>(count));
  if (gap < 2 * radius)
    return agents + " on a circle of radius " + format_number(circle.radius) + " m stand " + format_measure(gap) +
           " m apart," + two_radii;
  return {};
}

}  // namespace throng::scenario
