#include "throng/crowd/keep_right.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace throng::crowd {
namespace {

// Headings fall into kBins sectors of 45°; the sectors centred 135°, 180° and
// 225° from an agent's own are oncoming (more than about 120° apart). Agents
// are counted per cell of radius / kCellsPerRadius and sector, so that an
// agent reads a fixed block of cells rather than every agent near it: in a
// dense crowd that is hundreds of agents within 5 m.
constexpr int kBins = 8;
constexpr int kCellsPerRadius = 4;

int sector(double x, double y) {
  const double turns = (std::atan2(y, x) + std::numbers::pi) / (2 * std::numbers::pi);
  return std::min(kBins - 1, static_cast<int>(turns * kBins));
}

// Per cell and sector, the agents whose preferred direction lies in it.
struct HeadingGrid {
  double cell = 1, min_x = 0, min_y = 0;
  std::ptrdiff_t columns = 1, rows = 1;
  std::vector<std::uint32_t> counts;  // (row · columns + column) · kBins + sector

  HeadingGrid(const AgentState& a, double cell_side) : cell(cell_side) {
    min_x = *std::min_element(a.px.begin(), a.px.end());
    min_y = *std::min_element(a.py.begin(), a.py.end());
    columns = static_cast<std::ptrdiff_t>((*std::max_element(a.px.begin(), a.px.end()) - min_x) / cell) + 1;
    rows = static_cast<std::ptrdiff_t>((*std::max_element(a.py.begin(), a.py.end()) - min_y) / cell) + 1;
    counts.assign(static_cast<std::size_t>(columns * rows * kBins), 0);
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a.pref_vx[i] != 0 || a.pref_vy[i] != 0) ++counts[index(column_of(a.px[i]), row_of(a.py[i]), sector(a.pref_vx[i], a.pref_vy[i]))];
  }
  std::ptrdiff_t column_of(double x) const { return static_cast<std::ptrdiff_t>((x - min_x) / cell); }
  std::ptrdiff_t row_of(double y) const { return static_cast<std::ptrdiff_t>((y - min_y) / cell); }
  std::size_t index(std::ptrdiff_t column, std::ptrdiff_t row, int bin) const {
    return static_cast<std::size_t>((row * columns + column) * kBins + bin);
  }
};

constexpr int kSide = 2 * kCellsPerRadius + 1;

// 1 − d / R per cell offset of the block around an agent's cell; 0 beyond R.
const std::array<double, kSide * kSide>& offset_weights() {
  static const std::array<double, kSide * kSide> weights = [] {
    std::array<double, kSide * kSide> w{};
    for (int dy = -kCellsPerRadius; dy <= kCellsPerRadius; ++dy)
      for (int dx = -kCellsPerRadius; dx <= kCellsPerRadius; ++dx)
        w[static_cast<std::size_t>((dy + kCellsPerRadius) * kSide + dx + kCellsPerRadius)] =
            std::max(0.0, 1 - std::hypot(dx, dy) / kCellsPerRadius);
    return w;
  }();
  return weights;
}

// The oncoming weight ahead of agent i: cells whose centre is ahead of the
// agent's own cell's centre and within the radius, each weighted 1 − d / R.
double oncoming_weight(const AgentState& a, const HeadingGrid& grid, std::size_t i) {
  const double ex = a.pref_vx[i], ey = a.pref_vy[i];
  const int own = sector(ex, ey);
  const std::ptrdiff_t cx = grid.column_of(a.px[i]), cy = grid.row_of(a.py[i]);
  const std::array<double, kSide * kSide>& weights = offset_weights();
  double weight = 0;
  for (std::ptrdiff_t dy = -kCellsPerRadius; dy <= kCellsPerRadius; ++dy) {
    const std::ptrdiff_t y = cy + dy;
    if (y < 0 || y >= grid.rows) continue;
    for (std::ptrdiff_t dx = -kCellsPerRadius; dx <= kCellsPerRadius; ++dx) {
      const std::ptrdiff_t x = cx + dx;
      if (x < 0 || x >= grid.columns || static_cast<double>(dx) * ex + static_cast<double>(dy) * ey <= 0) continue;
      const double w = weights[static_cast<std::size_t>((dy + kCellsPerRadius) * kSide + dx + kCellsPerRadius)];
      if (w == 0) continue;
      const std::uint32_t against = grid.counts[grid.index(x, y, (own + 3) % kBins)] +
                                    grid.counts[grid.index(x, y, (own + 4) % kBins)] +
                                    grid.counts[grid.index(x, y, (own + 5) % kBins)];
      weight += w * static_cast<double>(against);
    }
  }
  return weight;
}

}  // namespace

void apply_keep_right(AgentState& agents, const KeepRightParams& params) {
  const std::size_t n = agents.size();
  if (n == 0) return;
  const HeadingGrid grid(agents, params.radius / kCellsPerRadius);
  const double max_angle = params.max_angle_deg * std::numbers::pi / 180;
  std::vector<double> angle(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (agents.pref_vx[i] == 0 && agents.pref_vy[i] == 0) continue;
      angle[i] = max_angle * std::min(1.0, oncoming_weight(agents, grid, i) / params.full_weight);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (angle[i] == 0) continue;
    const double c = std::cos(angle[i]), s = std::sin(angle[i]);
    const double x = agents.pref_vx[i], y = agents.pref_vy[i];
    agents.pref_vx[i] = c * x + s * y;  // clockwise: to the right of the heading
    agents.pref_vy[i] = -s * x + c * y;
  }
}

}  // namespace throng::crowd
