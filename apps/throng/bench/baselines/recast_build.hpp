#pragma once
// The Recast navmesh build shared by the baseline programs throng-recast-bake
// and throng-detour-path, with the baseline settings (Settings below: cell
// 0.3 m, cell height 0.2 m, agent height 2 m, climb 0.9 m, slope 45°, radius
// 0.6 m, region min 8 / merge 20, edges 12 m / 1.3, 6 verts per polygon,
// detail 6 / 1): the model turned Y up, one tile over the whole model or
// tiles of N x N cells with Recast's usual border. Recast is linked into these
// programs only, never into Throng.

#include "throng/core/timer.hpp"
#include "throng/mesh/triangle_mesh.hpp"

#include <Recast.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace throng::recast_build {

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

// The model in Recast's form: Y up, flat arrays.
struct Geometry {
  std::vector<float> verts;
  std::vector<int> tris;
  int vertex_count() const { return static_cast<int>(verts.size() / 3); }
  int triangle_count() const { return static_cast<int>(tris.size() / 3); }
};

// Recast is Y up: (x, y, z)_zup -> (x, z, -y).
inline Geometry to_recast(const mesh::TriangleMesh& model) {
  Geometry g;
  g.verts.reserve(model.positions.size() * 3);
  for (const auto& p : model.positions) g.verts.insert(g.verts.end(), {p.x(), p.z(), -p.y()});
  g.tris.reserve(model.triangles.size() * 3);
  for (const auto& t : model.triangles)
    for (auto i : t) g.tris.push_back(static_cast<int>(i));
  return g;
}

inline rcConfig base_config(const Settings& s, const Geometry& g) {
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

// One build's polygon and detail meshes (null when it failed).
struct Build {
  bool ok = false;
  std::string failed_step;
  double seconds = 0;  // the build itself, without what the caller does with it
  Owned<rcPolyMesh> polys;
  Owned<rcPolyMeshDetail> detail;
};

// One Recast build over cfg's bounds (the whole model, or one tile).
inline Build build_one(const rcConfig& cfg, const Geometry& g) {
  Build r;
  Stopwatch watch;
  rcContext ctx(false);
  const int nv = g.vertex_count(), nt = g.triangle_count();
  const float* verts = g.verts.data();
  const int* tris = g.tris.data();
  auto fail = [&](const char* step) {
    r.failed_step = step;
    r.seconds = watch.seconds();
    r.polys.reset();
    r.detail.reset();
    return std::move(r);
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
  if (!rcBuildRegions(&ctx, *chf, cfg.borderSize, cfg.minRegionArea, cfg.mergeRegionArea))
    return fail("rcBuildRegions");
  Owned<rcContourSet> contours(rcAllocContourSet());
  if (!rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *contours))
    return fail("rcBuildContours");
  r.polys.reset(rcAllocPolyMesh());
  if (!rcBuildPolyMesh(&ctx, *contours, cfg.maxVertsPerPoly, *r.polys)) return fail("rcBuildPolyMesh");
  r.detail.reset(rcAllocPolyMeshDetail());
  if (!rcBuildPolyMeshDetail(&ctx, *r.polys, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *r.detail))
    return fail("rcBuildPolyMeshDetail");
  r.seconds = watch.seconds();
  r.ok = true;
  return r;
}

// The tile layout of a tiled build: tiles of tile_cells x tile_cells cells
// over the whole model's grid, each with Recast's usual border.
struct TileGrid {
  rcConfig whole{};
  int tile_cells = 0, border = 0, tiles_x = 0, tiles_z = 0;
};

inline TileGrid tile_grid(const Settings& s, const Geometry& g, int tile_cells) {
  TileGrid t;
  t.whole = base_config(s, g);
  t.tile_cells = tile_cells;
  t.border = t.whole.walkableRadius + 3;
  t.tiles_x = (t.whole.width + tile_cells - 1) / tile_cells;
  t.tiles_z = (t.whole.height + tile_cells - 1) / tile_cells;
  return t;
}

inline rcConfig tile_config(const TileGrid& t, int tx, int tz) {
  rcConfig cfg = t.whole;
  cfg.tileSize = t.tile_cells;
  cfg.borderSize = t.border;
  cfg.width = cfg.height = t.tile_cells + 2 * t.border;
  cfg.bmin[0] = t.whole.bmin[0] + static_cast<float>(tx * t.tile_cells - t.border) * cfg.cs;
  cfg.bmin[2] = t.whole.bmin[2] + static_cast<float>(tz * t.tile_cells - t.border) * cfg.cs;
  cfg.bmax[0] = t.whole.bmin[0] + static_cast<float>((tx + 1) * t.tile_cells + t.border) * cfg.cs;
  cfg.bmax[2] = t.whole.bmin[2] + static_cast<float>((tz + 1) * t.tile_cells + t.border) * cfg.cs;
  return cfg;
}

// Only the triangles that overlap the tile, as Recast's demo does with its chunky mesh.
inline Geometry tile_geometry(const Geometry& g, const rcConfig& cfg) {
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
  return tile;
}

// Builds every tile that holds geometry, row by row, and hands each
// successful build to on_tile(tx, tz, cfg, build). Stops at the first failed
// tile and returns its failed step; an empty string when every tile was built.
template <typename OnTile>
std::string build_tiles(const TileGrid& t, const Geometry& g, OnTile&& on_tile) {
  for (int tz = 0; tz < t.tiles_z; ++tz)
    for (int tx = 0; tx < t.tiles_x; ++tx) {
      const rcConfig cfg = tile_config(t, tx, tz);
      const Geometry tile = tile_geometry(g, cfg);
      if (tile.tris.empty()) continue;
      Build b = build_one(cfg, tile);
      if (!b.ok) return b.failed_step;
      on_tile(tx, tz, cfg, b);
    }
  return {};
}

}  // namespace throng::recast_build
