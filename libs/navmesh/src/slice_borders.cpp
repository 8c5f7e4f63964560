// Slice, part of sub-stage obstacles: where a level's floor ends, is
// missing, or climbs or drops more than the step height between two cells,
// the shared cell edge bounds the level (L&D 2004 §3.1: the navigable area is
// closed by the limits of the floor).

#include "slice_stages.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <tuple>

namespace throng::navmesh::slicing {
namespace {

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

}  // namespace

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

}  // namespace throng::navmesh::slicing
