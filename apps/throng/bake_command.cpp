#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/core/log.hpp"
#include "throng/core/timer.hpp"
#include "throng/navmesh/bake.hpp"
#include "throng/navmesh/navmesh_file.hpp"
#include "throng/scenario/bake_config.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace throng::app {

namespace {

scenario::BakeConfig configure(const BakeOptions& o) {
  scenario::BakeConfig config;
  if (o.config) config = scenario::read_bake_config(*o.config, config);
  auto& p = config.params;
  if (o.up) config.import.up = mesh::parse_up_axis(*o.up);
  if (o.scale) config.import.scale = *o.scale;
  if (o.cell_size) p.cell_size = *o.cell_size;
  if (o.step_height) p.step_height = *o.step_height;
  if (o.head_height) p.head_height = *o.head_height;
  if (o.max_slope_deg) p.max_slope_deg = *o.max_slope_deg;
  if (o.agent_radius) p.agent_radius = *o.agent_radius;
  if (o.min_region_area) p.min_region_area = *o.min_region_area;
  if (o.key_points) p.key_points = *o.key_points;
  if (!o.seeds.empty()) {
    p.seeds.clear();
    for (const auto& s : o.seeds) p.seeds.push_back(parse_point("--seed", s));
  }
  try {
    navmesh::check(p);
  } catch (const InputError& e) {
    throw UsageError{e.message()};
  }
  return config;
}

std::string pretty_count(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (c == '_') c = ' ';
  return s;
}

void print_report(const BakeOptions& o, const std::filesystem::path& out, const navmesh::NavMesh& nav,
                  const navmesh::BakeContext& context, double seconds) {
  std::printf("baked %s -> %s in %.2f s\n", o.model.string().c_str(), out.string().c_str(), seconds);
  std::printf("  stage                    seconds\n");
  for (const auto& t : context.times()) std::printf("  %-24s %7.3f\n", t.stage.c_str(), t.seconds);
  std::printf("  counts\n");
  for (const char* name : {"levels", "constrained_segments", "free_segments", "triangles", "bottleneck_points",
                           "cells", "portals", "dead_ends", "passages", "crossroads", "closed_cells", "tree_nodes",
                           "tree_depth", "key_points", "roadmap_paths", "roadmap_bytes", "navigable_area_m2"}) {
    const auto it = nav.counts.find(name);
    if (it == nav.counts.end()) continue;
    std::printf("  %-24s %12.0f\n", pretty_count(name).c_str(), it->second);
  }
}

}  // namespace

int run_bake(const BakeOptions& o) {
  const scenario::BakeConfig config = configure(o);
  const std::filesystem::path out = o.output ? *o.output : std::filesystem::path(o.model.stem().string() + ".navmesh");
  Stopwatch watch;
  const mesh::TriangleMesh model = mesh::load_model(o.model, config.import);
  navmesh::BakeContext context;
  context.add_time("load", watch.seconds());
  navmesh::NavMesh nav;
  try {
    nav = navmesh::bake(model, config.params, context);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(o.model, e.message());  // stages speak of the model; name it
  }
  nav.source_hash = hash_file(o.model);
  nav.source_name = o.model.filename().string();
  {
    Stopwatch write_watch;
    navmesh::write_navmesh(nav, out);
    context.add_time("write", write_watch.seconds());
  }
  const double seconds = watch.seconds();
  if (o.json) {
    nlohmann::json j;
    j["model"] = o.model.string();
    j["output"] = out.string();
    j["seconds"] = seconds;
    for (const auto& t : context.times()) j["stage_seconds"][t.stage] = t.seconds;
    for (const auto& [name, value] : nav.counts) j["counts"][name] = value;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else if (log::level() != log::Level::error) {
    print_report(o, out, nav, context, seconds);
  }
  return exit_ok;
}

}  // namespace throng::app
