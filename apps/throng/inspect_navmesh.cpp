#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/core/log.hpp"
#include "throng/navmesh/navmesh_file.hpp"
#include "throng/render/navmesh_picture.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace throng::app {

namespace {

double count_of(const navmesh::NavMesh& n, const std::string& name) {
  const auto it = n.counts.find(name);
  return it == n.counts.end() ? 0.0 : it->second;
}

Aabb3 bounds_of(const navmesh::NavMesh& n) {
  Aabb3 box;
  for (const auto& c : n.cells.cells)
    for (auto v : c.vertices) {
      const Vec2& p = n.cells.vertices[v];
      box.add(Vec3(p.x(), p.y(), n.cells.level_heights[c.level]));
    }
  return box;
}

nlohmann::json describe(const InspectOptions& o, const navmesh::NavMesh& n) {
  const Aabb3 box = bounds_of(n);
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  j["file"] = o.input.string();
  j["kind"] = "navmesh";
  j["format_version"] = navmesh::kNavmeshFormatVersion;
  j["source"] = n.source_name;
  j["source_hash"] = to_hex(n.source_hash);
  j["cells"] = n.cells.cells.size();
  j["portals"] = n.cells.portals.size();
  j["constrained_segments"] = count_of(n, "constrained_segments");
  j["free_segments"] = count_of(n, "free_segments");
  j["navigable_area_m2"] = count_of(n, "navigable_area_m2");
  j["levels"] = n.levels.size();
  j["tree_depth"] = n.tree.depth;
  j["bbox"] = {{"min", box.empty() ? nlohmann::json() : vec(box.min)},
               {"max", box.empty() ? nlohmann::json() : vec(box.max)}};
  for (const auto& [name, value] : n.counts) j["counts"][name] = value;
  return j;
}

}  // namespace

int inspect_navmesh(const InspectOptions& o) {
  const auto stage = render::parse_navmesh_stage(o.stage);
  if (!stage) throw UsageError{"--stage " + o.stage + ": expected cdt, bottlenecks, cells, tree or roadmap"};
  const navmesh::NavMesh n = navmesh::read_navmesh(o.input);
  if (o.png) {
    render::write_png(render::draw_navmesh(n, *stage, o.png_size), *o.png);
    log::info("wrote ", o.png->string(), " (stage ", o.stage, ")");
  }
  const nlohmann::json j = describe(o, n);
  if (o.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else if (log::level() != log::Level::error) {
    std::printf("%s (navmesh of %s)\n", o.input.string().c_str(), n.source_name.c_str());
    std::printf("  levels %zu, cells %zu, portals %zu, tree depth %u, navigable area %.1f m2\n", n.levels.size(),
                n.cells.cells.size(), n.cells.portals.size(), n.tree.depth, count_of(n, "navigable_area_m2"));
    for (const auto& [name, value] : n.counts) std::printf("  %-24s %12.0f\n", name.c_str(), value);
  }
  return exit_ok;
}

}  // namespace throng::app
