#include "throng/navmesh/slice.hpp"

// Stage 1 of the bake, L&D 2004 §3.1 ("2D map extraction"): the 3D model is
// reduced to 2D obstacle segments per floor level. This runs the sub-stages
// (rays, levels, obstacles: see slice_stages.hpp) in turn.

#include "slice_stages.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace throng::navmesh {
namespace slicing {
namespace {

constexpr std::size_t kMaxColumns = std::size_t{1} << 30;
// Relative slack on a footprint measured in cells: rounding noise must not
// add a cell to a footprint of exactly k cells.
constexpr double kCellRounding = 1e-9;

std::size_t cells_across(double extent, double cell) {
  const double u = extent / cell;
  // Casting a value beyond size_t is undefined: refuse absurd grids here.
  if (!(u < static_cast<double>(kMaxColumns)))
    throw InputError("the model is too large for cell_size " + std::to_string(cell) + " m (more than 2^30 cells across)");
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(u - kCellRounding * std::max(1.0, u))));
}

[[noreturn]] void throw_no_floor(const BakeParams& params) {
  std::ostringstream message;
  message << "model has no walkable floor (no upward surface within " << params.max_slope_deg
          << " degrees of horizontal with at least " << params.min_region_area << " m2 of connected area)";
  throw InputError(message.str());
}

// The floor samples and their levels, for the reading of the floor's
// orientation that finds any level.
struct FoundFloor {
  FloorSamples samples;
  Levels levels;
};

FoundFloor find_floor(const mesh::TriangleMesh& mesh, const Grid& grid, const Vec3& origin, const BakeParams& params,
                      BakeContext& context) {
  const FloorRays rays(mesh, grid, origin, context);
  FoundFloor found;
  found.samples = rays.cast(params, false, context);
  found.levels = extract_levels(grid, found.samples.floors, params, origin.z(), context);
  if (found.levels.levels.empty()) {
    // Nothing faces up: perhaps the whole model is wound the other way.
    found.samples = rays.cast(params, true, context);
    found.levels = extract_levels(grid, found.samples.floors, params, origin.z(), context);
    if (found.levels.levels.empty()) throw_no_floor(params);
    log::warning("slice: no floor faces up; reading the model as two-sided (are its normals flipped?)");
  }
  return found;  // the Embree scene is released here, before the obstacles
}

}  // namespace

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

void log_counts(const BakeContext& context, std::string_view stage, std::initializer_list<const char*> names) {
  if (!log::enabled(log::Level::debug)) return;
  std::ostringstream line;
  line << stage << ":";
  const char* separator = " ";
  for (const char* name : names) {
    line << separator << name << " " << static_cast<long long>(context.count(name));
    separator = ", ";
  }
  log::debug(line.str());
}

}  // namespace slicing

SliceResult slice(const mesh::TriangleMesh& mesh, const BakeParams& params, BakeContext& context) {
  using namespace slicing;
  StageTimer timer(context, "slice");
  const Aabb3 bounds = mesh.bounds();
  if (mesh.triangle_count() == 0 || bounds.empty()) throw_no_floor(params);
  const Vec3 origin = bounds.center();
  const Grid grid = make_grid(bounds, params.cell_size);
  FoundFloor found = find_floor(mesh, grid, origin, params, context);
  extract_obstacles(mesh, grid, found.samples, found.levels, origin, params, context);
  return {std::move(found.levels.levels)};
}

}  // namespace throng::navmesh
