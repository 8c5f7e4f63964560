#include "throng/navmesh/bake.hpp"

#include "throng/core/error.hpp"
#include "throng/core/progress.hpp"
#include "throng/navmesh/navigable_area.hpp"
#include "throng/navmesh/refine_bottlenecks.hpp"
#include "throng/navmesh/slice.hpp"
#include "throng/navmesh/topology.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace throng::navmesh {

namespace {

// Edges of navigable faces, each counted once: the paper's C_s and F_s counts.
void count_segments(const Triangulation& t, double& constrained, double& free_segments) {
  for (std::size_t f = 0; f < t.size(); ++f) {
    if (!t.navigable[f]) continue;
    for (int e = 0; e < 3; ++e) {
      const std::int32_t other = t.neighbours[f][e];
      const bool other_navigable = other != Triangulation::kNoNeighbour && t.navigable[static_cast<std::size_t>(other)];
      if (other_navigable && static_cast<std::size_t>(other) < f) continue;  // counted from the other side
      (t.constrained[f][e] ? constrained : free_segments) += 1;
    }
  }
}

double navigable_area_of(const Triangulation& t) {
  double area = 0;
  for (std::size_t f = 0; f < t.size(); ++f)
    if (t.navigable[f]) {
      const Vec2& a = t.vertices[t.triangles[f][0]];
      area += 0.5 * std::abs(cross(t.vertices[t.triangles[f][1]] - a, t.vertices[t.triangles[f][2]] - a));
    }
  return area;
}

void count_results(NavMesh& out, const Topology& topology) {
  double constrained = 0, free_segments = 0, triangles = 0, area = 0, generated = 0;
  for (const LevelStages& level : out.levels) {
    count_segments(level.refined, constrained, free_segments);
    for (std::uint8_t n : level.refined.navigable) triangles += n;
    for (std::uint8_t g : level.refined.vertex_generated) generated += g;
    area += level.navigable_area_m2;
  }
  double kinds[4] = {0, 0, 0, 0};
  for (std::uint32_t a : topology.arity) kinds[static_cast<int>(kind_of_arity(a))] += 1;
  auto& c = out.counts;
  c["levels"] = static_cast<double>(out.levels.size());
  c["constrained_segments"] = constrained;
  c["free_segments"] = free_segments;
  c["triangles"] = triangles;
  c["bottleneck_points"] = generated;
  c["navigable_area_m2"] = area;
  c["cells"] = static_cast<double>(out.cells.cells.size());
  c["portals"] = static_cast<double>(out.cells.portals.size());
  c["closed_cells"] = kinds[0];
  c["dead_ends"] = kinds[1];
  c["passages"] = kinds[2];
  c["crossroads"] = kinds[3];
  c["tree_nodes"] = static_cast<double>(out.tree.nodes.size());
  c["tree_depth"] = out.tree.depth;
  c["key_points"] = static_cast<double>(out.roadmap.key_points.size());
  c["roadmap_paths"] = static_cast<double>(out.roadmap.paths.size());
  c["roadmap_bytes"] = static_cast<double>(out.roadmap.memory_bytes());
}

// Vertices are single precision: beyond a million metres their spacing
// exceeds 6 cm, too coarse for doors and corridors.
constexpr double kMaxCoordinateM = 1e6;

void check_coordinates(const mesh::TriangleMesh& mesh) {
  const Aabb3 box = mesh.bounds();
  if (box.empty()) throw InputError("model has no triangles");
  const double reach = std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  if (reach >= kMaxCoordinateM) {
    char message[200];
    std::snprintf(message, sizeof message,
                  "model coordinates reach %.3g m; single-precision vertices are coarser than 6 cm beyond 1e6 m: "
                  "move the model nearer the origin",
                  reach);
    throw InputError(message);
  }
}

}  // namespace

NavMesh bake(const mesh::TriangleMesh& mesh, const BakeParams& params, BakeContext& context) {
  check(params);
  check_coordinates(mesh);
  NavMesh out;
  out.params = params;

  const SliceResult sliced = slice(mesh, params, context);
  ProgressBar progress("bake", sliced.levels.size() + 1, "levels");
  std::vector<CellMesh> level_cells;
  for (const FloorLevel& level : sliced.levels) {
    const NavigableArea area = extract_navigable_area(level, params, context);
    if (area.seeds.empty()) {  // the seeds chose other levels
      progress.update(out.levels.size());
      continue;
    }
    LevelStages stages;
    stages.height = level.height;
    stages.obstacles = level.obstacles;
    stages.cdt = area.cdt;
    stages.refined = refine_bottlenecks(area, context);
    // The area of the mesh as built: merging collinear walls (within
    // collinear_distance) can move a wall by a hair after the flood measured
    // area.area_m2, and the cells must add up to what is reported.
    stages.navigable_area_m2 = navigable_area_of(stages.refined);
    const auto index = static_cast<std::uint32_t>(level_cells.size());
    level_cells.push_back(merge_cells(stages.refined, index, level.height, context));
    out.levels.push_back(std::move(stages));
    progress.update(out.levels.size());
  }
  if (out.levels.empty())
    throw InputError(params.seeds.empty() ? "no navigable area found (no floor region is large enough)"
                                          : "no navigable area found: no seed lies on a floor of the model");

  out.cells = combine_levels(level_cells);
  Topology topology;
  {
    StageTimer timer(context, "topology");
    topology = build_topology(out.cells);
  }
  {
    StageTimer timer(context, "abstraction");
    out.tree = build_abstraction(out.cells, topology);
  }
  {
    StageTimer timer(context, "roadmap");
    out.roadmap = build_roadmap(out.cells, out.tree, params);
  }
  progress.finish();
  count_results(out, topology);
  for (const auto& [name, value] : out.counts) context.set_count(name, value);
  return out;
}

}  // namespace throng::navmesh
