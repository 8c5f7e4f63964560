#include "throng/crowd/clearance.hpp"

#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/walls.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

bool finite_agent(const AgentState& a, std::size_t i, const std::vector<Vec2>& v) {
  return std::isfinite(a.px[i]) && std::isfinite(a.py[i]) && std::isfinite(a.radius[i]) && v[i].allFinite();
}

// For every agent, the agents it could touch within the step at full
// speed (slowing only shortens the paths, so the list stays complete):
// a uniform grid with cells as wide as the largest reach, counting-sorted.
void candidate_pairs(const AgentState& agents, const std::vector<Vec2>& velocity, double dt,
                     std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& others) {
  const std::size_t n = velocity.size();
  std::vector<std::uint32_t> live;
  double reach = 0;
  Aabb2 box;
  for (std::uint32_t i = 0; i < n; ++i)
    if (finite_agent(agents, i, velocity)) {
      live.push_back(i);
      reach = std::max(reach, 2 * (std::max(agents.radius[i], 0.0) + velocity[i].norm() * dt));
      box.add(Vec2(agents.px[i], agents.py[i]));
    }
  offsets.assign(n + 1, 0);
  others.clear();
  if (live.empty()) return;
  // Cells no smaller than the reach, and not many more than agents.
  double cell = std::max(reach, 1e-3);
  const Vec2 size = box.size();
  while ((size.x() / cell + 1) * (size.y() / cell + 1) > 4.0 * static_cast<double>(live.size()) + 1024) cell *= 2;
  const auto nx = static_cast<std::size_t>(size.x() / cell) + 1, ny = static_cast<std::size_t>(size.y() / cell) + 1;
  const auto cell_of = [&](std::uint32_t i, std::size_t& cx, std::size_t& cy) {
    cx = std::min(nx - 1, static_cast<std::size_t>((agents.px[i] - box.min.x()) / cell));
    cy = std::min(ny - 1, static_cast<std::size_t>((agents.py[i] - box.min.y()) / cell));
  };
  std::vector<std::uint32_t> start(nx * ny + 1, 0), sorted(live.size());
  for (std::uint32_t i : live) {
    std::size_t cx, cy;
    cell_of(i, cx, cy);
    ++start[cy * nx + cx + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i : live) {
    std::size_t cx, cy;
    cell_of(i, cx, cy);
    sorted[fill[cy * nx + cx]++] = i;
  }
  std::vector<std::vector<std::uint32_t>> lists(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, live.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::uint32_t i = live[k];
      std::size_t cx, cy;
      cell_of(i, cx, cy);
      for (std::size_t y = cy > 0 ? cy - 1 : 0; y <= std::min(ny - 1, cy + 1); ++y)
        for (std::size_t x = cx > 0 ? cx - 1 : 0; x <= std::min(nx - 1, cx + 1); ++x)
          for (std::uint32_t c = start[y * nx + x]; c < start[y * nx + x + 1]; ++c) {
            const std::uint32_t j = sorted[c];
            if (j == i) continue;
            const double dx = agents.px[j] - agents.px[i], dy = agents.py[j] - agents.py[i];
            const double limit = agents.radius[i] + agents.radius[j] + (velocity[i].norm() + velocity[j].norm()) * dt;
            if (dx * dx + dy * dy <= limit * limit) lists[i].push_back(j);
          }
    }
  });
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + static_cast<std::uint32_t>(lists[i].size());
  others.resize(offsets.back());
  for (std::size_t i = 0; i < n; ++i) std::copy(lists[i].begin(), lists[i].end(), others.begin() + offsets[i]);
}

}  // namespace

ClearanceStats enforce_clearance(const AgentState& agents, const WallIndex* walls, double dt,
                                 std::vector<Vec2>& velocity) {
  ClearanceStats stats;
  const std::size_t n = std::min(agents.size(), velocity.size());
  if (n == 0 || !(dt > 0)) return stats;

  std::vector<std::uint32_t> offsets, others;
  candidate_pairs(agents, velocity, dt, offsets, others);
  std::vector<std::vector<std::uint32_t>> near_walls(walls ? n : 0);
  if (walls && !walls->empty())
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        if (finite_agent(agents, i, velocity))
          walls->near({agents.px[i], agents.py[i]}, agents.radius[i] + velocity[i].norm() * dt, near_walls[i]);
    });

  // Each agent takes the earliest contact over its own list: a pair is
  // seen from both sides with the same numbers (d and w only change sign),
  // so both agents agree, and the result does not depend on the threads.
  // A pair in conflict approaches, so at least one of the two moves towards
  // the other and slows down.
  std::vector<double> factor(n, 1.0), wanted(n);
  const auto conflicts = [&](std::vector<double>& out) {
    std::vector<char> conflicted(n, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        double f = factor[i];
        for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
          const std::uint32_t j = others[k];
          const Vec2 d(agents.px[j] - agents.px[i], agents.py[j] - agents.py[i]);
          const Vec2 w = velocity[j] * factor[j] - velocity[i] * factor[i];
          const double t = first_contact(d, w, agents.radius[i] + agents.radius[j]);
          if (t >= dt) continue;
          conflicted[i] = 1;
          // Only an agent moving towards the other yields: slowing one that
          // walks away would let whoever pushes from behind stop a queue's head.
          if (velocity[i].dot(d) * factor[i] > 0) f = std::min(f, factor[i] * (t / dt) * kShrink);
        }
        if (i < near_walls.size())
          for (std::uint32_t wall : near_walls[i]) {
            const double t = first_wall_contact({agents.px[i], agents.py[i]}, velocity[i] * factor[i], agents.radius[i],
                                                walls->walls()[wall]);
            if (t < dt) f = std::min(f, factor[i] * (t / dt) * kShrink), conflicted[i] = 1;
          }
        out[i] = f;
      }
    });
    return std::any_of(conflicted.begin(), conflicted.end(), [](char c) { return c != 0; });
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
