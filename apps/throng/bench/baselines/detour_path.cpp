// throng-detour-path: the Detour baseline for `throng bench path`. Builds the
// Recast navmesh of a model exactly as throng-recast-bake does
// (recast_build.hpp), turns it into a Detour navmesh (one tile, or one tile
// per Recast tile with --tile-cells), and answers the path queries of a pairs
// file: per line "x0 y0 z0 x1 y1 z1" in Throng's world (metres, Z up) it runs
// findNearestPoly, findPath and findStraightPath and prints one JSON object.
// Recast and Detour are linked here and in throng-recast-bake only.
#include "recast_build.hpp"

#include "throng/core/error.hpp"
#include "throng/core/timer.hpp"
#include "throng/mesh/load_model.hpp"

#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <DetourStatus.h>
#include <Recast.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace rb = throng::recast_build;

struct NavMeshDeleter {
  void operator()(dtNavMesh* p) const { dtFreeNavMesh(p); }
  void operator()(dtNavMeshQuery* p) const { dtFreeNavMeshQuery(p); }
};
using NavMeshPtr = std::unique_ptr<dtNavMesh, NavMeshDeleter>;
using QueryPtr = std::unique_ptr<dtNavMeshQuery, NavMeshDeleter>;

// Detour's tile data of one Recast build; the caller owns the returned buffer
// (dtFree) until a dtNavMesh takes it with DT_TILE_FREE_DATA.
struct TileData {
  unsigned char* data = nullptr;
  int size = 0;
};

TileData make_tile_data(const rb::Settings& s, rb::Build& b, int tx, int tz) {
  rcPolyMesh& pm = *b.polys;
  const rcPolyMeshDetail& dm = *b.detail;
  // Detour's default query filter passes polygons with any of the flags
  // 0xffff; Recast leaves the flags at 0.
  for (int i = 0; i < pm.npolys; ++i) pm.flags[i] = pm.areas[i] == RC_NULL_AREA ? 0 : 1;
  dtNavMeshCreateParams p{};
  p.verts = pm.verts;
  p.vertCount = pm.nverts;
  p.polys = pm.polys;
  p.polyAreas = pm.areas;
  p.polyFlags = pm.flags;
  p.polyCount = pm.npolys;
  p.nvp = pm.nvp;
  p.detailMeshes = dm.meshes;
  p.detailVerts = dm.verts;
  p.detailVertsCount = dm.nverts;
  p.detailTris = dm.tris;
  p.detailTriCount = dm.ntris;
  p.walkableHeight = s.agent_height;
  p.walkableRadius = s.agent_radius;
  p.walkableClimb = s.agent_climb;
  p.tileX = tx;
  p.tileY = tz;
  p.tileLayer = 0;
  rcVcopy(p.bmin, pm.bmin);
  rcVcopy(p.bmax, pm.bmax);
  p.cs = pm.cs;
  p.ch = pm.ch;
  p.buildBvTree = true;
  TileData t;
  if (pm.npolys == 0 || !dtCreateNavMeshData(&p, &t.data, &t.size)) t = {};
  return t;
}

struct Built {
  NavMeshPtr navmesh;
  std::string failure;  // empty when built
  double seconds = 0;   // Recast build and Detour data
  int tiles = 0, polygons = 0;
};

int bits_for(int n) {  // ceil(log2(n)) for n >= 1
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  return bits;
}

Built build_single(const rb::Settings& s, const rb::Geometry& g) {
  Built out;
  throng::Stopwatch watch;
  rb::Build b = rb::build_one(rb::base_config(s, g), g);
  if (!b.ok) {
    out.failure = b.failed_step;
    return out;
  }
  out.polygons = b.polys->npolys;
  const TileData t = make_tile_data(s, b, 0, 0);
  if (!t.data) {
    out.failure = "dtCreateNavMeshData";
    return out;
  }
  NavMeshPtr nav(dtAllocNavMesh());
  if (!nav || dtStatusFailed(nav->init(t.data, t.size, DT_TILE_FREE_DATA))) {
    dtFree(t.data);
    out.failure = "dtNavMesh::init";
    return out;
  }
  out.navmesh = std::move(nav);
  out.tiles = 1;
  out.seconds = watch.seconds();
  return out;
}

Built build_tiled(const rb::Settings& s, const rb::Geometry& g, int tile_cells) {
  Built out;
  throng::Stopwatch watch;
  const rb::TileGrid grid = rb::tile_grid(s, g, tile_cells);
  // Tile and polygon bits of a 32-bit dtPolyRef, as Recast's demo shares them.
  const int tile_bits = std::min(bits_for(grid.tiles_x * grid.tiles_z), 14), poly_bits = 22 - tile_bits;
  dtNavMeshParams params{};
  rcVcopy(params.orig, grid.whole.bmin);
  params.tileWidth = params.tileHeight = static_cast<float>(tile_cells) * grid.whole.cs;
  params.maxTiles = 1 << tile_bits;
  params.maxPolys = 1 << poly_bits;
  NavMeshPtr nav(dtAllocNavMesh());
  if (!nav || dtStatusFailed(nav->init(&params))) {
    out.failure = "dtNavMesh::init";
    return out;
  }
  std::string failure = rb::build_tiles(grid, g, [&](int tx, int tz, const rcConfig&, rb::Build& b) {
    if (!out.failure.empty() || b.polys->npolys == 0) return;
    if (b.polys->npolys > params.maxPolys) {
      out.failure = "too many polygons in one tile for the dtPolyRef bits";
      return;
    }
    const TileData t = make_tile_data(s, b, tx, tz);
    if (!t.data) {
      out.failure = "dtCreateNavMeshData";
      return;
    }
    if (dtStatusFailed(nav->addTile(t.data, t.size, DT_TILE_FREE_DATA, 0, nullptr))) {
      dtFree(t.data);
      out.failure = "dtNavMesh::addTile";
      return;
    }
    ++out.tiles;
    out.polygons += b.polys->npolys;
  });
  if (out.failure.empty()) out.failure = failure;
  if (!out.failure.empty()) return out;
  out.navmesh = std::move(nav);
  out.seconds = watch.seconds();
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

constexpr int kMaxPath = 8192, kMaxStraight = 8192;

struct Query {
  bool found = false, complete = false;
  double length = 0, length_3d = 0;  // horizontal (Throng's XY plane) and along the surface
  double locate_us = 0, time_us = 0;
  double start_snap = -1, goal_snap = -1;  // horizontal distance from the asked point to Detour's nearest point
  double start_dz = 0, goal_dz = 0;        // and its height above the asked point
  int polygons = 0, points = 0;
  std::vector<std::array<double, 3>> path;  // the straight path in Throng's frame (x, y, z), Z up
};

// (x, y, z)_zup -> (x, z, -y)
std::array<float, 3> to_recast(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(z), static_cast<float>(-y)};
}

double horizontal(const float* a, const float* b) { return std::hypot(a[0] - b[0], a[2] - b[2]); }

Query run_query(const dtNavMeshQuery& query, const dtQueryFilter& filter, const std::array<float, 3>& from,
                const std::array<float, 3>& to, int repeat, std::vector<dtPolyRef>& path,
                std::vector<float>& straight) {
  static constexpr float half_extents[3] = {2, 4, 2};
  Query q;
  std::vector<double> locate_times, path_times;
  for (int r = 0; r < repeat; ++r) {
    throng::Stopwatch watch;
    dtPolyRef start_ref = 0, goal_ref = 0;
    float start[3] = {from[0], from[1], from[2]}, goal[3] = {to[0], to[1], to[2]};
    query.findNearestPoly(from.data(), half_extents, &filter, &start_ref, start);
    query.findNearestPoly(to.data(), half_extents, &filter, &goal_ref, goal);
    locate_times.push_back(watch.seconds() * 1e6);
    if (!start_ref || !goal_ref) return q;
    q.start_snap = horizontal(from.data(), start);
    q.goal_snap = horizontal(to.data(), goal);
    q.start_dz = start[1] - from[1];
    q.goal_dz = goal[1] - to[1];
    watch.restart();
    int npath = 0, nstraight = 0;
    const dtStatus status = query.findPath(start_ref, goal_ref, start, goal, &filter, path.data(), &npath, kMaxPath);
    if (dtStatusFailed(status) || npath == 0) return q;
    const dtStatus straight_status = query.findStraightPath(start, goal, path.data(), npath, straight.data(), nullptr,
                                                            nullptr, &nstraight, kMaxStraight);
    path_times.push_back(watch.seconds() * 1e6);
    if (dtStatusFailed(straight_status) || nstraight == 0) return q;
    q.found = true;
    q.complete = !dtStatusDetail(status, DT_PARTIAL_RESULT) && path[static_cast<std::size_t>(npath - 1)] == goal_ref;
    q.polygons = npath;
    q.points = nstraight;
    q.length = q.length_3d = 0;
    q.path.clear();
    for (int i = 0; i < nstraight; ++i) {
      const float* p = &straight[static_cast<std::size_t>(3 * i)];
      q.path.push_back({p[0], -p[2], p[1]});
    }
    for (int i = 1; i < nstraight; ++i) {
      const float* a = &straight[static_cast<std::size_t>(3 * (i - 1))];
      const float* b = &straight[static_cast<std::size_t>(3 * i)];
      q.length += horizontal(a, b);
      q.length_3d += std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    }
  }
  q.locate_us = median(locate_times);
  q.time_us = median(path_times);
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: throng-detour-path MODEL --pairs PAIRS.txt [--up y|z] [--agent-radius M] [--tile-cells N]"
                 " [--repeat N] [--points 1]\n"
                 "  PAIRS.txt: one query per line, \"x0 y0 z0 x1 y1 z1\" in metres, Z up\n";
    return argc < 2 ? 2 : 0;
  }
  throng::mesh::ImportOptions import;
  rb::Settings settings;
  int tile_cells = 0, repeat = 1;
  bool with_points = false;
  std::string pairs_file;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--up")
      import.up = throng::mesh::parse_up_axis(value);
    else if (flag == "--pairs")
      pairs_file = value;
    else if (flag == "--agent-radius")
      settings.agent_radius = std::stof(value);
    else if (flag == "--tile-cells")
      tile_cells = std::stoi(value);
    else if (flag == "--repeat")
      repeat = std::max(1, std::stoi(value));
    else if (flag == "--points")
      with_points = value != "0";
    else {
      std::cerr << "error: unknown option " << flag << '\n';
      return 2;
    }
  }
  if (pairs_file.empty()) {
    std::cerr << "error: --pairs is required\n";
    return 2;
  }
  try {
    std::ifstream pairs(pairs_file);
    if (!pairs) throw throng::InputError(pairs_file, "cannot open file");
    const auto model = throng::mesh::load_model(argv[1], import);
    const rb::Geometry g = rb::to_recast(model);
    const Built built = tile_cells > 0 ? build_tiled(settings, g, tile_cells) : build_single(settings, g);
    if (!built.failure.empty()) {
      std::cerr << "error: the Recast/Detour build failed at " << built.failure << '\n';
      return 1;
    }
    std::cerr << "detour navmesh: " << built.tiles << " tiles, " << built.polygons << " polygons, " << built.seconds
              << " s\n";
    QueryPtr query(dtAllocNavMeshQuery());
    // 65535 search nodes, the most Detour's 16-bit node index allows.
    if (!query || dtStatusFailed(query->init(built.navmesh.get(), 65535))) {
      std::cerr << "error: dtNavMeshQuery::init failed\n";
      return 1;
    }
    const dtQueryFilter filter;
    std::vector<dtPolyRef> path(kMaxPath);
    std::vector<float> straight(3 * kMaxStraight);
    std::string line;
    int line_number = 0;
    while (std::getline(pairs, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream in(line);
      double v[6] = {};
      for (double& x : v)
        if (!(in >> x)) throw throng::InputError(pairs_file, "expected x0 y0 z0 x1 y1 z1", line_number);
      const Query q =
          run_query(*query, filter, to_recast(v[0], v[1], v[2]), to_recast(v[3], v[4], v[5]), repeat, path, straight);
      nlohmann::json j = {{"found", q.found},
                          {"length_m", q.found ? nlohmann::json(q.length) : nlohmann::json()},
                          {"length_3d_m", q.found ? nlohmann::json(q.length_3d) : nlohmann::json()},
                          {"complete", q.complete},
                          {"time_us", q.time_us},
                          {"locate_us", q.locate_us},
                          {"start_snap_m", q.start_snap},
                          {"goal_snap_m", q.goal_snap},
                          {"start_dz_m", q.start_dz},
                          {"goal_dz_m", q.goal_dz},
                          {"polygons", q.polygons},
                          {"points", q.points}};
      if (with_points) j["points"] = q.path;
      std::cout << j.dump() << '\n';
    }
  } catch (const throng::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
