#include "throng/crowd/avoidance.hpp"

#include "agent_problem.hpp"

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
  const std::vector<char> finite = detail::finite_agents(agents);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 32), [&](const tbb::blocked_range<std::size_t>& range) {
    detail::ProblemScratch scratch;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!finite[i]) continue;
      const LocalProblem problem = detail::gather_problem(agents, finite, neighbours, walls, params, i, scratch);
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
