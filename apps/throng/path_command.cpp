#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/timer.hpp"
#include "throng/navmesh/navmesh_file.hpp"
#include "throng/planning/cell_locator.hpp"
#include "throng/planning/corridor.hpp"
#include "throng/planning/flat_astar.hpp"
#include "throng/planning/hierarchical_astar.hpp"
#include "throng/render/navmesh_picture.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace throng::app {

namespace {

std::uint32_t locate_or_fail(const planning::CellLocator& locator, const Vec3& p, const char* what,
                             const std::filesystem::path& file) {
  const std::uint32_t cell = locator.locate(p);
  if (cell == planning::kNoCell) {
    char message[160];
    std::snprintf(message, sizeof message, "the %s point (%.3f, %.3f, %.3f) is not on the navigable area", what, p.x(),
                  p.y(), p.z());
    throw InputError(file, message);
  }
  return cell;
}

}  // namespace

int run_path(const PathOptions& o) {
  const Vec3 from = parse_point("--from", o.from), to = parse_point("--to", o.to);
  if (!(o.radius >= 0)) throw UsageError{"--radius must be >= 0"};
  const navmesh::NavMesh nav = navmesh::read_navmesh(o.navmesh);
  const planning::CellLocator locator(nav);
  planning::PathRequest request;
  request.start = from.head<2>();
  request.goal = to.head<2>();
  request.start_cell = locate_or_fail(locator, from, "start", o.navmesh);
  request.goal_cell = locate_or_fail(locator, to, "goal", o.navmesh);
  request.radius = o.radius;

  Stopwatch watch;
  planning::PathResult result;
  if (o.flat) {
    planning::FlatPlanner planner(nav);
    watch.restart();
    result = planner.find_path(request);
  } else {
    planning::HierarchicalPlanner planner(nav);
    watch.restart();
    result = planner.find_path(request);
  }
  const planning::Corridor corridor = planning::make_corridor(nav, result);
  const std::vector<Vec2> points = result.found ? planning::string_pull(corridor, o.radius) : std::vector<Vec2>{};
  const double micros = watch.seconds() * 1e6;
  const double length = planning::polyline_length(points);

  if (o.png) {
    render::write_png(render::draw_navmesh_path(nav, points, from.head<2>(), to.head<2>(), result.portals, o.png_size),
                      *o.png);
    log::info("wrote ", o.png->string());
  }
  if (o.json) {
    nlohmann::json j;
    j["found"] = result.found;
    j["length_m"] = result.found ? nlohmann::json(length) : nlohmann::json();
    j["points"] = nlohmann::json::array();
    for (const Vec2& p : points) j["points"].push_back({p.x(), p.y()});
    j["portals"] = nlohmann::json::array();
    for (std::size_t i = 0; i < corridor.portals.size(); ++i) {
      const auto& p = corridor.portals[i];
      j["portals"].push_back({{"id", p.portal},
                              {"left", {p.left.x(), p.left.y()}},
                              {"right", {p.right.x(), p.right.y()}},
                              {"width_m", nav.cells.portals[p.portal].width}});
    }
    j["cells"] = result.cells;
    j["expanded_nodes"] = result.expanded_nodes;
    j["time_us"] = micros;
    j["planner"] = o.flat ? "flat" : "hierarchical";
    j["radius_m"] = o.radius;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    return exit_ok;
  }
  if (!result.found) {
    std::printf("no path from (%.2f, %.2f) to (%.2f, %.2f) for radius %.2f m (%zu nodes expanded, %.0f us)\n",
                from.x(), from.y(), to.x(), to.y(), o.radius, result.expanded_nodes, micros);
    return exit_ok;
  }
  std::printf("path from (%.2f, %.2f) to (%.2f, %.2f): %.2f m, %zu portals, %zu nodes expanded, %.0f us (%s)\n",
              from.x(), from.y(), to.x(), to.y(), length, corridor.portals.size(), result.expanded_nodes, micros,
              o.flat ? "flat A*" : "hierarchical A*");
  std::printf("  portals (left -> right, width)\n");
  for (const auto& p : corridor.portals)
    std::printf("    %6u  (%.2f, %.2f) -> (%.2f, %.2f)  %.2f m\n", p.portal, p.left.x(), p.left.y(), p.right.x(),
                p.right.y(), nav.cells.portals[p.portal].width);
  std::printf("  smoothed path\n");
  for (const Vec2& p : points) std::printf("    (%.3f, %.3f)\n", p.x(), p.y());
  return exit_ok;
}

}  // namespace throng::app
