// throng-recast-bake: the Recast baseline for `throng bench bake`. Builds a
// Recast navmesh of a model (one tile, or tiles with --tile-cells) with the
// baseline settings of recast_build.hpp (cell 0.3 m, agent radius 0.6 m) and
// prints, as JSON, its build time, polygon count and navigable area (all, and
// the largest connected part). The build is recast_build.hpp's, shared with
// throng-detour-path; Recast is linked into these two programs and nowhere
// else in Throng.
#include "recast_build.hpp"

#include "throng/core/error.hpp"
#include "throng/core/timer.hpp"
#include "throng/mesh/load_model.hpp"

#include <Recast.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace {

namespace rb = throng::recast_build;

struct Result {
  bool ok = false;
  std::string failed_step;
  double seconds = 0;
  int polygons = 0;
  double area = 0, largest_part_area = 0;
};

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Areas of the polygon mesh on the XZ plane, in m², per connected part.
void measure(const rcPolyMesh& mesh, Result& r) {
  const int nvp = mesh.nvp;
  std::vector<int> parent(static_cast<std::size_t>(mesh.npolys));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<double> area(static_cast<std::size_t>(mesh.npolys), 0.0);
  for (int p = 0; p < mesh.npolys; ++p) {
    const unsigned short* poly = &mesh.polys[p * 2 * nvp];
    int n = 0;
    while (n < nvp && poly[n] != RC_MESH_NULL_IDX) ++n;
    double twice = 0;
    for (int i = 0; i < n; ++i) {
      const unsigned short* a = &mesh.verts[poly[i] * 3];
      const unsigned short* b = &mesh.verts[poly[(i + 1) % n] * 3];
      twice += static_cast<double>(a[0]) * b[2] - static_cast<double>(b[0]) * a[2];
    }
    area[p] = std::abs(twice) / 2 * mesh.cs * mesh.cs;
    for (int i = 0; i < n; ++i) {
      const unsigned short nb = poly[nvp + i];
      if (nb != RC_MESH_NULL_IDX && !(nb & 0x8000)) parent[find(parent, p)] = find(parent, nb);
    }
  }
  std::vector<double> part(static_cast<std::size_t>(mesh.npolys), 0.0);
  for (int p = 0; p < mesh.npolys; ++p) {
    part[find(parent, p)] += area[p];
    r.area += area[p];
  }
  for (double a : part) r.largest_part_area = std::max(r.largest_part_area, a);
  r.polygons = mesh.npolys;
}

// One Recast build of the whole model.
Result build_single(const rb::Settings& s, const rb::Geometry& g) {
  const rb::Build b = rb::build_one(rb::base_config(s, g), g);
  Result r;
  r.ok = b.ok;
  r.failed_step = b.failed_step;
  r.seconds = b.seconds;
  if (b.ok) measure(*b.polys, r);
  return r;
}

// Tiles of tile_cells x tile_cells cells, each with Recast's usual border;
// areas add up, the largest part is not stitched across tiles.
Result build_tiled(const rb::Settings& s, const rb::Geometry& g, int tile_cells) {
  const rb::TileGrid grid = rb::tile_grid(s, g, tile_cells);
  Result total;
  throng::Stopwatch watch;
  total.failed_step = rb::build_tiles(grid, g, [&](int, int, const rcConfig&, const rb::Build& b) {
    Result r;
    measure(*b.polys, r);
    total.polygons += r.polygons;
    total.area += r.area;
    total.largest_part_area = std::max(total.largest_part_area, r.largest_part_area);
  });
  total.ok = total.failed_step.empty();
  total.seconds = watch.seconds();
  return total;
}

Result build(const throng::mesh::TriangleMesh& model, const rb::Settings& s, int tile_cells) {
  const rb::Geometry g = rb::to_recast(model);
  if (tile_cells > 0) return build_tiled(s, g, tile_cells);
  return build_single(s, g);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: throng-recast-bake MODEL [--up y|z] [--cell-size M] [--agent-radius M] [--tile-cells N]\n";
    return argc < 2 ? 2 : 0;
  }
  throng::mesh::ImportOptions import;
  rb::Settings settings;
  int tile_cells = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--up") import.up = throng::mesh::parse_up_axis(value);
    else if (flag == "--cell-size") settings.cell_size = std::stof(value);
    else if (flag == "--agent-radius") settings.agent_radius = std::stof(value);
    else if (flag == "--tile-cells") tile_cells = std::stoi(value);
    else {
      std::cerr << "error: unknown option " << flag << '\n';
      return 2;
    }
  }
  try {
    const auto model = throng::mesh::load_model(argv[1], import);
    const Result r = build(model, settings, tile_cells);
    nlohmann::json j = {{"model", argv[1]},       {"ok", r.ok},
                        {"seconds", r.seconds},   {"polygons", r.polygons},
                        {"area_m2", r.area},      {"largest_part_area_m2", r.largest_part_area},
                        {"cell_size", settings.cell_size}, {"agent_radius", settings.agent_radius}, {"tile_cells", tile_cells}};
    if (!r.ok) j["failed_step"] = r.failed_step;
    std::cout << j.dump() << '\n';
  } catch (const throng::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
