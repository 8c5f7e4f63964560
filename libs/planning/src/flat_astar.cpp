#include "throng/planning/flat_astar.hpp"

#include <stdexcept>

namespace throng::planning {

struct FlatPlanner::State {};
FlatPlanner::FlatPlanner(const navmesh::NavMesh&) : state_(std::make_unique<State>()) {}
FlatPlanner::~FlatPlanner() = default;
FlatPlanner::FlatPlanner(FlatPlanner&&) noexcept = default;
FlatPlanner& FlatPlanner::operator=(FlatPlanner&&) noexcept = default;
PathResult FlatPlanner::find_path(const PathRequest&) { throw std::logic_error("find_path: not implemented yet"); }

}  // namespace throng::planning
