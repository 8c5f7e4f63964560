#include "throng/planning/hierarchical_astar.hpp"

#include "astar_core.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace throng::planning {

using detail::kNone;
using detail::kUnreached;
using detail::LeafStep;

namespace {

// One direction of a stored path of a tree node (an abstract traversal or a
// leaf cell's straight path), seen from the key point it leaves.
struct NodeArc {
  std::uint32_t to = 0;    // key point
  std::uint32_t node = 0;  // tree node that stores the path
  std::uint32_t path = 0;  // index into Roadmap::paths
  bool reversed = false;   // walked to -> from
  double length = 0;
};

// Everything the planner derives from the navmesh once; read-only after
// construction, so it could be shared, but each planner keeps its own.
struct TreeRoadmap {
  const navmesh::NavMesh& navmesh;
  std::vector<double> key_width;
  // What the descent asks of every node it climbs through, packed for the
  // cache: a climb from a cell touches one entry per level.
  struct NodeInfo {
    // The narrowest portal any of the node's stored paths crosses strictly
    // between its ends. The bake searched traversals without knowing the
    // agent (L&D 2004 §3.3 stores one set for everyone): a node is kept
    // whole only for agents this narrow; the ends are key points, checked
    // on their own.
    double interior_width = kUnreached;
    std::uint32_t parent = kNone;
    bool has_paths = true;  // Roadmap::node_has_paths
  };
  std::vector<NodeInfo> node_info;
  // Arcs grouped by (node, boundary key point): node n's key j-th in its
  // boundary order owns slot node_first_slot[n] + j, slots are CSR rows.
  std::vector<std::uint32_t> node_first_slot;  // per node, with a final sentinel
  std::vector<std::uint32_t> slot_first_arc;   // per slot, with a final sentinel
  std::vector<NodeArc> arcs;
  std::vector<std::uint32_t> component;  // per cell: connected part, ignoring widths

  explicit TreeRoadmap(const navmesh::NavMesh& mesh);
  std::uint32_t slot(std::uint32_t node, std::uint32_t key) const;

 private:
  void describe_nodes();
  void build_arcs();
  void find_components();
};

TreeRoadmap::TreeRoadmap(const navmesh::NavMesh& mesh) : navmesh(mesh), key_width(detail::key_widths(mesh)) {
  const navmesh::AbstractionTree& tree = mesh.tree;
  const navmesh::Roadmap& roadmap = mesh.roadmap;
  if (roadmap.node_first_path.size() != tree.nodes.size() + 1 || roadmap.node_has_paths.size() != tree.nodes.size())
    throw std::invalid_argument("HierarchicalPlanner: the roadmap does not match the abstraction tree");
  for (const navmesh::AbstractNode& node : tree.nodes)
    if (!std::is_sorted(node.boundary_portals.begin(), node.boundary_portals.end()))
      throw std::invalid_argument("HierarchicalPlanner: boundary portals must be sorted");
  describe_nodes();
  build_arcs();
  find_components();
}

// The interior width of every stored path, expanded once through its
// references. Children's paths come before their parents' (the bake stores
// them in node order, children first), so one pass sees every part ready.
void TreeRoadmap::describe_nodes() {
  const navmesh::Roadmap& roadmap = navmesh.roadmap;
  std::vector<double> path_interior_width(roadmap.paths.size(), kUnreached);
  for (std::size_t i = 0; i < roadmap.paths.size(); ++i) {
    const navmesh::RoadmapPath& path = roadmap.paths[i];
    double narrowest = kUnreached;
    for (std::uint32_t j = 0; j < path.part_count; ++j) {
      const navmesh::PathRef& part = roadmap.parts[path.first_part + j];
      narrowest = std::min(narrowest, path_interior_width[part.path]);
      if (j == 0) continue;
      // The joint between two parts: a key point the agent walks through.
      const navmesh::RoadmapPath& child = roadmap.paths[part.path];
      narrowest = std::min(narrowest, key_width[part.reversed ? child.to : child.from]);
    }
    path_interior_width[i] = narrowest;
  }
  node_info.resize(navmesh.tree.nodes.size());
  for (std::size_t n = 0; n < navmesh.tree.nodes.size(); ++n) {
    NodeInfo& info = node_info[n];
    info.parent = navmesh.tree.nodes[n].parent;
    info.has_paths = roadmap.node_has_paths[n] != 0;
    for (std::uint32_t i = roadmap.node_first_path[n]; i < roadmap.node_first_path[n + 1]; ++i)
      info.interior_width = std::min(info.interior_width, path_interior_width[i]);
  }
}

std::uint32_t TreeRoadmap::slot(std::uint32_t node, std::uint32_t key) const {
  const std::vector<std::uint32_t>& portals = navmesh.tree.nodes[node].boundary_portals;
  const std::uint32_t k = navmesh.roadmap.keys_per_portal;
  const auto position = std::lower_bound(portals.begin(), portals.end(), key / k) - portals.begin();
  return node_first_slot[node] + static_cast<std::uint32_t>(position) * k + key % k;
}

void TreeRoadmap::build_arcs() {
  const navmesh::AbstractionTree& tree = navmesh.tree;
  const navmesh::Roadmap& roadmap = navmesh.roadmap;
  const std::uint32_t k = roadmap.keys_per_portal;
  node_first_slot.assign(tree.nodes.size() + 1, 0);
  for (std::size_t n = 0; n < tree.nodes.size(); ++n)
    node_first_slot[n + 1] = node_first_slot[n] +
                             (roadmap.node_has_paths[n] ? static_cast<std::uint32_t>(tree.nodes[n].boundary_portals.size()) * k : 0);
  slot_first_arc.assign(node_first_slot.back() + 1, 0);
  const auto for_each_stored_path = [&](auto&& visit) {
    for (std::uint32_t n = 0; n < tree.nodes.size(); ++n)
      if (roadmap.node_has_paths[n])
        for (std::uint32_t i = roadmap.node_first_path[n]; i < roadmap.node_first_path[n + 1]; ++i) visit(n, i);
  };
  for_each_stored_path([&](std::uint32_t n, std::uint32_t i) {
    ++slot_first_arc[slot(n, roadmap.paths[i].from) + 1];
    ++slot_first_arc[slot(n, roadmap.paths[i].to) + 1];
  });
  for (std::size_t s = 0; s + 1 < slot_first_arc.size(); ++s) slot_first_arc[s + 1] += slot_first_arc[s];
  arcs.resize(slot_first_arc.back());
  std::vector<std::uint32_t> fill(slot_first_arc.begin(), slot_first_arc.end() - 1);
  for_each_stored_path([&](std::uint32_t n, std::uint32_t i) {
    const navmesh::RoadmapPath& path = roadmap.paths[i];
    arcs[fill[slot(n, path.from)]++] = {path.to, n, i, false, path.length};
    arcs[fill[slot(n, path.to)]++] = {path.from, n, i, true, path.length};
  });
}

// Union-find over the portals: a query between two parts fails at once
// instead of searching the whole part it starts in.
void TreeRoadmap::find_components() {
  component.resize(navmesh.cells.cells.size());
  for (std::uint32_t c = 0; c < component.size(); ++c) component[c] = c;
  const auto find = [this](std::uint32_t c) {
    while (component[c] != c) c = component[c] = component[component[c]];
    return c;
  };
  for (const navmesh::Portal& portal : navmesh.cells.portals) {
    const std::uint32_t a = find(portal.cells[0]), b = find(portal.cells[1]);
    if (a != b) component[std::max(a, b)] = std::min(a, b);
  }
  for (std::uint32_t c = 0; c < component.size(); ++c) component[c] = find(c);
}

// Per-node marks of one query, forgotten in O(1) by bumping a stamp.
class NodeMarks {
 public:
  void begin(std::size_t count) {
    if (stamp_.size() < count) {
      stamp_.resize(count, 0);
      value_.resize(count, 0);
    }
    if (++current_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0);
      current_ = 1;
    }
  }
  void set(std::uint32_t node, std::uint32_t value) {
    stamp_[node] = current_;
    value_[node] = value;
  }
  bool has(std::uint32_t node) const { return stamp_[node] == current_; }
  std::uint32_t get(std::uint32_t node) const { return has(node) ? value_[node] : 0; }

 private:
  std::vector<std::uint32_t> stamp_, value_;
  std::uint32_t current_ = 0;
};

constexpr std::uint32_t kHoldsStart = 1, kHoldsGoal = 2;

// The per-thread scratch of the queries: nothing here survives a query's
// meaning, only its capacity.
struct QueryScratch {
  NodeMarks ancestors;  // kHoldsStart | kHoldsGoal per node
  NodeMarks owner;      // per cell: the kept node holding it, cached
  detail::SearchScratch search;
  std::vector<std::uint32_t> edges;  // found path, goal first: nodes whose `via` to expand
  std::vector<LeafStep> steps;
};

// The kept set of L&D 2004 §3.3 (S_result), decided cell by cell. The
// descent splits a node into its children when it holds the start or the
// goal cell (but is not that cell), when the bake stored no traversals for
// it, or when one of its traversals crosses a portal too narrow for this
// agent (a wider way through it, which the stored shortest traversal hides,
// is then found among its children). Every other node it reaches is kept
// whole.
//
// The paper descends from C_top, the lowest node holding both cells; this
// descends from the root. The nodes above C_top hold both cells, so they are
// split anyway, and their other children join the graph whole: a few coarse
// nodes that carry the ways around C_top. Measured on the scene models,
// C_top alone gave paths 2.7 % (city) to 22 % (building) longer than the
// optimum on average, and needed a second search whenever the only way wide
// enough left C_top; from the root the answer is the flat optimum (a flat
// path splits into runs inside kept nodes, each no shorter than the stored
// traversal it can be replaced by), with fewer expanded nodes.
class KeptSet {
 public:
  KeptSet(const TreeRoadmap& roadmap, QueryScratch& scratch, double min_width)
      : roadmap_(roadmap), scratch_(scratch), min_width_(min_width) {
    scratch_.owner.begin(roadmap.navmesh.tree.leaf_count);
  }

  // The kept node holding `cell`: the highest node on the way up from the
  // cell at which the descent stops. Found lazily, for the cells the search
  // reaches only, so a query never walks the whole tree. Holding the start
  // or the goal, and having no stored paths, both pass from a node to its
  // parent: the climb ends at the first such node.
  std::uint32_t owner(std::uint32_t cell) {
    if (scratch_.owner.has(cell)) return scratch_.owner.get(cell);
    std::uint32_t owner = cell;
    for (std::uint32_t node = roadmap_.node_info[cell].parent; node != kNone; node = roadmap_.node_info[node].parent) {
      const TreeRoadmap::NodeInfo& info = roadmap_.node_info[node];
      if (!info.has_paths || scratch_.ancestors.has(node)) break;
      if (info.interior_width >= min_width_) owner = node;
    }
    scratch_.owner.set(cell, owner);
    return owner;
  }

 private:
  const TreeRoadmap& roadmap_;
  QueryScratch& scratch_;
  double min_width_;
};

// The planning graph of the kept set: key points [0, K), the start (K), the
// goal (K + 1). An arc's `via` indexes TreeRoadmap::arcs, or is none for
// the straight segments from the start and to the goal.
class KeptGraph : public detail::KeyPointNodes {
 public:
  KeptGraph(const TreeRoadmap& roadmap, KeptSet& kept, const PathRequest& request)
      : KeyPointNodes(roadmap.navmesh, roadmap.key_width, request), roadmap_(roadmap), kept_(kept) {}

  template <class Emit>
  void for_each_arc(std::uint32_t node, Emit&& emit) {
    if (node == start_) {
      emit_start_keys(emit);
      return;
    }
    const auto& cells = roadmap_.navmesh.cells.portals[roadmap_.navmesh.roadmap.key_points[node].portal].cells;
    const std::uint32_t first = kept_.owner(cells[0]);
    emit_node_arcs(first, node, emit);
    if (const std::uint32_t second = kept_.owner(cells[1]); second != first) emit_node_arcs(second, node, emit);
    if (cells[0] == request_.goal_cell || cells[1] == request_.goal_cell)
      emit(goal_, (request_.goal - position(node)).norm(), kNone);
  }

 private:
  template <class Emit>
  void emit_node_arcs(std::uint32_t node, std::uint32_t key, Emit& emit) const {
    const std::uint32_t slot = roadmap_.slot(node, key);
    for (std::uint32_t a = roadmap_.slot_first_arc[slot]; a < roadmap_.slot_first_arc[slot + 1]; ++a) {
      const NodeArc& arc = roadmap_.arcs[a];
      // The owner's traversals are all wide enough (KeptSet splits the
      // others); only the far end's portal is left to check.
      if (open(arc.to)) emit(arc.to, arc.length, a);
    }
  }

  // L&D 2004 §3.3: the start joins the key points on its cell's boundary.
  template <class Emit>
  void emit_start_keys(Emit& emit) const {
    const std::uint32_t k = roadmap_.navmesh.roadmap.keys_per_portal;
    for (std::uint32_t portal : roadmap_.navmesh.tree.nodes[request_.start_cell].boundary_portals)
      for (std::uint32_t key = portal * k; key < portal * k + k; ++key)
        if (open(key)) emit(key, (position(key) - request_.start).norm(), kNone);
  }

  const TreeRoadmap& roadmap_;
  KeptSet& kept_;
};

}  // namespace

struct HierarchicalPlanner::State {
  TreeRoadmap roadmap;
  QueryScratch scratch;

  explicit State(const navmesh::NavMesh& navmesh) : roadmap(navmesh) {}

  void mark_ancestors(std::uint32_t start_cell, std::uint32_t goal_cell);
  bool search(const PathRequest& request, PathResult& result);
  void expand(std::uint32_t node, std::uint32_t path, bool reversed);
  void collect_steps(const KeptGraph& graph, const PathRequest& request);
};

// Marks every node holding the start or the goal cell: the nodes the
// descent of L&D 2004 §3.3 splits whatever their stored paths.
void HierarchicalPlanner::State::mark_ancestors(std::uint32_t start_cell, std::uint32_t goal_cell) {
  const auto& info = roadmap.node_info;
  scratch.ancestors.begin(info.size());
  for (std::uint32_t n = start_cell; n != kNone; n = info[n].parent) scratch.ancestors.set(n, kHoldsStart);
  for (std::uint32_t n = goal_cell; n != kNone; n = info[n].parent)
    scratch.ancestors.set(n, scratch.ancestors.get(n) | kHoldsGoal);
}

// Materialises a stored path through its references, down to the straight
// paths of the leaf cells (L&D 2004 §3.3).
void HierarchicalPlanner::State::expand(std::uint32_t node, std::uint32_t path, bool reversed) {
  const navmesh::Roadmap& map = roadmap.navmesh.roadmap;
  const navmesh::RoadmapPath& stored = map.paths[path];
  if (node < roadmap.navmesh.tree.leaf_count) {
    scratch.steps.push_back({node, reversed ? stored.from : stored.to});
    return;
  }
  for (std::uint32_t i = 0; i < stored.part_count; ++i) {
    const navmesh::PathRef& part = map.parts[stored.first_part + (reversed ? stored.part_count - 1 - i : i)];
    expand(part.node, part.path, part.reversed != reversed);
  }
}

void HierarchicalPlanner::State::collect_steps(const KeptGraph& graph, const PathRequest& request) {
  scratch.edges.clear();
  for (std::uint32_t n = graph.goal(); n != graph.start(); n = scratch.search.parent(n)) scratch.edges.push_back(n);
  scratch.steps.clear();
  for (auto it = scratch.edges.rbegin(); it != scratch.edges.rend(); ++it) {
    const std::uint32_t via = scratch.search.via(*it);
    if (via == kNone) {  // the straight segment out of the start cell or into the goal cell
      const bool to_goal = *it == graph.goal();
      scratch.steps.push_back({to_goal ? request.goal_cell : request.start_cell, to_goal ? kNone : *it});
      continue;
    }
    const NodeArc& arc = roadmap.arcs[via];
    expand(arc.node, arc.path, arc.reversed);
  }
}

bool HierarchicalPlanner::State::search(const PathRequest& request, PathResult& result) {
  mark_ancestors(request.start_cell, request.goal_cell);
  KeptSet kept(roadmap, scratch, 2 * request.radius);
  KeptGraph graph(roadmap, kept, request);
  scratch.search.begin(graph.node_count());
  if (!detail::run_astar(graph, scratch.search, graph.start(), graph.goal(), result.expanded_nodes)) return false;
  collect_steps(graph, request);
  detail::assemble_path(roadmap.navmesh, request, scratch.steps, result);
  return true;
}

HierarchicalPlanner::HierarchicalPlanner(const navmesh::NavMesh& navmesh) : state_(std::make_unique<State>(navmesh)) {}
HierarchicalPlanner::~HierarchicalPlanner() = default;
HierarchicalPlanner::HierarchicalPlanner(HierarchicalPlanner&&) noexcept = default;
HierarchicalPlanner& HierarchicalPlanner::operator=(HierarchicalPlanner&&) noexcept = default;

PathResult HierarchicalPlanner::find_path(const PathRequest& request) {
  if (request.start_cell == request.goal_cell) return detail::direct_path(request);
  State& state = *state_;
  PathResult result;
  if (state.roadmap.component[request.start_cell] != state.roadmap.component[request.goal_cell]) return result;
  state.search(request, result);
  return result;
}

}  // namespace throng::planning
