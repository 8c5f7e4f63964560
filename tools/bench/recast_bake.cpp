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

Result build(const throng::mesh::TriangleMesh& model, const Settings& s) {
  // Recast is Y up: (x, y, z)_zup -> (x, z, -y).
  std::vector<float> verts;
  verts.reserve(model.positions.size() * 3);
  for (const auto& p : model.positions) verts.insert(verts.end(), {p.x(), p.z(), -p.y()});
  std::vector<int> tris;
  tris.reserve(model.triangles.size() * 3);
  for (const auto& t : model.triangles)
    for (auto i : t) tris.push_back(static_cast<int>(i));
  const int nv = static_cast<int>(model.positions.size()), nt = static_cast<int>(model.triangles.size());

  Result r;
  throng::Stopwatch watch;
  rcContext ctx(false);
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
  rcCalcBounds(verts.data(), nv, cfg.bmin, cfg.bmax);
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);

  auto fail = [&](const char* step) {
    r.failed_step = step;
    r.seconds = watch.seconds();
    return r;
  };
  Owned<rcHeightfield> solid(rcAllocHeightfield());
  if (!rcCreateHeightfield(&ctx, *solid, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    return fail("rcCreateHeightfield");
  std::vector<unsigned char> areas(static_cast<std::size_t>(nt), 0);
  rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, verts.data(), nv, tris.data(), nt, areas.data());
  if (!rcRasterizeTriangles(&ctx, verts.data(), nv, tris.data(), areas.data(), nt, *solid, cfg.walkableClimb))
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
  if (!rcBuildRegions(&ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) return fail("rcBuildRegions");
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: throng-recast-bake MODEL [--up y|z] [--cell-size M] [--agent-radius M]\n";
    return argc < 2 ? 2 : 0;
  }
  throng::mesh::ImportOptions import;
  Settings settings;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--up") import.up = throng::mesh::parse_up_axis(value);
    else if (flag == "--cell-size") settings.cell_size = std::stof(value);
    else if (flag == "--agent-radius") settings.agent_radius = std::stof(value);
    else {
      std::cerr << "error: unknown option " << flag << '\n';
      return 2;
    }
  }
  try {
    const auto model = throng::mesh::load_model(argv[1], import);
    const Result r = build(model, settings);
    nlohmann::json j = {{"model", argv[1]},       {"ok", r.ok},
                        {"seconds", r.seconds},   {"polygons", r.polygons},
                        {"area_m2", r.area},      {"largest_part_area_m2", r.largest_part_area},
                        {"cell_size", settings.cell_size}, {"agent_radius", settings.agent_radius}};
    if (!r.ok) j["failed_step"] = r.failed_step;
    std::cout << j.dump() << '\n';
  } catch (const throng::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
