#pragma once
// The slice stage (slice.hpp) in its sub-stages, and what they hand each other:
//
//   rays      (slice_rays.cpp): one vertical ray per grid cell collects every
//             walkable hit below it; hits closer than the step height merge
//             into one floor sample.
//   levels    (slice_levels.cpp): samples of 4-neighbour cells within the
//             step height are joined; large enough components are levels,
//             each with its automatic seed samples.
//   obstacles (slice_obstacles.cpp, slice_borders.cpp): what stands in each
//             level's slab [floor + step, floor + head], projected to XY, and
//             the cell edges where the level's floor ends.
//
// slice.cpp runs them in turn. Each sub-stage times itself into the
// BakeContext as "slice.<name>", records its counts there and logs them.
//
// Embree works in float: the scene is built around a local origin (the centre
// of the model's bounds) so that models far from the world origin keep their
// precision. Heights here are local unless said otherwise; what slice()
// hands back is in world coordinates.

#include "throng/navmesh/slice.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace throng::navmesh::slicing {

constexpr double kHeightTolerance = 1e-9;  // [m] slack on step-height comparisons
constexpr std::uint32_t kNoLevel = std::numeric_limits<std::uint32_t>::max();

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

// Throws InputError for grids too large to index.
Grid make_grid(const Aabb3& bounds, double cell);

// The plane of a walkable triangle as a height field over XY, in local
// coordinates: z = z0 + gx (x - x0) + gy (y - y0). Evaluating it in double at
// the cell centre gives exact floor heights (a flat floor at 0 comes out at
// 0, not at the float hit distance of the ray).
struct FloorPlane {
  double x0 = 0, y0 = 0, z0 = 0, gx = 0, gy = 0;
  bool walkable = false;
  double height_at(double x, double y) const { return z0 + gx * (x - x0) + gy * (y - y0); }
};

// Floor samples of every column, highest first within a column: column c
// owns samples [first[c], first[c + 1]).
struct ColumnFloors {
  std::vector<std::uint32_t> first;
  std::vector<double> height;
  std::vector<float> gx, gy;  // slope of the surface of each sample

  std::size_t begin(std::size_t c) const { return first[c]; }
  std::size_t end(std::size_t c) const { return first[c + 1]; }
  std::size_t samples() const { return height.size(); }
};

// ------------------------------------------------------------- rays

// What one reading of the floor's orientation finds.
struct FloorSamples {
  std::vector<FloorPlane> planes;  // per triangle
  ColumnFloors floors;
};

// The model as an Embree scene, built once: the rays may be cast twice, the
// second time reading the model as two-sided.
class FloorRays {
 public:
  FloorRays(const mesh::TriangleMesh& mesh, const Grid& grid, const Vec3& origin, BakeContext& context);
  ~FloorRays();
  FloorRays(const FloorRays&) = delete;
  FloorRays& operator=(const FloorRays&) = delete;

  // `two_sided` also takes surfaces facing down as floor.
  FloorSamples cast(const BakeParams& params, bool two_sided, BakeContext& context) const;

 private:
  struct Scene;
  const mesh::TriangleMesh& mesh_;
  const Grid& grid_;
  Vec3 origin_;
  float top_;  // local height the rays start from, above the model
  std::unique_ptr<Scene> scene_;
};

// ----------------------------------------------------------- levels

struct Components {
  std::vector<std::uint32_t> of_sample;  // component of each floor sample
  std::vector<std::size_t> size;         // samples (cells) per component
};

// The kept components, with what later passes need to look a sample's level up.
struct Levels {
  std::vector<FloorLevel> levels;
  std::vector<std::uint32_t> of_component;  // kNoLevel for dropped components
  struct CellRange {
    std::size_t i_min, i_max, j_min, j_max;
  };
  std::vector<CellRange> cells;  // per level, inclusive
  Components components;

  std::uint32_t of_sample(std::size_t s) const { return of_component[components.of_sample[s]]; }
};

// The floor levels of the samples with their seed samples; none when no
// component is large enough.
Levels extract_levels(const Grid& grid, const ColumnFloors& floors, const BakeParams& params, double origin_z,
                      BakeContext& context);

// How far apart in height samples s and t of neighbouring columns may be
// and still be the same floor.
double allowed_climb(const ColumnFloors& floors, std::size_t s, std::size_t t, bool along_x, double cell,
                     double step);

// -------------------------------------------------------- obstacles

// Obstacle segments and floor borders into each level's obstacles.
void extract_obstacles(const mesh::TriangleMesh& mesh, const Grid& grid, const FloorSamples& samples,
                       Levels& levels, const Vec3& origin, const BakeParams& params, BakeContext& context);

// The cell edges where a level's floor ends, as segments into its obstacles.
void add_borders(const Grid& grid, const ColumnFloors& floors, Levels& levels, double step);

// ------------------------------------------------------------ shared

// The sub-stage's log line: the named counts as recorded in the context.
void log_counts(const BakeContext& context, std::string_view stage, std::initializer_list<const char*> names);

}  // namespace throng::navmesh::slicing
