#pragma once
// Who each agent considers in local avoidance: neighbour lists in compressed
// row form, built by a k-d tree query or read off the Delaunay graph.

#include "throng/core/geometry.hpp"

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace throng::crowd {

class AgentState;
class WallIndex;
struct WallCandidates;

// Neighbours of agent slot i are slots[offsets[i] .. offsets[i+1]), nearest
// first (ties broken by slot), never containing i itself.
struct NeighbourLists {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> slots;

  std::size_t agent_count() const { return offsets.size() - 1; }
  std::span<const std::uint32_t> of(std::size_t agent) const {
    return {slots.data() + offsets[agent], slots.data() + offsets[agent + 1]};
  }
  void clear(std::size_t agents) {
    offsets.assign(agents + 1, 0);
    slots.clear();
  }
};

enum class NeighbourGraph {
  delaunay,    // Delaunay 1-ring, filtered by visibility (L&D §4.1)
  delaunay2,   // Delaunay 2-ring, filtered by visibility
  kdtree,      // k nearest within a radius (the RVO2 / ClearPath way)
};
std::string_view to_string(NeighbourGraph graph);
// Parses "delaunay", "delaunay2", "kdtree"; throws std::invalid_argument.
NeighbourGraph parse_neighbour_graph(std::string_view name);

struct NeighbourQuery {
  std::size_t max_neighbours = 10;  // kept after sorting by distance
  double max_distance = 15.0;       // [m] centre to centre
};

// k nearest neighbours of every agent within max_distance, by a k-d tree
// (nanoflann). Deterministic: ties by distance are broken by slot.
void nearest_neighbours(const AgentState& agents, const NeighbourQuery& query, NeighbourLists& out);

// Keeps only the neighbours whose centre-to-centre segment crosses no wall,
// then the nearest max_neighbours within max_distance of those. With
// candidates, only the candidate walls of the two agents are tested (the
// same walls from both ends, so visibility stays mutual).
void filter_neighbours(const AgentState& agents, const WallIndex& walls, const NeighbourQuery& query,
                       NeighbourLists& lists, const WallCandidates* candidates = nullptr);

}  // namespace throng::crowd
