#include "throng/navmesh/slice.hpp"

// Stage 1 of the bake, L&D 2004 §3.1 ("2D map extraction"): the 3D model is
// reduced to 2D obstacle segments per floor level.
//
//   1. rays:      one vertical ray per grid cell collects every walkable hit
//                 below it (Embree, one traversal per column: a filter
//                 function records and rejects each hit so traversal goes on);
//                 hits closer than the step height merge into one sample.
//   2. levels:    samples of 4-neighbour cells within the step height are
//                 joined (union-find); large enough components are levels.
//   3. obstacles: every triangle that is not floor of a level is clipped to
//                 the level's slab [floor + step, floor + head] and projected
//                 to XY; where the level's floor ends the cell edge is a
//                 border.
//
// Embree works in float: the scene is built around a local origin (the centre
// of the model's bounds) so that models far from the world origin keep their
// precision; everything handed back is in world coordinates, in double.

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace throng::navmesh {
namespace {

constexpr double kMinSegmentLength = 1e-6;   // [m] shorter projected edges carry no outline
constexpr double kVerticalTolerance = 1e-6;  // [m] a triangle this thin in XY is a vertical face
constexpr double kHeightTolerance = 1e-9;    // [m] slack on step-height comparisons
constexpr std::size_t kMaxColumns = std::size_t{1} << 30;
constexpr std::uint32_t kNoLevel = std::numeric_limits<std::uint32_t>::max();

// ------------------------------------------------------------------ Embree

struct DeviceRelease {
  void operator()(RTCDeviceTy* device) const { rtcReleaseDevice(device); }
};
struct SceneRelease {
  void operator()(RTCSceneTy* scene) const { rtcReleaseScene(scene); }
};
struct GeometryRelease {
  void operator()(RTCGeometryTy* geometry) const { rtcReleaseGeometry(geometry); }
};
using EmbreeDevice = std::unique_ptr<RTCDeviceTy, DeviceRelease>;
using EmbreeScene = std::unique_ptr<RTCSceneTy, SceneRelease>;
using EmbreeGeometry = std::unique_ptr<RTCGeometryTy, GeometryRelease>;

void check_embree(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("slice: Embree failed to ") + what + " (error " +
                             std::to_string(static_cast<int>(error)) + ")");
}

// The plane of a walkable triangle as a height field over XY, in local
// coordinates: z = z0 + gx (x - x0) + gy (y - y0). Evaluating it in double at
// the cell centre gives exact floor heights (a flat floor at 0 comes out at
// 0, not at the float hit distance of the ray).
struct FloorPlane {
  double x0 = 0, y0 = 0, z0 = 0, gx = 0, gy = 0;
  bool walkable = false;
  double height_at(double x, double y) const { return z0 + gx * (x - x0) + gy * (y - y0); }
};

// Rays go in packets of consecutive columns of a row: vertical rays this
// close together traverse the BVH almost alike.
using RayPacket = RTCRayHit8;
constexpr std::size_t kPacket = 8;
void intersect_packet(const int* valid, RTCScene scene, RTCIntersectContext* context, RayPacket* rays) {
  rtcIntersect8(valid, scene, context, rays);
}

// What the filter function needs: the floor planes, the cell centre each ray
// of the packet was cast from and where to put the heights it finds. Embree
// hands the filter a pointer to `context`, the first member of this
// standard-layout struct; the ray's id says which ray of the packet it is
// (Embree may reorder packets before calling filters).
// A walkable surface found by a ray: its height and its slope, so that
// neighbouring samples on a ramp or a hill are told apart from a ledge.
struct FloorHit {
  double z = 0;          // local height [m]
  float gx = 0, gy = 0;  // dz/dx, dz/dy of the surface
};

struct HitCollector {
  RTCIntersectContext context;
  const FloorPlane* planes = nullptr;
  std::array<double, kPacket> x{}, y{};                           // local XY of each ray
  std::array<std::vector<FloorHit>, kPacket>* heights = nullptr;  // each walkable hit
};

// Records the walkable hits and rejects every hit, so that one traversal
// finds all surfaces along the ray.
void collect_walkable_hit(const RTCFilterFunctionNArguments* args) {
  const auto* collector = reinterpret_cast<const HitCollector*>(args->context);
  for (unsigned lane = 0; lane < args->N; ++lane) {
    if (args->valid[lane] != -1) continue;
    const FloorPlane& plane = collector->planes[RTCHitN_primID(args->hit, args->N, lane)];
    if (plane.walkable) {
      const unsigned ray = RTCRayN_id(args->ray, args->N, lane);
      (*collector->heights)[ray].push_back({plane.height_at(collector->x[ray], collector->y[ray]),
                                            static_cast<float>(plane.gx), static_cast<float>(plane.gy)});
    }
    args->valid[lane] = 0;
  }
}

// The mesh in local float coordinates, with the hit-collecting filter.
struct RayScene {
  EmbreeDevice device;  // declared first, so destroyed after the scene
  EmbreeScene scene;
};

RayScene build_ray_scene(const mesh::TriangleMesh& mesh, const Vec3& origin) {
  RayScene result;
  result.device.reset(rtcNewDevice(nullptr));
  if (!result.device) throw std::runtime_error("slice: Embree could not create a device");
  RTCDevice device = result.device.get();
  result.scene.reset(rtcNewScene(device));
  check_embree(device, "create a scene");
  // Robust: cell centres often fall exactly on shared triangle edges (grid-aligned models).
  rtcSetSceneFlags(result.scene.get(), RTC_SCENE_FLAG_ROBUST);

  EmbreeGeometry geometry(rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE));
  check_embree(device, "create the triangle geometry");
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
      geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), mesh.triangle_count()));
  check_embree(device, "allocate the mesh buffers");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 local = mesh.positions[v].cast<double>() - origin;
    for (int k = 0; k < 3; ++k) vertices[3 * v + static_cast<std::size_t>(k)] = static_cast<float>(local[k]);
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (std::size_t k = 0; k < 3; ++k) indices[3 * t + k] = mesh.triangles[t][k];
  rtcSetGeometryIntersectFilterFunction(geometry.get(), collect_walkable_hit);
  rtcCommitGeometry(geometry.get());
  rtcAttachGeometry(result.scene.get(), geometry.get());
  rtcCommitScene(result.scene.get());
  check_embree(device, "build the BVH");
  return result;
}

// -------------------------------------------------------------- the grid

// Cells of the ray grid over the model's XY bounds, anchored at its minimum
// corner (so a model moved by any offset is sampled at the same places).
struct Grid {
  double x0 = 0, y0 = 0;  // world corner of cell (0, 0) [m]
  double cell = 1;        // [m]
  std::size_t nx = 0, ny = 0;

  std::size_t columns() const { return nx * ny; }
  std::size_t column(std::size_t i, std::size_t j) const { return j * nx + i; }
  double x_line(std::size_t i) const { return x0 + static_cast<double>(i) * cell; }
  double y_line(std::size_t j) const { return y0 + static_cast<double>(j) * cell; }
  double x_centre(std::size_t i) const { return x0 + (static_cast<double>(i) + 0.5) * cell; }
  double y_centre(std::size_t j) const { return y0 + (static_cast<double>(j) + 0.5) * cell; }
  std::size_t x_index(double x) const { return clamp_index((x - x0) / cell, nx); }
  std::size_t y_index(double y) const { return clamp_index((y - y0) / cell, ny); }

  static std::size_t clamp_index(double u, std::size_t n) {
    if (!(u > 0)) return 0;
    return std::min(static_cast<std::size_t>(u), n - 1);
  }
};

std::size_t cells_across(double extent, double cell) {
  const double u = extent / cell;
  // Casting a value beyond size_t is undefined: refuse absurd grids here.
  if (!(u < static_cast<double>(kMaxColumns)))
    throw InputError("the model is too large for cell_size " + std::to_string(cell) + " m (more than 2^30 cells across)");
  // A footprint of exactly k cells stays k cells despite rounding noise.
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(u - 1e-9 * std::max(1.0, u))));
}

Grid make_grid(const Aabb3& bounds, double cell) {
  Grid grid;
  grid.x0 = bounds.min.x();
  grid.y0 = bounds.min.y();
  grid.cell = cell;
  grid.nx = cells_across(bounds.max.x() - bounds.min.x(), cell);
  grid.ny = cells_across(bounds.max.y() - bounds.min.y(), cell);
  if (grid.nx > kMaxColumns / grid.ny) {
    std::ostringstream message;
    message << "model footprint " << bounds.max.x() - bounds.min.x() << " x " << bounds.max.y() - bounds.min.y()
            << " m is too large for cell_size " << cell << " m";
    throw InputError(message.str());
  }
  return grid;
}

// ------------------------------------------------------ stage 1: the rays

// Floor samples of every column, highest first within a column, heights in
// local coordinates: column c owns samples [first[c], first[c + 1]).
struct ColumnFloors {
  std::vector<std::uint32_t> first;
  std::vector<double> height;
  std::vector<float> gx, gy;  // slope of the surface of each sample

  std::size_t begin(std::size_t c) const { return first[c]; }
  std::size_t end(std::size_t c) const { return first[c + 1]; }
  std::size_t samples() const { return height.size(); }
};

// Hits closer than the step height are one floor (a slab's top and bottom,
// a rug on a floor): keep the highest of each such run (L&D 2004 §3.1).
struct RowFloors {
  std::vector<std::uint32_t> count;  // per column of the row
  std::vector<double> height;
  std::vector<float> gx, gy;
};

void merge_column_hits(std::vector<FloorHit>& hits, double step, RowFloors& out) {
  // Highest first; equal heights by slope, so the order never depends on Embree's.
  std::sort(hits.begin(), hits.end(), [](const FloorHit& a, const FloorHit& b) {
    return std::tie(a.z, a.gx, a.gy) > std::tie(b.z, b.gx, b.gy);
  });
  for (std::size_t k = 0; k < hits.size(); ++k)
    if (k == 0 || hits[k - 1].z - hits[k].z > step + kHeightTolerance) {
      out.height.push_back(hits[k].z);
      out.gx.push_back(hits[k].gx);
      out.gy.push_back(hits[k].gy);
    }
}

RowFloors cast_row(RTCScene scene, const std::vector<FloorPlane>& planes, const Grid& grid, const Vec3& origin,
                   float top, double step, std::size_t j) {
  RowFloors row;
  row.count.resize(grid.nx);
  std::array<std::vector<FloorHit>, kPacket> hits;
  HitCollector collector;
  rtcInitIntersectContext(&collector.context);
  collector.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  collector.planes = planes.data();
  collector.heights = &hits;
  collector.y.fill(grid.y_centre(j) - origin.y());
  for (std::size_t i0 = 0; i0 < grid.nx; i0 += kPacket) {
    alignas(32) RayPacket rays{};
    alignas(32) std::array<int, kPacket> valid{};  // Embree reads the mask with aligned loads
    const std::size_t n = std::min(kPacket, grid.nx - i0);
    for (std::size_t k = 0; k < n; ++k) {
      collector.x[k] = grid.x_centre(i0 + k) - origin.x();
      hits[k].clear();
      valid[k] = -1;
      rays.ray.org_x[k] = static_cast<float>(collector.x[k]);
      rays.ray.org_y[k] = static_cast<float>(collector.y[k]);
      rays.ray.org_z[k] = top;
      rays.ray.dir_z[k] = -1.0f;
      rays.ray.tfar[k] = std::numeric_limits<float>::infinity();
      rays.ray.mask[k] = ~0u;
      rays.ray.id[k] = static_cast<unsigned>(k);
      rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rays.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    intersect_packet(valid.data(), scene, &collector.context, &rays);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t before = row.height.size();
      merge_column_hits(hits[k], step, row);
      row.count[i0 + k] = static_cast<std::uint32_t>(row.height.size() - before);
    }
  }
  return row;
}

// One ray per column; each row writes only its own slot, so the result does
// not depend on the thread count.
ColumnFloors cast_floor_rays(RTCScene scene, const std::vector<FloorPlane>& planes, const Grid& grid,
                             const Vec3& origin, float top, double step) {
  std::vector<RowFloors> rows(grid.ny);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.ny), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t j = range.begin(); j != range.end(); ++j)
      rows[j] = cast_row(scene, planes, grid, origin, top, step, j);
  });
  std::size_t total = 0;
  for (const RowFloors& row : rows) total += row.height.size();
  if (total >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("model has too many floor samples for cell_size; use a larger cell_size");
  ColumnFloors floors;
  floors.first.resize(grid.columns() + 1);
  floors.height.reserve(total);
  floors.gx.reserve(total);
  floors.gy.reserve(total);
  for (std::size_t j = 0; j < grid.ny; ++j) {
    auto at = static_cast<std::uint32_t>(floors.height.size());
    for (std::size_t i = 0; i < grid.nx; ++i) {
      floors.first[grid.column(i, j)] = at;
      at += rows[j].count[i];
    }
    floors.height.insert(floors.height.end(), rows[j].height.begin(), rows[j].height.end());
    floors.gx.insert(floors.gx.end(), rows[j].gx.begin(), rows[j].gx.end());
    floors.gy.insert(floors.gy.end(), rows[j].gy.begin(), rows[j].gy.end());
    rows[j] = {};  // keeps the peak memory near one copy of the samples
  }
  floors.first[grid.columns()] = static_cast<std::uint32_t>(total);
  return floors;
}

// Floor faces up, by the model's winding, as in Recast: the underside of a
// slab or a bridge deck is no floor. `two_sided` also takes surfaces facing
// down, for models whose winding is flipped.
std::vector<FloorPlane> floor_planes(const mesh::TriangleMesh& mesh, const Vec3& origin, double min_normal_z,
                                     bool two_sided) {
  std::vector<FloorPlane> planes(mesh.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangle_count()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t t = range.begin(); t != range.end(); ++t) {
                        Vec3 n = mesh.normal(t);
                        if (two_sided && n.z() < 0) n = -n;
                        if (n.z() < min_normal_z || n.z() <= 0) continue;
                        const Vec3 a = mesh.positions[mesh.triangles[t][0]].cast<double>() - origin;
                        planes[t] = {a.x(), a.y(), a.z(), -n.x() / n.z(), -n.y() / n.z(), true};
                      }
                    });
  return planes;
}

// ----------------------------------------------------- stage 2: the levels

// Union-find whose root is the smallest member, so that components come out
// numbered in scan order whatever the order of the unions.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t{0}); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }
  // Numbers the sets 0, 1, ... in the order of their first member and
  // returns each element's number, reusing the parent array (the sets are
  // consumed). A parent always precedes its children, so in one pass in
  // order every parent already points at its root, and in a second every
  // root already holds its number when its members come.
  std::vector<std::uint32_t> component_numbers() {
    for (std::uint32_t x = 0; x < parent_.size(); ++x) parent_[x] = parent_[parent_[x]];
    std::uint32_t next = 0;
    for (std::uint32_t x = 0; x < parent_.size(); ++x) parent_[x] = parent_[x] == x ? next++ : parent_[parent_[x]];
    return std::move(parent_);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Two samples of neighbouring columns are the same floor when their heights
// differ by at most the step height, plus what the surface's own slope
// climbs over one cell: a 40-degree hill rises 0.42 m per 0.5 m cell without
// any step in it, while a ledge on flat ground still parts at the step height.
double allowed_climb(const ColumnFloors& floors, std::size_t s, std::size_t t, bool along_x, double cell,
                     double step) {
  const float slope_s = along_x ? floors.gx[s] : floors.gy[s];
  const float slope_t = along_x ? floors.gx[t] : floors.gy[t];
  return step + kHeightTolerance + cell * std::max(std::abs(slope_s), std::abs(slope_t));
}

void join_columns(const ColumnFloors& floors, std::size_t c, std::size_t d, bool along_x, double cell, double step,
                  DisjointSets& sets) {
  for (std::size_t s = floors.begin(c); s < floors.end(c); ++s)
    for (std::size_t t = floors.begin(d); t < floors.end(d); ++t)
      if (std::abs(floors.height[s] - floors.height[t]) <= allowed_climb(floors, s, t, along_x, cell, step))
        sets.unite(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(t));
}

struct Components {
  std::vector<std::uint32_t> of_sample;  // component of each floor sample
  std::vector<std::size_t> size;         // samples (cells) per component
};

// Samples of 4-neighbour columns whose heights differ by at most the step
// height walk into each other: each connected set is a candidate level.
Components label_components(const Grid& grid, const ColumnFloors& floors, double step) {
  DisjointSets sets(floors.samples());
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.column(i, j);
      if (i + 1 < grid.nx) join_columns(floors, c, c + 1, true, grid.cell, step, sets);
      if (j + 1 < grid.ny) join_columns(floors, c, c + grid.nx, false, grid.cell, step, sets);
    }
  Components components;
  components.of_sample = sets.component_numbers();
  for (std::uint32_t k : components.of_sample) {
    if (k == components.size.size()) components.size.push_back(0);
    ++components.size[k];
  }
  return components;
}

// The kept components, with what later passes need to look a sample's level up.
struct Levels {
  std::vector<FloorLevel> levels;
  std::vector<std::uint32_t> of_component;  // kNoLevel for dropped components
  struct CellRange {
    std::size_t i_min, i_max, j_min, j_max;
  };
  std::vector<CellRange> cells;  // per level, inclusive
  const Components* components = nullptr;

  std::uint32_t of_sample(std::size_t s) const { return of_component[components->of_sample[s]]; }
};

[[noreturn]] void throw_no_floor(const BakeParams& params) {
  std::ostringstream message;
  message << "model has no walkable floor (no upward surface within " << params.max_slope_deg
          << " degrees of horizontal with at least " << params.min_region_area << " m2 of connected area)";
  throw InputError(message.str());
}

double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Keeps components large in absolute terms and relative to the largest one:
// roofs, desk tops and wall tops are floor too, but not where people walk.
Levels select_levels(const Grid& grid, const ColumnFloors& floors, const Components& components,
                     const BakeParams& params, double origin_z) {
  const double cell_area = grid.cell * grid.cell;
  const std::size_t largest =
      components.size.empty() ? 0 : *std::max_element(components.size.begin(), components.size.end());
  const double largest_area = static_cast<double>(largest) * cell_area;
  std::vector<std::uint32_t> kept(components.size.size(), kNoLevel);
  std::uint32_t count = 0;
  for (std::size_t k = 0; k < components.size.size(); ++k) {
    const double area = static_cast<double>(components.size[k]) * cell_area;
    if (area >= params.min_region_area && area >= params.min_region_fraction * largest_area) kept[k] = count++;
  }
  Levels result;
  result.components = &components;
  if (count == 0) return result;

  std::vector<std::vector<double>> heights(count);
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (kept[k] != kNoLevel) heights[kept[k]].reserve(components.size[k]);
  std::vector<Levels::CellRange> cells(
      count, {std::numeric_limits<std::size_t>::max(), 0, std::numeric_limits<std::size_t>::max(), 0});
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = floors.begin(c); s < floors.end(c); ++s) {
        const std::uint32_t k = kept[components.of_sample[s]];
        if (k == kNoLevel) continue;
        heights[k].push_back(floors.height[s]);
        Levels::CellRange& r = cells[k];
        r.i_min = std::min(r.i_min, i);
        r.i_max = std::max(r.i_max, i);
        r.j_min = std::min(r.j_min, j);
        r.j_max = std::max(r.j_max, j);
      }
    }

  std::vector<FloorLevel> unsorted(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    FloorLevel& level = unsorted[k];
    const auto [lo, hi] = std::minmax_element(heights[k].begin(), heights[k].end());
    level.min_height = origin_z + *lo;
    level.max_height = origin_z + *hi;
    level.floor_area = static_cast<double>(heights[k].size()) * cell_area;
    level.height = origin_z + median(heights[k]);
    level.bounds.add(Vec2(grid.x_line(cells[k].i_min), grid.y_line(cells[k].j_min)));
    level.bounds.add(Vec2(grid.x_line(cells[k].i_max + 1), grid.y_line(cells[k].j_max + 1)));
  }
  // The header's order: by height, then by the bounds' minimum corner.
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const FloorLevel &la = unsorted[a], &lb = unsorted[b];
    if (la.height != lb.height) return la.height < lb.height;
    if (la.bounds.min.x() != lb.bounds.min.x()) return la.bounds.min.x() < lb.bounds.min.x();
    if (la.bounds.min.y() != lb.bounds.min.y()) return la.bounds.min.y() < lb.bounds.min.y();
    return a < b;
  });
  std::vector<std::uint32_t> rank(count);
  for (std::uint32_t r = 0; r < count; ++r) rank[order[r]] = r;

  result.of_component.resize(components.size.size(), kNoLevel);
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (kept[k] != kNoLevel) result.of_component[k] = rank[kept[k]];
  result.levels.resize(count);
  result.cells.resize(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    result.levels[rank[k]] = std::move(unsorted[k]);
    result.cells[rank[k]] = cells[k];
  }
  return result;
}

// Automatic flood seeds: one sample per block of cells, so that every part of
// a level bigger than a block has one, with a few thousand at most. Within a
// block, a cell with head room (nothing walkable within head height above:
// not under a desk) nearest the block's centre is preferred.
void choose_seed_samples(const Grid& grid, const ColumnFloors& floors, Levels& levels, double head) {
  struct Candidate {
    std::size_t column = std::numeric_limits<std::size_t>::max();
    bool blocked = true;
    double distance2 = std::numeric_limits<double>::infinity();
  };
  constexpr double kBlockMetres = 2.0, kMaxSeeds = 3000.0;
  std::vector<std::size_t> block(levels.levels.size());
  std::vector<std::size_t> blocks_x(levels.levels.size());
  std::vector<std::vector<Candidate>> candidates(levels.levels.size());
  for (std::size_t k = 0; k < levels.levels.size(); ++k) {
    const double cells = levels.levels[k].floor_area / (grid.cell * grid.cell);
    block[k] = static_cast<std::size_t>(
        std::max({1.0, std::ceil(kBlockMetres / grid.cell), std::ceil(std::sqrt(cells / kMaxSeeds))}));
    const Levels::CellRange& r = levels.cells[k];
    blocks_x[k] = (r.i_max - r.i_min) / block[k] + 1;
    candidates[k].resize(blocks_x[k] * ((r.j_max - r.j_min) / block[k] + 1));
  }
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = floors.begin(c); s < floors.end(c); ++s) {
        const std::uint32_t k = levels.of_sample(s);
        if (k == kNoLevel) continue;
        const Levels::CellRange& r = levels.cells[k];
        const std::size_t b = block[k], bi = (i - r.i_min) / b, bj = (j - r.j_min) / b;
        const double half = static_cast<double>(b - 1) / 2;
        const double di = static_cast<double>(i - r.i_min - bi * b) - half;
        const double dj = static_cast<double>(j - r.j_min - bj * b) - half;
        const bool blocked = s > floors.begin(c) && floors.height[s - 1] - floors.height[s] < head;
        Candidate& best = candidates[k][bj * blocks_x[k] + bi];
        const double d2 = di * di + dj * dj;
        if (std::make_pair(blocked, d2) < std::make_pair(best.blocked, best.distance2)) best = {c, blocked, d2};
      }
    }
  for (std::size_t k = 0; k < levels.levels.size(); ++k)
    for (const Candidate& candidate : candidates[k])
      if (candidate.column != std::numeric_limits<std::size_t>::max())
        levels.levels[k].samples.emplace_back(grid.x_centre(candidate.column % grid.nx),
                                              grid.y_centre(candidate.column / grid.nx));
}

// -------------------------------------------------- stage 3: the borders

// A unit edge of the grid where a level's floor ends: on the grid line
// `line` (x = line if vertical, y = line otherwise), across cell `cell`.
struct BorderPiece {
  std::uint32_t level;
  bool vertical;
  std::uint32_t line, cell;
  auto key() const { return std::make_tuple(level, vertical, line, cell); }
  bool operator<(const BorderPiece& o) const { return key() < o.key(); }
  bool operator==(const BorderPiece& o) const { return key() == o.key(); }
};

// Whether column c has a floor that sample `s` walks onto (see allowed_climb).
bool has_floor_within(const ColumnFloors& floors, std::size_t c, std::size_t s, bool along_x, double cell,
                      double step) {
  for (std::size_t t = floors.begin(c); t < floors.end(c); ++t)
    if (std::abs(floors.height[t] - floors.height[s]) <= allowed_climb(floors, s, t, along_x, cell, step)) return true;
  return false;
}

// Where the floor ends, is missing, or climbs or drops more than the step
// height between two cells, the shared cell edge bounds the level (L&D 2004
// §3.1: the navigable area is closed by the limits of the floor).
void find_border_pieces(const Grid& grid, const ColumnFloors& floors, const Levels& levels, std::size_t j, double step,
                        std::vector<BorderPiece>& out) {
  const auto u32 = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
  for (std::size_t i = 0; i < grid.nx; ++i) {
    const std::size_t c = grid.column(i, j);
    for (std::size_t s = floors.begin(c); s < floors.end(c); ++s) {
      const std::uint32_t k = levels.of_sample(s);
      if (k == kNoLevel) continue;
      const double cell = grid.cell;
      if (i == 0 || !has_floor_within(floors, c - 1, s, true, cell, step)) out.push_back({k, true, u32(i), u32(j)});
      if (i + 1 == grid.nx || !has_floor_within(floors, c + 1, s, true, cell, step))
        out.push_back({k, true, u32(i + 1), u32(j)});
      if (j == 0 || !has_floor_within(floors, c - grid.nx, s, false, cell, step))
        out.push_back({k, false, u32(j), u32(i)});
      if (j + 1 == grid.ny || !has_floor_within(floors, c + grid.nx, s, false, cell, step))
        out.push_back({k, false, u32(j + 1), u32(i)});
    }
  }
}

// Consecutive pieces on one grid line become one segment (a straight ground
// edge of 1.3 km is one segment, not 2,600).
void merge_border_pieces(const Grid& grid, std::vector<BorderPiece>& pieces, std::vector<FloorLevel>& levels) {
  std::sort(pieces.begin(), pieces.end());
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  for (std::size_t a = 0; a < pieces.size();) {
    std::size_t b = a + 1;
    while (b < pieces.size() && pieces[b].level == pieces[a].level && pieces[b].vertical == pieces[a].vertical &&
           pieces[b].line == pieces[a].line && pieces[b].cell == pieces[b - 1].cell + 1)
      ++b;
    const BorderPiece& p = pieces[a];
    const std::size_t from = p.cell, to = pieces[b - 1].cell + 1;
    Segment2 segment =
        p.vertical ? Segment2{Vec2(grid.x_line(p.line), grid.y_line(from)), Vec2(grid.x_line(p.line), grid.y_line(to))}
                   : Segment2{Vec2(grid.x_line(from), grid.y_line(p.line)), Vec2(grid.x_line(to), grid.y_line(p.line))};
    levels[p.level].obstacles.push_back(segment);
    a = b;
  }
}

void add_borders(const Grid& grid, const ColumnFloors& floors, Levels& levels, double step) {
  std::vector<std::vector<BorderPiece>> rows(grid.ny);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.ny), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t j = range.begin(); j != range.end(); ++j)
      find_border_pieces(grid, floors, levels, j, step, rows[j]);
  });
  std::vector<BorderPiece> pieces;
  for (const auto& row : rows) pieces.insert(pieces.end(), row.begin(), row.end());
  merge_border_pieces(grid, pieces, levels.levels);
}

// ------------------------------------------------ stage 3: the obstacles

// The part of a triangle between two horizontal planes, as a convex polygon.
struct SlabPolygon {
  std::array<Vec3, 8> vertices;
  std::size_t size = 0;
  void push(const Vec3& v) { vertices[size++] = v; }
};

bool lexicographic_less(const Vec3& a, const Vec3& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

// A vertex of a triangle with its height above the level's floor there.
struct Lifted {
  Vec3 p;
  double above;  // [m] height over the floor under p
};

// Where edge a-b is `level` metres above the floor (the height over the
// floor is linear along the edge). Computed from the endpoints in a fixed
// order, so the two triangles sharing an edge get the same point and the
// projected outline stays closed.
Vec3 crossing(Lifted a, Lifted b, double level) {
  if (lexicographic_less(b.p, a.p)) std::swap(a, b);
  const double t = (level - a.above) / (b.above - a.above);
  return a.p + t * (b.p - a.p);
}

// Walks the triangle's edges: every vertex inside the slab [lo, hi] above the
// floor and every crossing of its bounds, in order along the edge, is a
// vertex of the clipped polygon (the triangle and the slab are both convex).
SlabPolygon clip_to_slab(const std::array<Lifted, 3>& triangle, double lo, double hi) {
  SlabPolygon polygon;
  for (std::size_t e = 0; e < 3; ++e) {
    const Lifted& a = triangle[e];
    const Lifted& b = triangle[(e + 1) % 3];
    if (a.above >= lo && a.above <= hi) polygon.push(a.p);
    const bool crosses_lo = (a.above < lo && b.above > lo) || (a.above > lo && b.above < lo);
    const bool crosses_hi = (a.above < hi && b.above > hi) || (a.above > hi && b.above < hi);
    const bool upward = b.above > a.above;
    if (crosses_lo && (upward || !crosses_hi)) polygon.push(crossing(a, b, lo));
    if (crosses_hi) polygon.push(crossing(a, b, hi));
    if (crosses_lo && !upward && crosses_hi) polygon.push(crossing(a, b, lo));
  }
  return polygon;
}

// A vertical face projects to part of the segment p-q (two of the
// triangle's projected vertices): [s0, s1] along it. Faces split into
// triangles share p-q, so their parts merge back into one exact segment.
struct FaceInterval {
  std::uint32_t level;
  Vec2 p, q;
  double s0, s1;
};

struct LevelSegment {
  std::uint32_t level;
  Segment2 segment;
};

struct ObstacleParts {
  std::vector<LevelSegment> segments;
  std::vector<FaceInterval> intervals;
};

// The projected extreme pair of a triangle that is a segment in XY, or
// nothing when the triangle has area in XY.
std::optional<std::pair<Vec2, Vec2>> vertical_face(const std::array<Vec3, 3>& triangle) {
  std::size_t best = 0;
  double best_length = -1;
  for (std::size_t e = 0; e < 3; ++e) {
    const double length = (triangle[(e + 1) % 3] - triangle[e]).head<2>().squaredNorm();
    if (length > best_length) best_length = length, best = e;
  }
  const Vec2 p = triangle[best].head<2>(), q = triangle[(best + 1) % 3].head<2>();
  const Vec2 r = triangle[(best + 2) % 3].head<2>();
  const double length = std::sqrt(best_length);
  if (length > 0 && std::abs(cross(q - p, r - p)) / length > kVerticalTolerance) return std::nullopt;
  return std::make_pair(p, q);
}

void emit_projection(std::uint32_t level, const std::array<Vec3, 3>& triangle, const SlabPolygon& polygon,
                     ObstacleParts& out) {
  if (polygon.size < 2) return;
  if (const auto face = vertical_face(triangle)) {
    auto [p, q] = *face;
    const Vec2 pq = q - p;
    const double length2 = pq.squaredNorm();
    if (length2 <= kMinSegmentLength * kMinSegmentLength) return;
    double s0 = 1, s1 = 0;
    for (std::size_t k = 0; k < polygon.size; ++k) {
      const double s = std::clamp((polygon.vertices[k].head<2>() - p).dot(pq) / length2, 0.0, 1.0);
      s0 = std::min(s0, s);
      s1 = std::max(s1, s);
    }
    const bool swap = std::tie(q.x(), q.y()) < std::tie(p.x(), p.y());
    if (swap)
      out.intervals.push_back({level, q, p, 1 - s1, 1 - s0});
    else
      out.intervals.push_back({level, p, q, s0, s1});
    return;
  }
  for (std::size_t k = 0; k < polygon.size; ++k) {
    const Segment2 edge{polygon.vertices[k].head<2>(), polygon.vertices[(k + 1) % polygon.size].head<2>()};
    if (edge.length() > kMinSegmentLength) out.segments.push_back({level, edge});
  }
}

// What the obstacle pass reads: the grid, the samples and their levels, all
// in local coordinates except the triangles' vertices, which are world.
struct ObstacleInput {
  const mesh::TriangleMesh& mesh;
  const Grid& grid;
  const ColumnFloors& floors;
  const Levels& levels;
  const std::vector<FloorPlane>& planes;
  Vec3 origin;
  double step, head;
};

// The levels with floor among the cells under a box, with their lowest floor there.
struct LevelRange {
  std::uint32_t level;
  double lo;
};

void floor_ranges_under(const ObstacleInput& in, const Aabb2& box, std::vector<LevelRange>& out) {
  out.clear();
  const Grid& grid = in.grid;
  const std::size_t i0 = grid.x_index(box.min.x()), i1 = grid.x_index(box.max.x());
  const std::size_t j0 = grid.y_index(box.min.y()), j1 = grid.y_index(box.max.y());
  for (std::size_t j = j0; j <= j1; ++j)
    for (std::size_t i = i0; i <= i1; ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = in.floors.begin(c); s < in.floors.end(c); ++s) {
        const std::uint32_t k = in.levels.of_sample(s);
        if (k == kNoLevel) continue;
        const double h = in.floors.height[s];
        auto found = std::find_if(out.begin(), out.end(), [k](const LevelRange& r) { return r.level == k; });
        if (found == out.end())
          out.push_back({k, h});
        else
          found->lo = std::min(found->lo, h);
      }
    }
}

// The floor of `level` at a point, in local height: among the samples of the
// cell under it and its eight neighbours (a vertex on a wall's foot or on the
// floor's edge lies on a cell boundary), the highest at most a step above the
// point, which is the floor it stands on or rises from; else the lowest.
// Taking the highest makes a stair's riser a step over the tread above it,
// not a wall over the floor under the stair. None when the level has no
// floor there.
std::optional<double> level_floor_at(const ObstacleInput& in, std::uint32_t level, const Vec3& world) {
  const Grid& grid = in.grid;
  const double z = world.z() - in.origin.z();
  std::optional<double> below, above;
  const std::size_t ci = grid.x_index(world.x()), cj = grid.y_index(world.y());
  for (std::size_t j = cj > 0 ? cj - 1 : 0; j <= std::min(cj + 1, grid.ny - 1); ++j)
    for (std::size_t i = ci > 0 ? ci - 1 : 0; i <= std::min(ci + 1, grid.nx - 1); ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = in.floors.begin(c); s < in.floors.end(c); ++s) {
        if (in.levels.of_sample(s) != level) continue;
        const double h = in.floors.height[s];
        if (h <= z + in.step + kHeightTolerance)
          below = std::max(below.value_or(h), h);
        else
          above = std::min(above.value_or(h), h);
      }
    }
  return below ? below : above;
}

// L&D 2004 §3.1: what stands in [floor + step, floor + head] above a level
// is an obstacle, seen from above. The slab follows the floor under each
// vertex (linear in between), so a riser of a staircase, a step high over
// its own tread, is no obstacle however the stair turns, and a wall beside a
// ramp is cut at the heights people pass it at. Where a vertex has no floor
// of the level near it, the lowest floor under the triangle stands in.
void slice_triangle(const ObstacleInput& in, std::size_t t, double z_min_all, double z_max_all,
                    std::vector<LevelRange>& ranges, ObstacleParts& out) {
  std::array<Vec3, 3> triangle;
  for (std::size_t k = 0; k < 3; ++k) triangle[k] = in.mesh.positions[in.mesh.triangles[t][k]].cast<double>();
  const auto [z_lo, z_hi] = std::minmax({triangle[0].z(), triangle[1].z(), triangle[2].z()});
  if (z_hi < z_min_all || z_lo > z_max_all) return;
  Aabb2 box;
  for (const Vec3& v : triangle) box.add(Vec2(v.head<2>()));
  // Half a cell around the triangle: the first floor cell beside a wall is
  // within half a cell of it, whichever side of a cell centre the wall is.
  box.min.array() -= in.grid.cell / 2;
  box.max.array() += in.grid.cell / 2;
  floor_ranges_under(in, box, ranges);
  for (const LevelRange& range : ranges) {
    std::array<Lifted, 3> lifted;
    bool on_floor = in.planes[t].walkable;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::optional<double> floor = level_floor_at(in, range.level, triangle[k]);
      lifted[k] = {triangle[k], triangle[k].z() - in.origin.z() - floor.value_or(range.lo)};
      on_floor = on_floor && floor && std::abs(lifted[k].above) <= in.step + kHeightTolerance;
    }
    if (on_floor) continue;  // floor of this level: walked on, not around
    const auto [lo, hi] = std::minmax({lifted[0].above, lifted[1].above, lifted[2].above});
    if (hi < in.step || lo > in.head) continue;
    emit_projection(range.level, triangle, clip_to_slab(lifted, in.step, in.head), out);
  }
}

ObstacleParts slice_triangles(const ObstacleInput& in) {
  // Fixed chunks, each writing its own slot: the output order does not depend on the threads.
  constexpr std::size_t kChunk = 64;
  const std::size_t triangles = in.mesh.triangle_count();
  const std::size_t chunks = (triangles + kChunk - 1) / kChunk;
  double z_min_all = std::numeric_limits<double>::infinity(), z_max_all = -z_min_all;
  for (const FloorLevel& level : in.levels.levels) {
    z_min_all = std::min(z_min_all, level.min_height + in.step);
    z_max_all = std::max(z_max_all, level.max_height + in.head);
  }
  std::vector<ObstacleParts> parts(chunks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<LevelRange> ranges;
    for (std::size_t chunk = range.begin(); chunk != range.end(); ++chunk)
      for (std::size_t t = chunk * kChunk; t < std::min(triangles, (chunk + 1) * kChunk); ++t)
        slice_triangle(in, t, z_min_all, z_max_all, ranges, parts[chunk]);
  });
  ObstacleParts all;
  for (ObstacleParts& part : parts) {
    all.segments.insert(all.segments.end(), part.segments.begin(), part.segments.end());
    all.intervals.insert(all.intervals.end(), part.intervals.begin(), part.intervals.end());
  }
  return all;
}

Vec2 along(const FaceInterval& f, double s) {
  if (s <= 0) return f.p;
  if (s >= 1) return f.q;
  return f.p + s * (f.q - f.p);
}

// Overlapping parts of one vertical face (its two triangles) become one segment.
void merge_face_intervals(std::vector<FaceInterval>& intervals, std::vector<FloorLevel>& levels) {
  const auto key = [](const FaceInterval& f) { return std::make_tuple(f.level, f.p.x(), f.p.y(), f.q.x(), f.q.y()); };
  std::sort(intervals.begin(), intervals.end(), [&](const FaceInterval& a, const FaceInterval& b) {
    return std::tuple_cat(key(a), std::make_tuple(a.s0, a.s1)) < std::tuple_cat(key(b), std::make_tuple(b.s0, b.s1));
  });
  for (std::size_t a = 0; a < intervals.size();) {
    FaceInterval merged = intervals[a];
    std::size_t b = a + 1;
    for (; b < intervals.size() && key(intervals[b]) == key(merged); ++b) {
      if (intervals[b].s0 > merged.s1 + 1e-12) {
        levels[merged.level].obstacles.push_back({along(merged, merged.s0), along(merged, merged.s1)});
        merged = intervals[b];
      } else {
        merged.s1 = std::max(merged.s1, intervals[b].s1);
      }
    }
    levels[merged.level].obstacles.push_back({along(merged, merged.s0), along(merged, merged.s1)});
    a = b;
  }
}

// Same segment in either direction once, in a fixed order.
void normalise_segments(std::vector<Segment2>& segments) {
  const auto key = [](const Segment2& s) { return std::make_tuple(s.a.x(), s.a.y(), s.b.x(), s.b.y()); };
  for (Segment2& s : segments)
    if (std::tie(s.b.x(), s.b.y()) < std::tie(s.a.x(), s.a.y())) std::swap(s.a, s.b);
  std::erase_if(segments, [](const Segment2& s) { return s.length() <= kMinSegmentLength; });
  std::sort(segments.begin(), segments.end(), [&](const Segment2& a, const Segment2& b) { return key(a) < key(b); });
  segments.erase(std::unique(segments.begin(), segments.end(),
                             [&](const Segment2& a, const Segment2& b) { return key(a) == key(b); }),
                 segments.end());
}

void add_obstacles(const ObstacleInput& in, std::vector<FloorLevel>& levels) {
  ObstacleParts parts = slice_triangles(in);
  for (const LevelSegment& s : parts.segments) levels[s.level].obstacles.push_back(s.segment);
  merge_face_intervals(parts.intervals, levels);
}

// Stages 1 and 2 for one reading of the floor's orientation.
struct FloorFinding {
  std::vector<FloorPlane> planes;
  ColumnFloors floors;
  Components components;
  Levels levels;
};

void find_levels(const mesh::TriangleMesh& mesh, RTCScene scene, const Grid& grid, const Vec3& origin, float top,
                 const BakeParams& params, bool two_sided, BakeContext& context, FloorFinding& out) {
  const double min_normal_z = std::cos(params.max_slope_deg * std::numbers::pi / 180.0);
  {
    StageTimer timer(context, "slice.rays");
    out.planes = floor_planes(mesh, origin, min_normal_z, two_sided);
    out.floors = cast_floor_rays(scene, out.planes, grid, origin, top, params.step_height);
  }
  StageTimer timer(context, "slice.levels");
  out.components = label_components(grid, out.floors, params.step_height);
  out.levels = select_levels(grid, out.floors, out.components, params, origin.z());
}

}  // namespace

SliceResult slice(const mesh::TriangleMesh& mesh, const BakeParams& params, BakeContext& context) {
  StageTimer timer(context, "slice");
  const Aabb3 bounds = mesh.bounds();
  if (mesh.triangle_count() == 0 || bounds.empty()) throw_no_floor(params);
  const Vec3 origin = bounds.center();
  const Grid grid = make_grid(bounds, params.cell_size);
  const float top = static_cast<float>(bounds.max.z() - origin.z() + 1.0);
  RayScene scene;
  {
    StageTimer rays_timer(context, "slice.rays");
    scene = build_ray_scene(mesh, origin);
  }
  FloorFinding found;
  find_levels(mesh, scene.scene.get(), grid, origin, top, params, false, context, found);
  if (found.levels.levels.empty()) {
    // Nothing faces up: perhaps the whole model is wound the other way.
    find_levels(mesh, scene.scene.get(), grid, origin, top, params, true, context, found);
    if (found.levels.levels.empty()) throw_no_floor(params);
    log::warning("slice: no floor faces up; reading the model as two-sided (are its normals flipped?)");
  }
  // Scene before device: assigning a fresh RayScene would move the device
  // first, releasing it while its scene still lives (a use after free inside
  // Embree, seen as a rare crash).
  scene.scene.reset();
  scene.device.reset();
  context.set_count("rays", static_cast<double>(grid.columns()));
  context.set_count("floor_samples", static_cast<double>(found.floors.samples()));

  Levels& levels = found.levels;
  {
    StageTimer levels_timer(context, "slice.levels");
    choose_seed_samples(grid, found.floors, levels, params.head_height);
  }
  {
    StageTimer obstacles_timer(context, "slice.obstacles");
    add_obstacles({mesh, grid, found.floors, levels, found.planes, origin, params.step_height, params.head_height},
                  levels.levels);
    add_borders(grid, found.floors, levels, params.step_height);
    for (FloorLevel& level : levels.levels) normalise_segments(level.obstacles);
  }
  std::size_t segments = 0;
  for (const FloorLevel& level : levels.levels) segments += level.obstacles.size();
  context.set_count("levels", static_cast<double>(levels.levels.size()));
  context.set_count("obstacle_segments", static_cast<double>(segments));
  return {std::move(levels.levels)};
}

}  // namespace throng::navmesh
