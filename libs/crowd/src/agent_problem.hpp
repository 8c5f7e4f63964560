#pragma once
// The gather shared by solve_velocities' scalar path (avoidance.cpp) and
// P-ClearPath's batch driver (pclearpath.cpp): one agent's LocalProblem from
// the crowd's arrays, with non-finite agents and walls left out.

#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/walls.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace throng::crowd::detail {

inline bool finite_agent(const AgentState& a, std::size_t i) {
  return std::isfinite(a.px[i]) && std::isfinite(a.py[i]) && std::isfinite(a.vx[i]) && std::isfinite(a.vy[i]) &&
         std::isfinite(a.pref_vx[i]) && std::isfinite(a.pref_vy[i]) && std::isfinite(a.radius[i]) &&
         a.radius[i] > 0 && std::isfinite(a.max_speed[i]) && std::isfinite(a.max_acceleration[i]);
}

// finite_agent of every slot, computed once per solve rather than once per
// neighbour reference.
inline std::vector<char> finite_agents(const AgentState& agents) {
  std::vector<char> finite(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) finite[i] = finite_agent(agents, i);
  return finite;
}

struct ProblemScratch {
  std::vector<Disc> discs;
  std::vector<std::uint32_t> wall_ids;
  std::vector<Segment2> wall_segments;
};

// The walls agent i considers: its candidates (params.wall_candidates) or
// the index's walls, within wall_distance of it, in index order.
inline void near_walls(const AgentState& agents, const WallIndex& walls, const AvoidanceParams& params, std::size_t i,
                       std::vector<std::uint32_t>& out) {
  out.clear();
  const Vec2 p{agents.px[i], agents.py[i]};
  const double reach = params.wall_distance + agents.radius[i];
  if (!params.wall_candidates) {
    walls.near(p, reach, out);
    return;
  }
  for (const std::uint32_t w : params.wall_candidates->of_agent(i))
    if (w < walls.walls().size() && walls.walls()[w].distance(p) <= reach) out.push_back(w);
}

// Agent i's problem; its spans point into `scratch`.
inline LocalProblem gather_problem(const AgentState& agents, const std::vector<char>& finite,
                                   const NeighbourLists& lists, const WallIndex* walls, const AvoidanceParams& params,
                                   std::size_t i, ProblemScratch& scratch) {
  const std::size_t n = agents.size();
  scratch.discs.clear();
  if (i < lists.agent_count())
    for (std::uint32_t j : lists.of(i))
      if (j < n && finite[j])
        scratch.discs.push_back({{agents.px[j], agents.py[j]}, {agents.vx[j], agents.vy[j]}, agents.radius[j]});
  scratch.wall_segments.clear();
  const Vec2 p{agents.px[i], agents.py[i]};
  if (walls && !walls->empty()) {
    near_walls(agents, *walls, params, i, scratch.wall_ids);
    for (std::uint32_t w : scratch.wall_ids) scratch.wall_segments.push_back(walls->walls()[w]);
  }
  LocalProblem problem;
  problem.self = {p, {agents.vx[i], agents.vy[i]}, {agents.pref_vx[i], agents.pref_vy[i]}, agents.radius[i],
                  agents.max_speed[i], agents.max_acceleration[i]};
  problem.neighbours = scratch.discs;
  problem.walls = scratch.wall_segments;
  return problem;
}

}  // namespace throng::crowd::detail
