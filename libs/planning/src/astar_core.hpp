#pragma once
// What the flat and the hierarchical planner share (L&D 2004 §3.3): the A*
// search over key points, its reusable scratch, and the assembly of a found
// key-point sequence into the corridor a PathResult reports. Private to
// libs/planning.

#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/path.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace throng::planning::detail {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
inline constexpr double kUnreached = std::numeric_limits<double>::infinity();

// Per key point: the width of its portal, so that the closed-portal test
// (width < 2·radius: the agent does not fit through; docs/planning.md)
// reads one array in the hot loop.
inline std::vector<double> key_widths(const navmesh::NavMesh& navmesh) {
  const navmesh::Roadmap& roadmap = navmesh.roadmap;
  std::vector<double> widths(roadmap.key_points.size());
  for (std::size_t key = 0; key < widths.size(); ++key)
    widths[key] = navmesh.cells.portals[roadmap.key_points[key].portal].width;
  return widths;
}

// The nodes both planners' graphs share: key points [0, K), then the start
// (K) and the goal (K + 1), with their positions and the closed-portal test.
class KeyPointNodes {
 public:
  KeyPointNodes(const navmesh::NavMesh& navmesh, const std::vector<double>& key_width, const PathRequest& request)
      : navmesh_(navmesh),
        key_width_(key_width),
        request_(request),
        min_width_(2 * request.radius),
        start_(static_cast<std::uint32_t>(key_width.size())),
        goal_(start_ + 1) {}

  std::uint32_t start() const { return start_; }
  std::uint32_t goal() const { return goal_; }
  std::size_t node_count() const { return goal_ + 1; }

  Vec2 position(std::uint32_t node) const {
    if (node == start_) return request_.start;
    if (node == goal_) return request_.goal;
    return navmesh_.roadmap.key_points[node].position;
  }

 protected:
  bool open(std::uint32_t key) const { return key_width_[key] >= min_width_; }

  const navmesh::NavMesh& navmesh_;
  const std::vector<double>& key_width_;
  const PathRequest& request_;
  double min_width_;
  std::uint32_t start_, goal_;
};

// The node bookkeeping of one A* search over nodes [0, n). A stamp per node
// makes starting a query O(1); arrays only grow, so after the first queries
// a search allocates nothing.
class SearchScratch {
 public:
  void begin(std::size_t node_count) {
    if (stamp_.size() < node_count) {
      stamp_.resize(node_count, 0);
      g_.resize(node_count);
      parent_.resize(node_count);
      via_.resize(node_count);
      closed_.resize(node_count);
    }
    if (++current_ == 0) {  // the stamp wrapped: forget everything once
      std::fill(stamp_.begin(), stamp_.end(), 0);
      current_ = 1;
    }
    open_.clear();
  }

  double g(std::uint32_t node) const { return stamp_[node] == current_ ? g_[node] : kUnreached; }
  bool closed(std::uint32_t node) const { return stamp_[node] == current_ && closed_[node]; }
  std::uint32_t parent(std::uint32_t node) const { return parent_[node]; }
  std::uint32_t via(std::uint32_t node) const { return via_[node]; }

  // Records a better arrival at `node` and queues it with priority f.
  void improve(std::uint32_t node, double g, double f, std::uint32_t parent, std::uint32_t via) {
    stamp_[node] = current_;
    g_[node] = g;
    parent_[node] = parent;
    via_[node] = via;
    closed_[node] = 0;
    open_.push_back({f, g, node});
    std::push_heap(open_.begin(), open_.end(), later);
  }

  // The next node to expand, skipping entries an improvement made stale;
  // none when the open list is exhausted. The node is closed on return.
  std::uint32_t pop() {
    while (!open_.empty()) {
      std::pop_heap(open_.begin(), open_.end(), later);
      const Entry entry = open_.back();
      open_.pop_back();
      if (closed_[entry.node] || entry.g > g_[entry.node]) continue;
      closed_[entry.node] = 1;
      return entry.node;
    }
    return kNone;
  }

 private:
  struct Entry {
    double f, g;
    std::uint32_t node;
  };
  // Deterministic tie-breaking: lower f first, then the deeper entry (higher
  // g: it is nearer the goal), then the lower node index.
  static bool later(const Entry& x, const Entry& y) {
    if (x.f != y.f) return x.f > y.f;
    if (x.g != y.g) return x.g < y.g;
    return x.node > y.node;
  }

  std::vector<std::uint32_t> stamp_;
  std::vector<double> g_;
  std::vector<std::uint32_t> parent_, via_;
  std::vector<std::uint8_t> closed_;
  std::vector<Entry> open_;
  std::uint32_t current_ = 0;
};

// A* from `start` to `goal` with the Euclidean heuristic, which is consistent
// because every edge (a straight segment or a chain of them) is at least as
// long as the distance between its ends: a node is final once popped.
// graph.position(node) gives a node's point; graph.for_each_arc(node, emit)
// calls emit(to, length, via) for every usable edge leaving node.
template <class Graph>
bool run_astar(Graph& graph, SearchScratch& scratch, std::uint32_t start, std::uint32_t goal,
               std::size_t& expanded) {
  const Vec2 goal_point = graph.position(goal);
  scratch.improve(start, 0.0, (graph.position(start) - goal_point).norm(), kNone, kNone);
  for (std::uint32_t node = scratch.pop(); node != kNone; node = scratch.pop()) {
    ++expanded;
    if (node == goal) return true;
    const double g = scratch.g(node);
    graph.for_each_arc(node, [&](std::uint32_t to, double length, std::uint32_t via) {
      const double through = g + length;
      if (through < scratch.g(to) && !scratch.closed(to))
        scratch.improve(to, through, through + (graph.position(to) - goal_point).norm(), node, via);
    });
  }
  return false;
}

// One straight walk of a path inside one convex cell, ending at a key point
// (or at the goal when key is none).
struct LeafStep {
  std::uint32_t cell = 0;
  std::uint32_t key = kNone;
};

// Turns the leaf-level walk start -> steps... -> goal into a PathResult's
// corridor. A portal is listed where two consecutive steps lie in different
// cells; a key point where the walk touches a portal and stays in the same
// cell (a tie of equal lengths) is a waypoint but no crossing.
inline void assemble_path(const navmesh::NavMesh& navmesh, const PathRequest& request,
                          const std::vector<LeafStep>& steps, PathResult& result) {
  result.cells.assign(1, request.start_cell);
  result.portals.clear();
  result.waypoints.assign(1, request.start);
  std::uint32_t last_key = kNone;
  for (const LeafStep& step : steps) {
    if (step.cell != result.cells.back() && last_key != kNone) {
      result.portals.push_back(navmesh.roadmap.key_points[last_key].portal);
      result.cells.push_back(step.cell);
    }
    result.waypoints.push_back(step.key == kNone ? request.goal : navmesh.roadmap.key_points[step.key].position);
    last_key = step.key;
  }
  result.roadmap_length = 0;
  for (std::size_t i = 1; i < result.waypoints.size(); ++i)
    result.roadmap_length += (result.waypoints[i] - result.waypoints[i - 1]).norm();
  result.found = true;
}

// start_cell == goal_cell: the cell is convex, so the straight segment is the
// path (L&D 2004 §3.3 only plans between different cells).
inline PathResult direct_path(const PathRequest& request) {
  PathResult result;
  result.found = true;
  result.cells = {request.start_cell};
  result.waypoints = {request.start, request.goal};
  result.roadmap_length = (request.goal - request.start).norm();
  return result;
}

}  // namespace throng::planning::detail
