// throng-recast-bake: the Recast baseline for `throng bench bake`. Builds a
// single-tile Recast navmesh of a model with the settings of
// ../shared/PEERS.md and prints, as JSON, its build time, polygon count and
// navigable area (all, and the largest connected part). Recast is linked here
// and nowhere else in Throng.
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

struct Settings {
  float cell_size = 0.3f, cell_height = 0.2f, agent_height = 2.0f, agent_climb = 0.9f, agent_radius = 0.6f;
  float slope_deg = 45, edge_max_len = 12, edge_max_error = 1.3f, detail_dist = 6, detail_error = 1;
  int region_min = 8, region_merge = 20, verts_per_poly = 6;
};

struct Deleters {
  void operator()(rcHeightfield* p) const { rcFreeHeightField(p); }
  void operator()(rcCompactHeightfield* p) const { rcFreeCompactHeightfield(p); }
  void operator()(rcContourSet* p) const { rcFreeContourSet(p); }
  void operator()(rcPolyMesh* p) const { rcFreePolyMesh(p); }
  void operator()(rcPolyMeshDetail* p) const { rcFreePolyMeshDetail(p); }
};
template <typename T>
using Owned = std::unique_ptr<T, Deleters>;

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

struct Geometry {
  std::vector<float> verts;
  std::vector<int> tris;
  int vertex_count() const { return static_cast<int>(verts.size() / 3); }
  int triangle_count() const { return static_cast<int>(tris.size() / 3); }
};

rcConfig base_config(const Settings& s, const Geometry& g) {
  rcConfig cfg{};
  cfg.cs = s.cell_size;
  cfg.ch = s.cell_height;
  cfg.walkableSlopeAngle = s.slope_deg;
  cfg.walkableHeight = static_cast<int>(std::ceil(s.agent_height / cfg.ch));
  cfg.walkableClimb = static_cast<int>(std::floor(s.agent_climb / cfg.ch));
  cfg.walkableRadius = static_cast<int>(std::ceil(s.agent_radius / cfg.cs));
  cfg.maxEdgeLen = static_cast<int>(s.edge_max_len / cfg.cs);
  cfg.maxSimplificationError = s.edge_max_error;
  cfg.minRegionArea = s.region_min * s.region_min;
  cfg.mergeRegionArea = s.region_merge * s.region_merge;
  cfg.maxVertsPerPoly = s.verts_per_poly;
  cfg.detailSampleDist = s.detail_dist * cfg.cs;
  cfg.detailSampleMaxError = s.detail_error * cfg.ch;
  rcCalcBounds(g.verts.data(), g.vertex_count(), cfg.bmin, cfg.bmax);
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  return cfg;
}

// One Recast build over cfg's bounds (the whole model, or one tile).
Result build_one(const rcConfig& cfg, const Geometry& g) {
  Result r;
  throng::Stopwatch watch;
  rcContext ctx(false);
  const int nv = g.vertex_count(), nt = g.triangle_count();
  const float* verts = g.verts.data();
  const int* tris = g.tris.data();
  auto fail = [&](const char* step) {
    r.failed_step = step;
    r.seconds = watch.seconds();
    return r;
  };
  Owned<rcHeightfield> solid(rcAllocHeightfield());
  if (!rcCreateHeightfield(&ctx, *solid, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    return fail("rcCreateHeightfield");
  std::vector<unsigned char> areas(static_cast<std::size_t>(nt), 0);
  rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, verts, nv, tris, nt, areas.data());
  if (!rcRasterizeTriangles(&ctx, verts, nv, tris, areas.data(), nt, *solid, cfg.walkableClimb))
    return fail("rcRasterizeTriangles");
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *solid);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *solid);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *solid);
  Owned<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (!rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *solid, *chf))
    return fail("rcBuildCompactHeightfield (too many spans for one tile?)");
  solid.reset();
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) return fail("rcErodeWalkableArea");
  if (!rcBuildDistanceField(&ctx, *chf)) return fail("rcBuildDistanceField");
  if (!rcBuildRegions(&ctx, *chf, cfg.borderSize, cfg.minRegionArea, cfg.mergeRegionArea)) return fail("rcBuildRegions");
  Owned<rcContourSet> contours(rcAllocContourSet());
  if (!rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *contours))
    return fail("rcBuildContours");
  Owned<rcPolyMesh> polys(rcAllocPolyMesh());
  if (!rcBuildPolyMesh(&ctx, *contours, cfg.maxVertsPerPoly, *polys)) return fail("rcBuildPolyMesh");
  Owned<rcPolyMeshDetail> detail(rcAllocPolyMeshDetail());
  if (!rcBuildPolyMeshDetail(&ctx, *polys, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *detail))
    return fail("rcBuildPolyMeshDetail");
  r.seconds = watch.seconds();
  r.ok = true;
  measure(*polys, r);
  return r;
}

// Tiles of tile_cells x tile_cells cells, each with Recast's usual border;
// areas add up, the largest part is not stitched across tiles.
Result build_tiled(const Settings& s, const Geometry& g, int tile_cells) {
  const rcConfig whole = base_config(s, g);
  const int border = whole.walkableRadius + 3;
  const int tiles_x = (whole.width + tile_cells - 1) / tile_cells, tiles_z = (whole.height + tile_cells - 1) / tile_cells;
  Result total;
  total.ok = true;
  throng::Stopwatch watch;
  for (int tz = 0; tz < tiles_z; ++tz)
    for (int tx = 0; tx < tiles_x; ++tx) {
      rcConfig cfg = whole;
      cfg.tileSize = tile_cells;
      cfg.borderSize = border;
      cfg.width = cfg.height = tile_cells + 2 * border;
      cfg.bmin[0] = whole.bmin[0] + static_cast<float>(tx * tile_cells - border) * cfg.cs;
      cfg.bmin[2] = whole.bmin[2] + static_cast<float>(tz * tile_cells - border) * cfg.cs;
      cfg.bmax[0] = whole.bmin[0] + static_cast<float>((tx + 1) * tile_cells + border) * cfg.cs;
      cfg.bmax[2] = whole.bmin[2] + static_cast<float>((tz + 1) * tile_cells + border) * cfg.cs;
      // Only the triangles that overlap the tile, as Recast's demo does with its chunky mesh.
      Geometry tile{g.verts, {}};
      for (int t = 0; t < g.triangle_count(); ++t) {
        float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
        for (int k = 0; k < 3; ++k) {
          const float* v = &g.verts[3 * g.tris[3 * t + k]];
          lo[0] = std::min(lo[0], v[0]), hi[0] = std::max(hi[0], v[0]);
          lo[1] = std::min(lo[1], v[2]), hi[1] = std::max(hi[1], v[2]);
        }
        if (hi[0] < cfg.bmin[0] || lo[0] > cfg.bmax[0] || hi[1] < cfg.bmin[2] || lo[1] > cfg.bmax[2]) continue;
        tile.tris.insert(tile.tris.end(), {g.tris[3 * t], g.tris[3 * t + 1], g.tris[3 * t + 2]});
      }
      if (tile.tris.empty()) continue;
      const Result r = build_one(cfg, tile);
      if (!r.ok) {
        total.ok = false;
        total.failed_step = r.failed_step;
        break;
      }
      total.polygons += r.polygons;
      total.area += r.area;
      total.largest_part_area = std::max(total.largest_part_area, r.largest_part_area);
    }
  total.seconds = watch.seconds();
  return total;
}

Result build(const throng::mesh::TriangleMesh& model, const Settings& s, int tile_cells) {
  // Recast is Y up: (x, y, z)_zup -> (x, z, -y).
  Geometry g;
  g.verts.reserve(model.positions.size() * 3);
  for (const auto& p : model.positions) g.verts.insert(g.verts.end(), {p.x(), p.z(), -p.y()});
  g.tris.reserve(model.triangles.size() * 3);
  for (const auto& t : model.triangles)
    for (auto i : t) g.tris.push_back(static_cast<int>(i));
  if (tile_cells > 0) return build_tiled(s, g, tile_cells);
  return build_one(base_config(s, g), g);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: throng-recast-bake MODEL [--up y|z] [--cell-size M] [--agent-radius M] [--tile-cells N]\n";
    return argc < 2 ? 2 : 0;
  }
  throng::mesh::ImportOptions import;
  Settings settings;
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
