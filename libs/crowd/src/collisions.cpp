#include "throng/crowd/collisions.hpp"

#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/walls.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace throng::crowd {
namespace {

struct Cell {
  std::int64_t x = 0, y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// Cell index of a coordinate, clamped so the cast stays defined; clamping is
// monotone, so cells of agents one cell apart stay at most one apart.
std::int64_t cell_index(double v, double cell) {
  constexpr double kLimit = 4.0e15;  // < 2^52: every integer below is exact
  return static_cast<std::int64_t>(std::clamp(std::floor(v / cell), -kLimit, kLimit));
}

std::uint64_t bucket_of(const Cell& c, std::uint64_t mask) {
  std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(c.y) * 0xc2b2ae3d27d4eb4fULL;
  h ^= h >> 31;
  return h & mask;
}

CollisionCount merge(CollisionCount a, const CollisionCount& b) {
  a.pairs += b.pairs;
  a.max_penetration_m = std::max(a.max_penetration_m, b.max_penetration_m);
  a.min_clearance_m = std::min(a.min_clearance_m, b.min_clearance_m);
  a.wall_penetrations += b.wall_penetrations;
  return a;
}

// Agents whose centre and radius can be measured.
std::vector<std::uint32_t> measurable_agents(const AgentState& agents) {
  std::vector<std::uint32_t> live;
  live.reserve(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (std::isfinite(agents.px[i]) && std::isfinite(agents.py[i]) && std::isfinite(agents.radius[i]) &&
        agents.radius[i] > 0)
      live.push_back(static_cast<std::uint32_t>(i));
  return live;
}

CollisionCount count_pairs(const AgentState& agents, const std::vector<std::uint32_t>& live, double tolerance) {
  const std::size_t n = live.size();
  if (n < 2) return {};
  double max_radius = 0;
  for (std::uint32_t i : live) max_radius = std::max(max_radius, agents.radius[i]);
  // Any pair within the search range is at most one cell apart on each axis.
  const double cell = 2 * max_radius + kClearanceSearch;

  // Counting sort of the agents by hashed cell: O(n).
  const std::uint64_t buckets = std::bit_ceil(2 * static_cast<std::uint64_t>(n));
  const std::uint64_t mask = buckets - 1;
  std::vector<Cell> cells(n);
  std::vector<std::uint32_t> start(buckets + 1, 0), order(n);
  for (std::size_t k = 0; k < n; ++k) {
    cells[k] = {cell_index(agents.px[live[k]], cell), cell_index(agents.py[live[k]], cell)};
    ++start[bucket_of(cells[k], mask) + 1];
  }
  for (std::uint64_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[bucket_of(cells[k], mask)]++] = static_cast<std::uint32_t>(k);
  }

  // Each pair once: agent k looks at m > k in the nine cells around it; the
  // cell check drops hash collisions, so m is met in exactly one of them.
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 256), CollisionCount{},
      [&](const tbb::blocked_range<std::size_t>& range, CollisionCount acc) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const std::uint32_t i = live[k];
          for (std::int64_t dy = -1; dy <= 1; ++dy)
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
              const Cell c{cells[k].x + dx, cells[k].y + dy};
              const std::uint64_t b = bucket_of(c, mask);
              for (std::uint32_t e = start[b]; e < start[b + 1]; ++e) {
                const std::uint32_t m = order[e];
                if (m <= k || !(cells[m] == c)) continue;
                const std::uint32_t j = live[m];
                const double d = std::hypot(agents.px[j] - agents.px[i], agents.py[j] - agents.py[i]);
                const double clearance = d - agents.radius[i] - agents.radius[j];
                if (clearance < kClearanceSearch) acc.min_clearance_m = std::min(acc.min_clearance_m, clearance);
                if (d < agents.radius[i] + agents.radius[j] - tolerance) {
                  ++acc.pairs;
                  acc.max_penetration_m = std::max(acc.max_penetration_m, -clearance);
                }
              }
            }
        }
        return acc;
      },
      merge);
}

std::size_t count_wall_penetrations(const AgentState& agents, const std::vector<std::uint32_t>& live,
                                    const WallIndex& walls, double tolerance) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, live.size(), 256), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& range, std::size_t count) {
        std::vector<std::uint32_t> near;
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const std::uint32_t i = live[k];
          const Vec2 p(agents.px[i], agents.py[i]);
          const double limit = agents.radius[i] - tolerance;
          if (!(limit > 0)) continue;
          near.clear();
          walls.near(p, agents.radius[i], near);
          if (std::any_of(near.begin(), near.end(),
                          [&](std::uint32_t w) { return walls.walls()[w].distance(p) < limit; }))
            ++count;
        }
        return count;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
}

}  // namespace

CollisionCount count_collisions(const AgentState& agents, const WallIndex* walls, double tolerance) {
  const std::vector<std::uint32_t> live = measurable_agents(agents);
  CollisionCount result = count_pairs(agents, live, tolerance);
  if (walls && !walls->empty()) result.wall_penetrations = count_wall_penetrations(agents, live, *walls, tolerance);
  return result;
}

}  // namespace throng::crowd
