#include "throng/crowd/avoidance.hpp"

#include "pclearpath.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/clearance.hpp"
#include "throng/crowd/clearpath.hpp"
#include "throng/crowd/orca.hpp"
#include "throng/crowd/reactive.hpp"
#include "throng/crowd/walls.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace throng::crowd {
namespace {

bool finite_agent(const AgentState& a, std::size_t i) {
  return std::isfinite(a.px[i]) && std::isfinite(a.py[i]) && std::isfinite(a.vx[i]) && std::isfinite(a.vy[i]) &&
         std::isfinite(a.pref_vx[i]) && std::isfinite(a.pref_vy[i]) && std::isfinite(a.radius[i]) &&
         a.radius[i] > 0 && std::isfinite(a.max_speed[i]) && std::isfinite(a.max_acceleration[i]);
}

}  // namespace

LocalResult solve_local(LocalModel model, const LocalProblem& problem, const AvoidanceParams& params) {
  switch (model) {
    case LocalModel::clearpath1: return clearpath_velocity(problem, params, true);
    case LocalModel::clearpath2: return clearpath_velocity(problem, params, false);
    case LocalModel::orca: return orca_velocity(problem, params);
    case LocalModel::reactive: return reactive_velocity(problem, params);
  }
  return {problem.self.preferred_velocity, false, 0, 0};
}

namespace {

// The scalar reference path: solve_local agent by agent.
void solve_each_agent(LocalModel model, const AgentState& agents, const NeighbourLists& neighbours,
                      const WallIndex* walls, const AvoidanceParams& params, std::vector<Vec2>& new_velocity,
                      std::vector<LocalResult>* results) {
  const std::size_t n = agents.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 32), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<Disc> discs;
    std::vector<std::uint32_t> wall_ids;
    std::vector<Segment2> wall_segments;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!finite_agent(agents, i)) continue;
      discs.clear();
      if (i < neighbours.agent_count())
        for (std::uint32_t j : neighbours.of(i))
          if (j < n && finite_agent(agents, j))
            discs.push_back({{agents.px[j], agents.py[j]}, {agents.vx[j], agents.vy[j]}, agents.radius[j]});
      wall_segments.clear();
      const Vec2 p{agents.px[i], agents.py[i]};
      if (walls && !walls->empty()) {
        wall_ids.clear();
        walls->near(p, params.wall_distance + agents.radius[i], wall_ids);
        for (std::uint32_t w : wall_ids) wall_segments.push_back(walls->walls()[w]);
      }
      LocalProblem problem;
      problem.self = {p, {agents.vx[i], agents.vy[i]}, {agents.pref_vx[i], agents.pref_vy[i]}, agents.radius[i],
                      agents.max_speed[i], agents.max_acceleration[i]};
      problem.neighbours = discs;
      problem.walls = wall_segments;
      LocalResult result = solve_local(model, problem, params);
      if (!result.velocity.allFinite()) result = {Vec2::Zero(), false, result.halvings, result.dropped};
      new_velocity[i] = result.velocity;
      if (results) (*results)[i] = result;
    }
  });
}

}  // namespace

void solve_velocities(LocalModel model, const AgentState& agents, const NeighbourLists& neighbours,
                      const WallIndex* walls, const AvoidanceParams& params, std::vector<Vec2>& new_velocity,
                      AvoidanceStats* stats) {
  const std::size_t n = agents.size();
  new_velocity.assign(n, Vec2::Zero());
  std::vector<LocalResult> results(stats ? n : 0);
  const bool clearpath = model == LocalModel::clearpath1 || model == LocalModel::clearpath2;
  if (clearpath && params.simd && clearpath::simd_available())
    clearpath::solve_batched(model == LocalModel::clearpath1, agents, neighbours, walls, params, new_velocity,
                             stats ? &results : nullptr);
  else
    solve_each_agent(model, agents, neighbours, walls, params, new_velocity, stats ? &results : nullptr);
  ClearanceStats clearance;
  if (model == LocalModel::clearpath1 && params.enforce_clearance)
    clearance = enforce_clearance(agents, walls, params.dt, new_velocity);
  if (stats) {
    *stats = {};
    stats->slowed = clearance.slowed;
    stats->stopped = clearance.stopped;
    for (std::size_t i = 0; i < n; ++i) {
      const LocalResult& r = results[i];
      const Vec2 pref{agents.pref_vx[i], agents.pref_vy[i]};
      if (r.velocity != pref) ++stats->solved;
      if (!r.feasible) ++stats->infeasible;
      stats->halvings += static_cast<std::size_t>(r.halvings);
      stats->dropped += static_cast<std::size_t>(r.dropped);
    }
  }
}

}  // namespace throng::crowd
