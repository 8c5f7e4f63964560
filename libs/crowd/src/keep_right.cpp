#include "throng/crowd/keep_right.hpp"

#include "agent_grid.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace throng::crowd {
namespace {

constexpr double kAgainstCosine = -0.5;  // directions more than 120° apart are oncoming

// The oncoming weight ahead of agent i.
double oncoming_weight(const AgentState& agents, const AgentGrid& grid, std::size_t i, double radius) {
  const double ex = agents.pref_vx[i], ey = agents.pref_vy[i];
  const double e = std::hypot(ex, ey);
  double weight = 0;
  grid.for_each_near(agents.px[i], agents.py[i], [&](std::uint32_t j) {
    if (j == i) return;
    const double dx = agents.px[j] - agents.px[i], dy = agents.py[j] - agents.py[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 > radius * radius || dx * ex + dy * ey <= 0) return;
    const double fx = agents.pref_vx[j], fy = agents.pref_vy[j];
    const double f = std::hypot(fx, fy);
    if (f == 0 || (ex * fx + ey * fy) > kAgainstCosine * e * f) return;
    weight += 1 - std::sqrt(d2) / radius;
  });
  return weight;
}

}  // namespace

void apply_keep_right(AgentState& agents, const KeepRightParams& params) {
  const std::size_t n = agents.size();
  if (n == 0) return;
  const AgentGrid grid(agents, params.radius);
  const double max_angle = params.max_angle_deg * std::numbers::pi / 180;
  std::vector<double> angle(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (agents.pref_vx[i] == 0 && agents.pref_vy[i] == 0) continue;
      angle[i] = max_angle * std::min(1.0, oncoming_weight(agents, grid, i, params.radius) / params.full_weight);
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
