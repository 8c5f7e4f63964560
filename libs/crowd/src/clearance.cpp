#include "throng/crowd/clearance.hpp"

#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/walls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace throng::crowd {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();
// Agents are slowed to just before contact, not exactly to it.
constexpr double kShrink = 1.0 - 1e-6;

// First time in [0, ∞) at which two discs at relative position d (B − A)
// with relative velocity w (B − A) come closer than R; 0 when they overlap
// and approach; +∞ when they never do. Touching is not a conflict.
double first_contact(const Vec2& d, const Vec2& w, double R) {
  const double c = d.squaredNorm() - R * R;
  const double b = d.dot(w);
  if (b >= 0) return kNever;  // not approaching
  if (c <= 0) return 0;       // overlapping (or touching) and approaching
  const double a = w.squaredNorm();
  const double disc = b * b - a * c;
  if (disc <= 0) return kNever;
  return c / (-b + std::sqrt(disc));  // the smaller root, without cancellation
}

// First time at which a disc of radius r at p moving with u comes closer
// than r to the segment (the segment's two end discs and its side strip).
double first_wall_contact(const Vec2& p, const Vec2& u, double r, const Segment2& wall) {
  double t = std::min(first_contact(wall.a - p, -u, r), first_contact(wall.b - p, -u, r));
  const Vec2 e = wall.b - wall.a;
  const double len = e.norm();
  if (len <= 0) return t;
  const Vec2 dir = e / len;
  const Vec2 n = perp(dir);
  const double h = (p - wall.a).dot(n);  // signed distance to the wall's line
  const double dh = u.dot(n);
  const auto along = [&](double time) { return (p + u * time - wall.a).dot(dir); };
  if (std::abs(h) <= r) {
    // Already within r of the line: a conflict only if beside the segment
    // and moving closer.
    if (h * dh < 0 && along(0) >= 0 && along(0) <= len) t = 0;
    return t;
  }
  if (h * dh >= 0) return t;  // moving away from the line or along it
  const double time = (std::abs(h) - r) / std::abs(dh);
  const double s = along(time);
  if (s >= 0 && s <= len) t = std::min(t, time);
  return t;
}

struct Grid {
  double cell = 1;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(y) & 0xffffffffu);
  }
  std::int64_t coord(double v) const { return static_cast<std::int64_t>(std::floor(v / cell)); }
};

bool finite_agent(const AgentState& a, std::size_t i, const std::vector<Vec2>& v) {
  return std::isfinite(a.px[i]) && std::isfinite(a.py[i]) && std::isfinite(a.radius[i]) && v[i].allFinite();
}

}  // namespace

ClearanceStats enforce_clearance(const AgentState& agents, const WallIndex* walls, double dt,
                                 std::vector<Vec2>& velocity) {
  ClearanceStats stats;
  const std::size_t n = std::min(agents.size(), velocity.size());
  if (n == 0 || !(dt > 0)) return stats;

  // Candidate pairs: any two agents that could touch within the step at
  // their full new speeds (slowing only shortens the paths).
  double reach = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (finite_agent(agents, i, velocity))
      reach = std::max(reach, 2 * (std::max(agents.radius[i], 0.0) + velocity[i].norm() * dt));
  Grid grid;
  grid.cell = std::max(reach, 1e-3);
  for (std::uint32_t i = 0; i < n; ++i)
    if (finite_agent(agents, i, velocity))
      grid.cells[Grid::key(grid.coord(agents.px[i]), grid.coord(agents.py[i]))].push_back(i);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!finite_agent(agents, i, velocity)) continue;
    const std::int64_t cx = grid.coord(agents.px[i]), cy = grid.coord(agents.py[i]);
    for (std::int64_t y = cy - 1; y <= cy + 1; ++y)
      for (std::int64_t x = cx - 1; x <= cx + 1; ++x) {
        const auto it = grid.cells.find(Grid::key(x, y));
        if (it == grid.cells.end()) continue;
        for (std::uint32_t j : it->second) {
          if (j <= i) continue;
          const double dx = agents.px[j] - agents.px[i], dy = agents.py[j] - agents.py[i];
          const double limit = agents.radius[i] + agents.radius[j] + (velocity[i].norm() + velocity[j].norm()) * dt;
          if (dx * dx + dy * dy <= limit * limit) pairs.emplace_back(i, j);
        }
      }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::vector<std::uint32_t>> near_walls(walls ? n : 0);
  if (walls && !walls->empty())
    for (std::size_t i = 0; i < n; ++i)
      if (finite_agent(agents, i, velocity))
        walls->near({agents.px[i], agents.py[i]}, agents.radius[i] + velocity[i].norm() * dt, near_walls[i]);

  std::vector<double> factor(n, 1.0), wanted(n);
  const auto conflicts = [&](std::vector<double>& out) {
    bool any = false;
    out = factor;
    for (const auto& [i, j] : pairs) {
      const Vec2 d(agents.px[j] - agents.px[i], agents.py[j] - agents.py[i]);
      const Vec2 w = velocity[j] * factor[j] - velocity[i] * factor[i];
      const double t = first_contact(d, w, agents.radius[i] + agents.radius[j]);
      if (t < dt) {
        any = true;
        out[i] = std::min(out[i], factor[i] * (t / dt) * kShrink);
        out[j] = std::min(out[j], factor[j] * (t / dt) * kShrink);
      }
    }
    for (std::size_t i = 0; i < near_walls.size(); ++i)
      for (std::uint32_t wall : near_walls[i]) {
        const double t = first_wall_contact({agents.px[i], agents.py[i]}, velocity[i] * factor[i], agents.radius[i],
                                            walls->walls()[wall]);
        if (t < dt) {
          any = true;
          out[i] = std::min(out[i], factor[i] * (t / dt) * kShrink);
        }
      }
    return any;
  };

  // Slow down to the contact times until they agree; then stop whoever is
  // still in conflict (a round only ever lowers factors, so it ends).
  constexpr int kSlowRounds = 8;
  while (conflicts(wanted)) {
    ++stats.rounds;
    if (stats.rounds > kSlowRounds)
      for (std::size_t i = 0; i < n; ++i)
        if (wanted[i] < factor[i]) wanted[i] = 0;
    factor = wanted;
    if (stats.rounds > kSlowRounds + static_cast<int>(n)) break;  // cannot happen: each round stops someone
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (factor[i] >= 1.0) continue;
    velocity[i] *= factor[i];
    ++stats.slowed;
    if (factor[i] == 0) ++stats.stopped;
  }
  return stats;
}

}  // namespace throng::crowd
