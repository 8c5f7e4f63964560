#include "throng/planning/hierarchical_astar.hpp"

#include <stdexcept>

namespace throng::planning {

struct HierarchicalPlanner::State {};
HierarchicalPlanner::HierarchicalPlanner(const navmesh::NavMesh&) : state_(std::make_unique<State>()) {}
HierarchicalPlanner::~HierarchicalPlanner() = default;
HierarchicalPlanner::HierarchicalPlanner(HierarchicalPlanner&&) noexcept = default;
HierarchicalPlanner& HierarchicalPlanner::operator=(HierarchicalPlanner&&) noexcept = default;
PathResult HierarchicalPlanner::find_path(const PathRequest&) { throw std::logic_error("find_path: not implemented yet"); }

}  // namespace throng::planning
