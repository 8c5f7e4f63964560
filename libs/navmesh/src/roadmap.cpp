#include "throng/navmesh/roadmap.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace throng::navmesh {

std::size_t Roadmap::memory_bytes() const {
  return key_points.size() * sizeof(KeyPoint) + paths.size() * sizeof(RoadmapPath) + parts.size() * sizeof(PathRef) +
         node_first_path.size() * sizeof(std::uint32_t) + node_has_paths.size();
}

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kUnreached = std::numeric_limits<double>::infinity();

// L&D 2004 §3.3: k key points per free segment. They keep the agent radius
// from the portal's ends (the walls' corners); for k ≥ 2 the outermost two sit
// exactly at that clearance, where shortest paths turn around corners. A
// portal too narrow for that gets all k at its middle: the planner filters
// portals by agent width anyway.
void place_key_points(const CellMesh& mesh, std::uint32_t k, double radius, std::vector<KeyPoint>& out) {
  out.reserve(mesh.portals.size() * k);
  for (std::size_t p = 0; p < mesh.portals.size(); ++p) {
    const Vec2& a = mesh.vertices[mesh.portals[p].a];
    const Vec2& b = mesh.vertices[mesh.portals[p].b];
    const double width = (b - a).norm();
    const double margin = width > 2 * radius ? radius / width : 0.5;
    for (std::uint32_t j = 0; j < k; ++j) {
      const double s = k == 1 ? 0.5 : static_cast<double>(j) / static_cast<double>(k - 1);
      const double t = margin + (1 - 2 * margin) * s;
      out.push_back({a + t * (b - a), static_cast<std::uint32_t>(p)});
    }
  }
}

// One direction of a child's stored path, as an edge of the graph Dijkstra
// searches inside an abstract node.
struct Arc {
  std::uint32_t from = 0, to = 0;  // local vertices
  double length = 0;
  PathRef ref;
};

class RoadmapBuilder {
 public:
  RoadmapBuilder(const CellMesh& mesh, const AbstractionTree& tree, const BakeParams& params);
  Roadmap build();

 private:
  void add_cell_paths(std::uint32_t cell);
  bool add_abstract_paths(std::uint32_t node);  // false: too large, stores no paths
  void build_local_graph(const AbstractNode& node);
  std::uint32_t local_vertex(std::uint32_t key);
  void clear_local_graph();
  void search_from(std::uint32_t source, std::size_t targets_wanted, const std::vector<bool>& is_target);
  void store_path(std::uint32_t source_key, std::uint32_t target_key);

  const CellMesh& mesh_;
  const AbstractionTree& tree_;
  std::uint32_t k_;
  std::size_t max_boundary_keys_;
  Roadmap roadmap_;

  // Scratch of the search inside one abstract node, reused from node to node.
  std::vector<std::uint32_t> local_of_key_;  // global key -> local vertex, or none
  std::vector<std::uint32_t> key_of_local_;
  std::vector<Arc> arcs_;
  std::vector<std::uint32_t> first_arc_;  // CSR offsets per local vertex
  std::vector<Arc> sorted_arcs_;
  std::vector<double> distance_;
  std::vector<std::uint32_t> arrival_;  // arc reaching each local vertex on its shortest path
  std::vector<PathRef> reversed_parts_;
};

RoadmapBuilder::RoadmapBuilder(const CellMesh& mesh, const AbstractionTree& tree, const BakeParams& params)
    : mesh_(mesh),
      tree_(tree),
      k_(static_cast<std::uint32_t>(params.key_points)),
      max_boundary_keys_(static_cast<std::size_t>(params.max_node_boundary_keys)) {
  check(params);
  roadmap_.keys_per_portal = k_;
  place_key_points(mesh, k_, params.agent_radius, roadmap_.key_points);
  local_of_key_.assign(roadmap_.key_points.size(), kNone);
}

// Children come before their parents in node order, so one pass in node
// order always finds the children's paths ready.
Roadmap RoadmapBuilder::build() {
  roadmap_.node_first_path.reserve(tree_.nodes.size() + 1);
  roadmap_.node_has_paths.reserve(tree_.nodes.size());
  for (std::size_t n = 0; n < tree_.nodes.size(); ++n) {
    roadmap_.node_first_path.push_back(static_cast<std::uint32_t>(roadmap_.paths.size()));
    const auto node = static_cast<std::uint32_t>(n);
    if (tree_.nodes[n].children.empty()) {
      add_cell_paths(node);
      roadmap_.node_has_paths.push_back(1);
    } else {
      roadmap_.node_has_paths.push_back(add_abstract_paths(node) ? 1 : 0);
    }
  }
  roadmap_.node_first_path.push_back(static_cast<std::uint32_t>(roadmap_.paths.size()));
  return std::move(roadmap_);
}

// L&D 2004 §3.3: a convex cell joins every pair of key points on different
// free segments by a straight path, n(n−1)k²/2 unordered pairs. Boundary
// portals are sorted, so the first portal's keys have the smaller indices.
void RoadmapBuilder::add_cell_paths(std::uint32_t cell) {
  const std::vector<std::uint32_t>& portals = tree_.nodes[cell].boundary_portals;
  const std::vector<KeyPoint>& keys = roadmap_.key_points;
  for (std::size_t i = 0; i < portals.size(); ++i)
    for (std::size_t j = i + 1; j < portals.size(); ++j)
      for (std::uint32_t a = portals[i] * k_; a < portals[i] * k_ + k_; ++a)
        for (std::uint32_t b = portals[j] * k_; b < portals[j] * k_ + k_; ++b)
          roadmap_.paths.push_back({a, b, (keys[b].position - keys[a].position).norm(), 0, 0});
}

// L&D 2004 §3.3: an abstract cell stores the paths between the key points on
// its boundary, as references to its children's paths. Dijkstra runs over
// one level only, the children's paths, so the graph stays small even near
// the root. Pairs on one portal are left out, as in a cell.
//
// A node with more boundary key points than params.max_node_boundary_keys
// stores none (their number grows as the square of the boundary: a stadium's
// concourse would hold millions), and neither does a node with such a child,
// whose paths its own would be made of; the planner descends into them.
bool RoadmapBuilder::add_abstract_paths(std::uint32_t node) {
  const AbstractNode& abstract = tree_.nodes[node];
  if (abstract.boundary_portals.size() * k_ > max_boundary_keys_) return false;
  for (std::uint32_t child : abstract.children)
    if (!roadmap_.node_has_paths[child]) return false;
  build_local_graph(abstract);
  std::vector<std::uint32_t> boundary_keys;
  for (std::uint32_t p : abstract.boundary_portals)
    for (std::uint32_t key = p * k_; key < p * k_ + k_; ++key) boundary_keys.push_back(key);
  std::vector<bool> is_target(key_of_local_.size(), false);
  for (std::size_t s = 0; s < boundary_keys.size(); ++s) {
    const std::uint32_t source = boundary_keys[s];
    const std::uint32_t source_portal = source / k_;
    std::size_t wanted = 0;
    for (std::size_t t = s + 1; t < boundary_keys.size(); ++t) {
      if (boundary_keys[t] / k_ == source_portal) continue;
      is_target[local_of_key_[boundary_keys[t]]] = true;
      ++wanted;
    }
    if (wanted == 0) continue;
    search_from(local_of_key_[source], wanted, is_target);
    for (std::size_t t = s + 1; t < boundary_keys.size(); ++t) {
      const std::uint32_t local = local_of_key_[boundary_keys[t]];
      if (!is_target[local]) continue;
      is_target[local] = false;
      if (distance_[local] < kUnreached) store_path(source, boundary_keys[t]);
    }
  }
  clear_local_graph();
  return true;
}

std::uint32_t RoadmapBuilder::local_vertex(std::uint32_t key) {
  if (local_of_key_[key] == kNone) {
    local_of_key_[key] = static_cast<std::uint32_t>(key_of_local_.size());
    key_of_local_.push_back(key);
  }
  return local_of_key_[key];
}

// The graph of one abstract node: vertices are the key points on its
// children's boundary portals, arcs both directions of the children's paths.
void RoadmapBuilder::build_local_graph(const AbstractNode& node) {
  // Boundary keys first, so every source and target has a vertex even when
  // no child path touches it.
  for (std::uint32_t p : node.boundary_portals)
    for (std::uint32_t key = p * k_; key < p * k_ + k_; ++key) local_vertex(key);
  for (std::uint32_t child : node.children) {
    for (std::uint32_t i = roadmap_.node_first_path[child]; i < roadmap_.node_first_path[child + 1]; ++i) {
      const RoadmapPath& path = roadmap_.paths[i];
      const std::uint32_t from = local_vertex(path.from), to = local_vertex(path.to);
      arcs_.push_back({from, to, path.length, {child, i, false}});
      arcs_.push_back({to, from, path.length, {child, i, true}});
    }
  }
  // Counting sort by tail vertex into compressed rows.
  first_arc_.assign(key_of_local_.size() + 1, 0);
  for (const Arc& arc : arcs_) ++first_arc_[arc.from + 1];
  for (std::size_t v = 0; v < key_of_local_.size(); ++v) first_arc_[v + 1] += first_arc_[v];
  sorted_arcs_.resize(arcs_.size());
  std::vector<std::uint32_t> fill(first_arc_.begin(), first_arc_.end() - 1);
  for (const Arc& arc : arcs_) sorted_arcs_[fill[arc.from]++] = arc;
  distance_.assign(key_of_local_.size(), kUnreached);
  arrival_.assign(key_of_local_.size(), kNone);
}

void RoadmapBuilder::clear_local_graph() {
  for (std::uint32_t key : key_of_local_) local_of_key_[key] = kNone;
  key_of_local_.clear();
  arcs_.clear();
  sorted_arcs_.clear();
}

// Dijkstra from one vertex, stopped once every wanted target is settled.
void RoadmapBuilder::search_from(std::uint32_t source, std::size_t targets_wanted, const std::vector<bool>& is_target) {
  std::fill(distance_.begin(), distance_.end(), kUnreached);
  std::fill(arrival_.begin(), arrival_.end(), kNone);
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[source] = 0;
  open.push({0.0, source});
  while (!open.empty() && targets_wanted > 0) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > distance_[v]) continue;  // stale entry
    if (is_target[v]) --targets_wanted;
    for (std::uint32_t a = first_arc_[v]; a < first_arc_[v + 1]; ++a) {
      const Arc& arc = sorted_arcs_[a];
      const double through = d + arc.length;
      if (through < distance_[arc.to]) {
        distance_[arc.to] = through;
        arrival_[arc.to] = a;
        open.push({through, arc.to});
      }
    }
  }
}

// The parts of the path source -> target, read back along the arrival arcs.
// The length is the Dijkstra distance, the sum of the parts in walking order.
void RoadmapBuilder::store_path(std::uint32_t source_key, std::uint32_t target_key) {
  reversed_parts_.clear();
  for (std::uint32_t v = local_of_key_[target_key]; arrival_[v] != kNone; v = sorted_arcs_[arrival_[v]].from)
    reversed_parts_.push_back(sorted_arcs_[arrival_[v]].ref);
  RoadmapPath path;
  path.from = source_key;
  path.to = target_key;
  path.length = distance_[local_of_key_[target_key]];
  path.first_part = static_cast<std::uint32_t>(roadmap_.parts.size());
  path.part_count = static_cast<std::uint32_t>(reversed_parts_.size());
  roadmap_.parts.insert(roadmap_.parts.end(), reversed_parts_.rbegin(), reversed_parts_.rend());
  roadmap_.paths.push_back(path);
}

}  // namespace

Roadmap build_roadmap(const CellMesh& mesh, const AbstractionTree& tree, const BakeParams& params) {
  return RoadmapBuilder(mesh, tree, params).build();
}

}  // namespace throng::navmesh
