#include "throng/planning/cell_locator.hpp"

#include "throng/core/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace throng::planning {

namespace {

// [m] A point this close to a cell's edge line counts as on it, so that points
// on a shared edge (computed, hence rounded) are found in both cells.
constexpr double kEdgeTolerance = 1e-9;
// locate_from gives up and asks the grid after this many cells: past that the
// point is far from the hint and the grid is cheaper.
constexpr std::size_t kWalkStepLimit = 32;
// Buckets per cell at most, so a level of a few huge cells and many tiny ones
// does not allocate a huge grid.
constexpr double kMaxBucketsPerCell = 4;

constexpr std::size_t kNoEdge = std::numeric_limits<std::size_t>::max();

Aabb2 grown(Aabb2 box, double margin) {
  box.min.array() -= margin;
  box.max.array() += margin;
  return box;
}

std::uint32_t bucket_index(double x, double origin, double bucket, std::uint32_t count) {
  const double i = std::floor((x - origin) / bucket);
  return static_cast<std::uint32_t>(std::clamp(i, 0.0, static_cast<double>(count - 1)));
}

std::uint32_t buckets_along(double extent, double bucket) {
  return static_cast<std::uint32_t>(std::max(1.0, std::ceil(extent / bucket)));
}

// The edge i -> i+1 of a convex loop through which the line from -> to
// leaves: its start on the right (or on the line), its end on the left. With
// `from` strictly inside there is exactly one. Plain doubles: the caller
// checks its answer with classify, so a rounding slip only costs a step.
std::size_t exit_edge(const std::vector<Vec2>& vertices, const std::vector<std::uint32_t>& loop, const Vec2& from,
                      const Vec2& to) {
  const Vec2 d = to - from;
  const std::size_t n = loop.size();
  bool previous_left = cross(d, vertices[loop[0]] - from) > 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool next_left = cross(d, vertices[loop[(i + 1) % n]] - from) > 0;
    if (!previous_left && next_left) return i;
    previous_left = next_left;
  }
  return kNoEdge;
}

// Exact side of v relative to the ray p -> q shifted infinitesimally towards
// `shift` (simulation of simplicity): a vertex on the ray lies on the other
// side of the shifted ray, so every vertex has a strict side and the shifted
// ray crosses each convex cell through exactly one entry and one exit edge.
bool left_of_shifted_ray(const Vec2& p, const Vec2& q, const Vec2& v, bool shift_left, bool& on_ray) {
  const Orientation o = orientation(p, q, v);
  on_ray = o == Orientation::collinear;
  return on_ray ? !shift_left : o == Orientation::counter_clockwise;
}

// Where the ray p -> q meets the edge a -> b that it crosses (a on the ray:
// exactly a), clamped to the ray.
Vec2 crossing_point(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b, bool a_on_ray, bool b_on_ray) {
  if (a_on_ray) return a;
  if (b_on_ray) return b;
  const Vec2 e = b - a;
  const double denominator = cross(q - p, e);
  if (denominator == 0) return p;
  const double t = std::clamp(cross(a - p, e) / denominator, 0.0, 1.0);
  return p + t * (q - p);
}

}  // namespace

CellLocator::CellLocator(const navmesh::NavMesh& navmesh) : navmesh_(navmesh) {
  const navmesh::CellMesh& mesh = navmesh.cells;
  std::size_t level_count = mesh.level_heights.size();
  cell_bounds_.reserve(mesh.cells.size());
  centroids_.reserve(mesh.cells.size());
  for (const navmesh::ConvexCell& cell : mesh.cells) {
    Aabb2 box;
    Vec2 sum = Vec2::Zero();
    for (const std::uint32_t v : cell.vertices) {
      box.add(mesh.vertices[v]);
      sum += mesh.vertices[v];
    }
    cell_bounds_.push_back(box);
    centroids_.push_back(cell.vertices.empty() ? sum : Vec2(sum / static_cast<double>(cell.vertices.size())));
    level_count = std::max<std::size_t>(level_count, cell.level + std::size_t{1});
  }
  std::vector<std::vector<std::uint32_t>> cells_of_level(level_count);
  for (std::uint32_t c = 0; c < mesh.cells.size(); ++c) cells_of_level[mesh.cells[c].level].push_back(c);
  levels_.reserve(level_count);
  for (const auto& cells : cells_of_level) levels_.push_back(build_grid(cell_bounds_, cells));
}

CellLocator::LevelGrid CellLocator::build_grid(const std::vector<Aabb2>& cell_bounds,
                                               const std::vector<std::uint32_t>& cells) {
  LevelGrid grid;
  if (cells.empty()) return grid;
  double size_sum = 0;
  for (const std::uint32_t c : cells) {
    grid.bounds.add(cell_bounds[c]);
    size_sum += cell_bounds[c].size().sum() / 2;
  }
  // A cell's bounds are grown by twice the edge tolerance so that every point
  // classify accepts falls in a bucket that lists the cell.
  grid.bounds = grown(grid.bounds, 2 * kEdgeTolerance);
  const Vec2 extent = grid.bounds.size();
  // About one cell per bucket side: a query then tests a handful of cells.
  grid.bucket = std::max({size_sum / static_cast<double>(cells.size()), extent.maxCoeff() * 1e-6, 1e-6});
  const double max_buckets = kMaxBucketsPerCell * static_cast<double>(cells.size()) + 16;
  while (static_cast<double>(buckets_along(extent.x(), grid.bucket)) * buckets_along(extent.y(), grid.bucket) >
         max_buckets) {
    grid.bucket *= 1.25;
  }
  grid.nx = buckets_along(extent.x(), grid.bucket);
  grid.ny = buckets_along(extent.y(), grid.bucket);

  // Two passes (count, then fill) into compressed rows; cells are visited in
  // increasing order, so every bucket's list is sorted.
  grid.first.assign(std::size_t{grid.nx} * grid.ny + 1, 0);
  const auto for_each_bucket = [&grid, &cell_bounds](std::uint32_t c, auto&& visit) {
    const Aabb2 box = grown(cell_bounds[c], 2 * kEdgeTolerance);
    const std::uint32_t x0 = bucket_index(box.min.x(), grid.bounds.min.x(), grid.bucket, grid.nx);
    const std::uint32_t x1 = bucket_index(box.max.x(), grid.bounds.min.x(), grid.bucket, grid.nx);
    const std::uint32_t y0 = bucket_index(box.min.y(), grid.bounds.min.y(), grid.bucket, grid.ny);
    const std::uint32_t y1 = bucket_index(box.max.y(), grid.bounds.min.y(), grid.bucket, grid.ny);
    for (std::uint32_t y = y0; y <= y1; ++y)
      for (std::uint32_t x = x0; x <= x1; ++x) visit(std::size_t{y} * grid.nx + x);
  };
  for (const std::uint32_t c : cells) for_each_bucket(c, [&grid](std::size_t b) { ++grid.first[b + 1]; });
  for (std::size_t b = 1; b < grid.first.size(); ++b) grid.first[b] += grid.first[b - 1];
  grid.cells.resize(grid.first.back());
  std::vector<std::uint32_t> cursor(grid.first.begin(), grid.first.end() - 1);
  for (const std::uint32_t c : cells) for_each_bucket(c, [&](std::size_t b) { grid.cells[cursor[b]++] = c; });
  return grid;
}

CellLocator::Side CellLocator::classify(std::uint32_t cell, const Vec2& p) const {
  if (!grown(cell_bounds_[cell], 2 * kEdgeTolerance).contains(p)) return Side::outside;
  const navmesh::CellMesh& mesh = navmesh_.cells;
  const std::vector<std::uint32_t>& loop = mesh.cells[cell].vertices;
  const std::size_t n = loop.size();
  bool on_edge = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = mesh.vertices[loop[i]];
    const Vec2 e = mesh.vertices[loop[(i + 1) % n]] - a;
    if (e.squaredNorm() == 0) continue;  // a repeated vertex bounds nothing
    // The signed distance to the edge line, compared without a square root.
    const double d = cross(e, p - a);
    const double limit_squared = kEdgeTolerance * kEdgeTolerance * e.squaredNorm();
    if (d * d <= limit_squared) {
      on_edge = true;
    } else if (d < 0) {
      return Side::outside;
    }
  }
  return n < 3 ? Side::outside : on_edge ? Side::boundary : Side::inside;
}

bool CellLocator::contains(std::uint32_t cell, const Vec2& p) const {
  return cell < navmesh_.cells.cells.size() && classify(cell, p) != Side::outside;
}

std::uint32_t CellLocator::grid_locate(const LevelGrid& grid, const Vec2& p) const {
  if (grid.nx == 0 || !grid.bounds.contains(p)) return kNoCell;
  const std::size_t b = std::size_t{bucket_index(p.y(), grid.bounds.min.y(), grid.bucket, grid.ny)} * grid.nx +
                        bucket_index(p.x(), grid.bounds.min.x(), grid.bucket, grid.nx);
  for (std::uint32_t i = grid.first[b]; i < grid.first[b + 1]; ++i)
    if (classify(grid.cells[i], p) != Side::outside) return grid.cells[i];
  return kNoCell;
}

std::uint32_t CellLocator::locate(const Vec2& p, std::uint32_t level) const {
  return level < levels_.size() ? grid_locate(levels_[level], p) : kNoCell;
}

std::uint32_t CellLocator::locate(const Vec3& p) const {
  const std::vector<double>& heights = navmesh_.cells.level_heights;
  std::uint32_t best = kNoCell;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::uint32_t level = 0; level < levels_.size(); ++level) {
    const std::uint32_t cell = grid_locate(levels_[level], p.head<2>());
    if (cell == kNoCell) continue;
    const double gap = std::abs((level < heights.size() ? heights[level] : 0.0) - p.z());
    if (gap < best_gap) best = cell, best_gap = gap;
  }
  return best;
}

std::uint32_t CellLocator::neighbour(std::uint32_t cell, std::size_t edge) const {
  const std::int32_t portal = navmesh_.cells.cells[cell].edge_portal[edge];
  if (portal == navmesh::CellMesh::kNoPortal) return kNoCell;
  const auto& sides = navmesh_.cells.portals[static_cast<std::size_t>(portal)].cells;
  return sides[0] == cell ? sides[1] : sides[0];
}

std::optional<std::uint32_t> CellLocator::walk_towards(const Vec2& p, std::uint32_t hint) const {
  const navmesh::CellMesh& mesh = navmesh_.cells;
  const std::uint32_t level = mesh.cells[hint].level;
  std::uint32_t cell = hint;
  for (std::size_t step = 0; step < kWalkStepLimit; ++step) {
    const Side side = classify(cell, p);
    if (side == Side::inside) return cell;
    // On an edge the grid decides, so that ties go to the lower-numbered cell
    // exactly as locate does.
    if (side == Side::boundary) return std::nullopt;
    const std::size_t edge = exit_edge(mesh.vertices, mesh.cells[cell].vertices, centroids_[cell], p);
    if (edge == kNoEdge) return std::nullopt;
    const std::uint32_t next = neighbour(cell, edge);
    if (next == kNoCell || mesh.cells[next].level != level) return std::nullopt;
    cell = next;
  }
  return std::nullopt;
}

std::uint32_t CellLocator::locate_from(const Vec2& p, std::uint32_t hint) const {
  if (hint >= navmesh_.cells.cells.size()) {
    // No valid hint, hence no level: the lowest level holding p.
    for (const LevelGrid& grid : levels_)
      if (const std::uint32_t cell = grid_locate(grid, p); cell != kNoCell) return cell;
    return kNoCell;
  }
  if (const auto cell = walk_towards(p, hint)) return *cell;
  return locate(p, navmesh_.cells.cells[hint].level);
}

CellLocator::RayWalk CellLocator::walk_ray(std::uint32_t start, const Vec2& p, const Vec2& q, Shift shift) const {
  const navmesh::CellMesh& mesh = navmesh_.cells;
  const bool shift_left = shift == Shift::left;
  RayWalk walk;
  std::uint32_t cell = start;
  // A straight (shifted) line meets a convex cell at most once, so it cannot
  // visit more cells than there are; the cap only guards a corrupt mesh.
  for (std::uint32_t visited = 1;; ++visited) {
    walk.cast.end_cell = cell;
    walk.cast.cells_visited = visited;
    if (classify(cell, q) != Side::outside) {
      walk.cast.clear = true;
      return walk;
    }
    const std::vector<std::uint32_t>& loop = mesh.cells[cell].vertices;
    const std::size_t n = loop.size();
    bool a_on_ray = false, b_on_ray = false;
    bool a_left = left_of_shifted_ray(p, q, mesh.vertices[loop[0]], shift_left, a_on_ray);
    std::size_t exit = kNoEdge;
    for (std::size_t i = 0; i < n && exit == kNoEdge; ++i) {
      const bool b_left = left_of_shifted_ray(p, q, mesh.vertices[loop[(i + 1) % n]], shift_left, b_on_ray);
      if (!a_left && b_left) {
        exit = i;
      } else {
        a_left = b_left;
        a_on_ray = b_on_ray;
      }
    }
    if (exit == kNoEdge) {
      // The shifted ray misses the cell: p lies on its boundary with the cell
      // on the far side of the shift (or p is not in `start` at all).
      walk.missed_start = visited == 1;
      walk.cast.hit = p;
      return walk;
    }
    const Vec2& a = mesh.vertices[loop[exit]];
    const Vec2& b = mesh.vertices[loop[(exit + 1) % n]];
    const std::uint32_t next = neighbour(cell, exit);
    if (next == kNoCell || visited > mesh.cells.size()) {
      walk.cast.hit = crossing_point(p, q, a, b, a_on_ray, b_on_ray);
      walk.touched_vertex = a_on_ray || b_on_ray;
      return walk;
    }
    cell = next;
  }
}

RayCast CellLocator::cast_ray(std::uint32_t start, const Vec2& p, const Vec2& q) const {
  if (start >= navmesh_.cells.cells.size()) return {false, kNoCell, p, 0};
  const RayWalk left = walk_ray(start, p, q, Shift::left);
  // p on an edge with the ray along it or pointing out through a vertex: the
  // ray shifted the other way starts inside the cell.
  if (left.missed_start) return walk_ray(start, p, q, Shift::right).cast;
  if (left.cast.clear || !left.touched_vertex) return left.cast;
  // The left-shifted ray ran into a wall at a vertex on the ray itself (the
  // ray grazes an obstacle's corner or runs along a wall). Touching is not
  // crossing: clear if the right-shifted ray gets through; otherwise report
  // the farther of the two hits, which is nearer the first true crossing.
  const RayWalk right = walk_ray(start, p, q, Shift::right);
  if (right.missed_start) return left.cast;
  if (right.cast.clear) return right.cast;
  return (right.cast.hit - p).squaredNorm() > (left.cast.hit - p).squaredNorm() ? right.cast : left.cast;
}

}  // namespace throng::planning
