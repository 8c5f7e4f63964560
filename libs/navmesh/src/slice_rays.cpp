// Slice, sub-stage rays: one vertical ray per grid cell collects every
// walkable hit below it (Embree, one traversal per column: a filter function
// records and rejects each hit so traversal goes on); hits closer than the
// step height merge into one floor sample (L&D 2004 §3.1).

#include "slice_stages.hpp"

#include "throng/core/error.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

namespace throng::navmesh::slicing {
namespace {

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

// Rays go in packets of consecutive columns of a row: vertical rays this
// close together traverse the BVH almost alike.
using RayPacket = RTCRayHit8;
constexpr std::size_t kPacket = 8;

// A walkable surface found by a ray: its height and its slope, so that
// neighbouring samples on a ramp or a hill are told apart from a ledge.
struct FloorHit {
  double z = 0;          // local height [m]
  float gx = 0, gy = 0;  // dz/dx, dz/dy of the surface
};

// What the filter function needs: the floor planes, the cell centre each ray
// of the packet was cast from and where to put the heights it finds. Embree
// hands the filter a pointer to `context`, the first member of this
// standard-layout struct; the ray's id says which ray of the packet it is
// (Embree may reorder packets before calling filters).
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
EmbreeGeometry make_geometry(RTCDevice device, const mesh::TriangleMesh& mesh, const Vec3& origin) {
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
  return geometry;
}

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

// Where the rays of one row start, and what they collect into.
struct RowCast {
  RTCScene scene;
  const std::vector<FloorPlane>& planes;
  const Grid& grid;
  const Vec3& origin;
  float top;
  double step;
};

RowFloors cast_row(const RowCast& in, std::size_t j) {
  const Grid& grid = in.grid;
  RowFloors row;
  row.count.resize(grid.nx);
  std::array<std::vector<FloorHit>, kPacket> hits;
  HitCollector collector;
  rtcInitIntersectContext(&collector.context);
  collector.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  collector.planes = in.planes.data();
  collector.heights = &hits;
  collector.y.fill(grid.y_centre(j) - in.origin.y());
  for (std::size_t i0 = 0; i0 < grid.nx; i0 += kPacket) {
    alignas(32) RayPacket rays{};
    alignas(32) std::array<int, kPacket> valid{};  // Embree reads the mask with aligned loads
    const std::size_t n = std::min(kPacket, grid.nx - i0);
    for (std::size_t k = 0; k < n; ++k) {
      collector.x[k] = grid.x_centre(i0 + k) - in.origin.x();
      hits[k].clear();
      valid[k] = -1;
      rays.ray.org_x[k] = static_cast<float>(collector.x[k]);
      rays.ray.org_y[k] = static_cast<float>(collector.y[k]);
      rays.ray.org_z[k] = in.top;
      rays.ray.dir_z[k] = -1.0f;
      rays.ray.tfar[k] = std::numeric_limits<float>::infinity();
      rays.ray.mask[k] = ~0u;
      rays.ray.id[k] = static_cast<unsigned>(k);
      rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rays.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid.data(), in.scene, &collector.context, &rays);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t before = row.height.size();
      merge_column_hits(hits[k], in.step, row);
      row.count[i0 + k] = static_cast<std::uint32_t>(row.height.size() - before);
    }
  }
  return row;
}

// One ray per column; each row writes only its own slot, so the result does
// not depend on the thread count.
ColumnFloors cast_floor_rays(const RowCast& in) {
  const Grid& grid = in.grid;
  std::vector<RowFloors> rows(grid.ny);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.ny), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t j = range.begin(); j != range.end(); ++j) rows[j] = cast_row(in, j);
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

}  // namespace

// The device is declared first so that it is destroyed after the scene:
// releasing the device while its scene lives is a use after free in Embree.
struct FloorRays::Scene {
  EmbreeDevice device;
  EmbreeScene scene;
};

FloorRays::FloorRays(const mesh::TriangleMesh& mesh, const Grid& grid, const Vec3& origin, BakeContext& context)
    : mesh_(mesh), grid_(grid), origin_(origin), scene_(std::make_unique<Scene>()) {
  StageTimer timer(context, "slice.rays");
  // The rays start a metre above the model's top.
  top_ = static_cast<float>(mesh.bounds().max.z() - origin.z() + 1.0);
  scene_->device.reset(rtcNewDevice(nullptr));
  if (!scene_->device) throw std::runtime_error("slice: Embree could not create a device");
  RTCDevice device = scene_->device.get();
  scene_->scene.reset(rtcNewScene(device));
  check_embree(device, "create a scene");
  // Robust: cell centres often fall exactly on shared triangle edges (grid-aligned models).
  rtcSetSceneFlags(scene_->scene.get(), RTC_SCENE_FLAG_ROBUST);
  const EmbreeGeometry geometry = make_geometry(device, mesh, origin);
  rtcAttachGeometry(scene_->scene.get(), geometry.get());
  rtcCommitScene(scene_->scene.get());
  check_embree(device, "build the BVH");
}

FloorRays::~FloorRays() = default;

FloorSamples FloorRays::cast(const BakeParams& params, bool two_sided, BakeContext& context) const {
  const double min_normal_z = std::cos(params.max_slope_deg * std::numbers::pi / 180.0);
  StageTimer timer(context, "slice.rays");
  FloorSamples out;
  out.planes = floor_planes(mesh_, origin_, min_normal_z, two_sided);
  out.floors = cast_floor_rays({scene_->scene.get(), out.planes, grid_, origin_, top_, params.step_height});
  context.set_count("rays", static_cast<double>(grid_.columns()));
  context.set_count("floor_samples", static_cast<double>(out.floors.samples()));
  log_counts(context, two_sided ? "slice.rays (two-sided)" : "slice.rays", {"rays", "floor_samples"});
  return out;
}

}  // namespace throng::navmesh::slicing
