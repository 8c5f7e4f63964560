// Slice, sub-stage levels: samples of 4-neighbour cells within the step
// height are joined (union-find); large enough components are the floor
// levels (L&D 2004 §3.1), each given its automatic seed samples.

#include "slice_stages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace throng::navmesh::slicing {
namespace {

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

void join_columns(const ColumnFloors& floors, std::size_t c, std::size_t d, bool along_x, double cell, double step,
                  DisjointSets& sets) {
  for (std::size_t s = floors.begin(c); s < floors.end(c); ++s)
    for (std::size_t t = floors.begin(d); t < floors.end(d); ++t)
      if (std::abs(floors.height[s] - floors.height[t]) <= allowed_climb(floors, s, t, along_x, cell, step))
        sets.unite(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(t));
}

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

double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Keeps components large in absolute terms and relative to the largest one:
// roofs, desk tops and wall tops are floor too, but not where people walk.
// Returns the kept number of each component (kNoLevel if dropped), in order.
std::vector<std::uint32_t> keep_components(const Components& components, double cell_area,
                                           const BakeParams& params) {
  const std::size_t largest =
      components.size.empty() ? 0 : *std::max_element(components.size.begin(), components.size.end());
  const double largest_area = static_cast<double>(largest) * cell_area;
  std::vector<std::uint32_t> kept(components.size.size(), kNoLevel);
  std::uint32_t count = 0;
  for (std::size_t k = 0; k < components.size.size(); ++k) {
    const double area = static_cast<double>(components.size[k]) * cell_area;
    if (area >= params.min_region_area && area >= params.min_region_fraction * largest_area) kept[k] = count++;
  }
  return kept;
}

// The kept levels, in kept order: their floor heights and cell ranges.
struct LevelExtent {
  std::vector<std::vector<double>> heights;
  std::vector<Levels::CellRange> cells;
};

LevelExtent gather_extents(const Grid& grid, const ColumnFloors& floors, const Components& components,
                           const std::vector<std::uint32_t>& kept, std::uint32_t count) {
  LevelExtent out;
  out.heights.resize(count);
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (kept[k] != kNoLevel) out.heights[kept[k]].reserve(components.size[k]);
  out.cells.assign(count, {std::numeric_limits<std::size_t>::max(), 0, std::numeric_limits<std::size_t>::max(), 0});
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const std::size_t c = grid.column(i, j);
      for (std::size_t s = floors.begin(c); s < floors.end(c); ++s) {
        const std::uint32_t k = kept[components.of_sample[s]];
        if (k == kNoLevel) continue;
        out.heights[k].push_back(floors.height[s]);
        Levels::CellRange& r = out.cells[k];
        r.i_min = std::min(r.i_min, i);
        r.i_max = std::max(r.i_max, i);
        r.j_min = std::min(r.j_min, j);
        r.j_max = std::max(r.j_max, j);
      }
    }
  return out;
}

FloorLevel describe_level(const Grid& grid, std::vector<double>& heights, const Levels::CellRange& cells,
                          double origin_z) {
  FloorLevel level;
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  level.min_height = origin_z + *lo;
  level.max_height = origin_z + *hi;
  level.floor_area = static_cast<double>(heights.size()) * (grid.cell * grid.cell);
  level.height = origin_z + median(heights);
  level.bounds.add(Vec2(grid.x_line(cells.i_min), grid.y_line(cells.j_min)));
  level.bounds.add(Vec2(grid.x_line(cells.i_max + 1), grid.y_line(cells.j_max + 1)));
  return level;
}

// The rank of each level in the header's order: by height, then by the
// bounds' minimum corner.
std::vector<std::uint32_t> rank_levels(const std::vector<FloorLevel>& levels) {
  const auto count = static_cast<std::uint32_t>(levels.size());
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const FloorLevel &la = levels[a], &lb = levels[b];
    if (la.height != lb.height) return la.height < lb.height;
    if (la.bounds.min.x() != lb.bounds.min.x()) return la.bounds.min.x() < lb.bounds.min.x();
    if (la.bounds.min.y() != lb.bounds.min.y()) return la.bounds.min.y() < lb.bounds.min.y();
    return a < b;
  });
  std::vector<std::uint32_t> rank(count);
  for (std::uint32_t r = 0; r < count; ++r) rank[order[r]] = r;
  return rank;
}

Levels select_levels(const Grid& grid, const ColumnFloors& floors, Components components, const BakeParams& params,
                     double origin_z) {
  const std::vector<std::uint32_t> kept = keep_components(components, grid.cell * grid.cell, params);
  const auto count = static_cast<std::uint32_t>(std::count_if(kept.begin(), kept.end(), [](std::uint32_t k) {
    return k != kNoLevel;
  }));
  Levels result;
  result.of_component.resize(components.size.size(), kNoLevel);
  if (count > 0) {
    LevelExtent extent = gather_extents(grid, floors, components, kept, count);
    std::vector<FloorLevel> unsorted(count);
    for (std::uint32_t k = 0; k < count; ++k)
      unsorted[k] = describe_level(grid, extent.heights[k], extent.cells[k], origin_z);
    const std::vector<std::uint32_t> rank = rank_levels(unsorted);
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (kept[k] != kNoLevel) result.of_component[k] = rank[kept[k]];
    result.levels.resize(count);
    result.cells.resize(count);
    for (std::uint32_t k = 0; k < count; ++k) {
      result.levels[rank[k]] = std::move(unsorted[k]);
      result.cells[rank[k]] = extent.cells[k];
    }
  }
  result.components = std::move(components);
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

}  // namespace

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

Levels extract_levels(const Grid& grid, const ColumnFloors& floors, const BakeParams& params, double origin_z,
                      BakeContext& context) {
  StageTimer timer(context, "slice.levels");
  Levels levels = select_levels(grid, floors, label_components(grid, floors, params.step_height), params, origin_z);
  // No levels: the slice reads the model again or gives up, seeds unneeded.
  if (!levels.levels.empty()) choose_seed_samples(grid, floors, levels, params.head_height);
  std::size_t seeds = 0;
  for (const FloorLevel& level : levels.levels) seeds += level.samples.size();
  context.set_count("levels", static_cast<double>(levels.levels.size()));
  context.set_count("floor_components", static_cast<double>(levels.components.size.size()));
  context.set_count("seed_samples", static_cast<double>(seeds));
  log_counts(context, "slice.levels", {"floor_components", "levels", "seed_samples"});
  return levels;
}

}  // namespace throng::navmesh::slicing
