#include "systems.hpp"

namespace throng::runtime::detail {

NeighbourSystem::NeighbourSystem(const Parameters& parameters) : graph_(parameters.neighbour_graph) {
  query_.max_neighbours = parameters.max_neighbours;
  query_.max_distance = parameters.neighbour_distance_m;
}

void NeighbourSystem::run(CrowdState& crowd) {
  const World& world = crowd.world;
  open_ = world.open();
  if (!open_) {
    agent_cell_.resize(crowd.agents.size());
    for_each_slot(crowd.agents.size(), [&](std::size_t i) {
      const std::uint32_t cell = crowd.walkers[i].cell;
      agent_cell_[i] = cell == planning::kNoCell ? crowd::WallCandidates::kNoGroup : cell;
    });
    wall_candidates_ = {agent_cell_, world.boundaries.walls_begin, world.boundaries.near_walls};
  }
  crowd::NeighbourLists& lists = crowd.step.neighbours;
  if (graph_ == crowd::NeighbourGraph::kdtree) {
    crowd::nearest_neighbours(crowd.agents, query_, lists);
  } else {
    delaunay_.update(crowd.agents.px, crowd.agents.py);
    delaunay_.neighbours(graph_ == crowd::NeighbourGraph::delaunay ? 1 : 2, query_, lists);
  }
  if (!crowd.walls.empty()) crowd::filter_neighbours(crowd.agents, crowd.walls, query_, lists, wall_candidates());
}

LocalModelSystem::LocalModelSystem(const Parameters& parameters) : model_(parameters.local_model) {
  params_.dt = parameters.dt;
  params_.time_horizon = parameters.time_horizon_s;
  params_.wall_time_horizon = parameters.wall_time_horizon_s;
}

crowd::AvoidanceStats LocalModelSystem::run(CrowdState& crowd, const crowd::WallCandidates* wall_candidates) {
  params_.wall_candidates = wall_candidates;
  crowd::AvoidanceStats stats;
  crowd::solve_velocities(model_, crowd.agents, crowd.step.neighbours, crowd.wall_index(), params_,
                          crowd.step.new_velocity, &stats);
  return stats;
}

}  // namespace throng::runtime::detail
