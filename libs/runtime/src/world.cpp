#include "throng/runtime/world.hpp"

#include "throng/core/error.hpp"
#include "throng/core/predicates.hpp"

#include <algorithm>
#include <cmath>

namespace throng::runtime {

void attach_navmesh(World& world, std::unique_ptr<navmesh::NavMesh> navmesh) {
  const navmesh::CellMesh& cells = navmesh->cells;
  if (cells.level_heights.size() != 1)
    throw InputError("the navmesh has " + std::to_string(cells.level_heights.size()) +
                     " levels: the runtime simulates worlds with one level");
  world.floor_z = cells.level_heights[0];
  world.locator = std::make_unique<planning::CellLocator>(*navmesh);
  world.walls = navmesh::wall_edges(cells);
  world.boundaries = navmesh::cell_boundaries(cells);
  for (const Vec2& v : cells.vertices) world.bounds.add(v);
  world.navmesh = std::move(navmesh);
}

bool in_area(const Polygon2& polygon, const Vec2& p) {
  return locate_in_polygon(polygon, p) != PolygonSide::outside;
}

double distance_to_area(const Polygon2& polygon, const Vec2& p) {
  if (in_area(polygon, p)) return 0;
  double best = INFINITY;
  for (std::size_t i = 0; i < polygon.size(); ++i) best = std::min(best, polygon.edge(i).distance(p));
  return best;
}

}  // namespace throng::runtime
