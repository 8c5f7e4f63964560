#include "throng/planning/flat_astar.hpp"

#include "astar_core.hpp"

#include <algorithm>
#include <vector>

namespace throng::planning {

using detail::kNone;
using detail::LeafStep;

namespace {

// Both directions of one straight path inside a convex cell (L&D 2004 §3.3:
// a cell joins every pair of key points on different free segments).
struct CellArc {
  std::uint32_t to = 0;    // key point
  std::uint32_t cell = 0;  // the cell the segment crosses
  double length = 0;
};

// The key-point graph of every leaf cell's paths, as compressed rows;
// read-only after construction.
struct CellGraph {
  const navmesh::NavMesh& navmesh;
  std::vector<double> key_width;
  std::vector<std::uint32_t> first_arc;  // CSR offsets per key point
  std::vector<CellArc> arcs;
};

void build_cell_arcs(const navmesh::NavMesh& navmesh, std::vector<std::uint32_t>& first_arc,
                     std::vector<CellArc>& arcs) {
  const navmesh::Roadmap& roadmap = navmesh.roadmap;
  first_arc.assign(roadmap.key_points.size() + 1, 0);
  const std::uint32_t leaves = navmesh.tree.leaf_count;
  const std::uint32_t leaf_paths_end = roadmap.node_first_path[leaves];
  for (std::uint32_t i = 0; i < leaf_paths_end; ++i) {
    ++first_arc[roadmap.paths[i].from + 1];
    ++first_arc[roadmap.paths[i].to + 1];
  }
  for (std::size_t key = 0; key + 1 < first_arc.size(); ++key) first_arc[key + 1] += first_arc[key];
  arcs.resize(first_arc.back());
  std::vector<std::uint32_t> fill(first_arc.begin(), first_arc.end() - 1);
  for (std::uint32_t cell = 0; cell < leaves; ++cell)
    for (std::uint32_t i = roadmap.node_first_path[cell]; i < roadmap.node_first_path[cell + 1]; ++i) {
      const navmesh::RoadmapPath& path = roadmap.paths[i];
      arcs[fill[path.from]++] = {path.to, cell, path.length};
      arcs[fill[path.to]++] = {path.from, cell, path.length};
    }
}

// The graph A* sees for one request: key points [0, K), then the start (K)
// and the goal (K + 1). An arc's `via` is the cell it crosses.
class FlatGraph : public detail::KeyPointNodes {
 public:
  FlatGraph(const CellGraph& state, const PathRequest& request)
      : KeyPointNodes(state.navmesh, state.key_width, request), state_(state) {}

  template <class Emit>
  void for_each_arc(std::uint32_t node, Emit&& emit) const {
    if (node == start_) {
      emit_cell_keys(request_.start_cell, emit);
      return;
    }
    for (std::uint32_t a = state_.first_arc[node]; a < state_.first_arc[node + 1]; ++a) {
      const CellArc& arc = state_.arcs[a];
      if (open(arc.to)) emit(arc.to, arc.length, arc.cell);
    }
    // The goal joins the key points of its cell by straight lines.
    const auto& cells = state_.navmesh.cells.portals[state_.navmesh.roadmap.key_points[node].portal].cells;
    if (cells[0] == request_.goal_cell || cells[1] == request_.goal_cell)
      emit(goal_, (request_.goal - position(node)).norm(), request_.goal_cell);
  }

 private:
  template <class Emit>
  void emit_cell_keys(std::uint32_t cell, Emit& emit) const {
    const std::uint32_t k = state_.navmesh.roadmap.keys_per_portal;
    for (std::uint32_t portal : state_.navmesh.tree.nodes[cell].boundary_portals)
      for (std::uint32_t key = portal * k; key < portal * k + k; ++key)
        if (open(key)) emit(key, (position(key) - request_.start).norm(), cell);
  }

  const CellGraph& state_;
};

}  // namespace

struct FlatPlanner::State {
  CellGraph graph;
  detail::SearchScratch scratch;  // per-thread query state
  std::vector<LeafStep> steps;

  explicit State(const navmesh::NavMesh& mesh) : graph{mesh, detail::key_widths(mesh), {}, {}} {
    build_cell_arcs(mesh, graph.first_arc, graph.arcs);
  }
};

FlatPlanner::FlatPlanner(const navmesh::NavMesh& navmesh) : state_(std::make_unique<State>(navmesh)) {}
FlatPlanner::~FlatPlanner() = default;
FlatPlanner::FlatPlanner(FlatPlanner&&) noexcept = default;
FlatPlanner& FlatPlanner::operator=(FlatPlanner&&) noexcept = default;

PathResult FlatPlanner::find_path(const PathRequest& request) {
  if (request.start_cell == request.goal_cell) return detail::direct_path(request);
  State& state = *state_;
  const FlatGraph graph(state.graph, request);
  state.scratch.begin(graph.node_count());
  PathResult result;
  if (!detail::run_astar(graph, state.scratch, graph.start(), graph.goal(), result.expanded_nodes)) return result;
  // Walk the parents back from the goal; each node's `via` is the cell of
  // the segment that reached it.
  state.steps.clear();
  for (std::uint32_t node = graph.goal(); node != graph.start(); node = state.scratch.parent(node))
    state.steps.push_back({state.scratch.via(node), node == graph.goal() ? kNone : node});
  std::reverse(state.steps.begin(), state.steps.end());
  detail::assemble_path(state.graph.navmesh, request, state.steps, result);
  return result;
}

}  // namespace throng::planning
