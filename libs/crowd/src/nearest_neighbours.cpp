#include "throng/crowd/neighbours.hpp"

namespace throng::crowd {

void nearest_neighbours(const AgentState&, const NeighbourQuery&, NeighbourLists& out) { out.clear(0); }
void filter_neighbours(const AgentState&, const WallIndex&, const NeighbourQuery&, NeighbourLists&) {}

}  // namespace throng::crowd
