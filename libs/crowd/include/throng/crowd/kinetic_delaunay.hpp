#pragma once
// Delaunay triangulation of moving agents, kept from step to step. Agents
// move a fraction of their spacing per step, so the previous triangulation
// is nearly Delaunay for the new positions: it is repaired by edge flips
// (exact predicates) and rebuilt from scratch (CGAL) only when a triangle
// would fold over, agents are added, or an agent leaves the frame; agents
// removed through remove_slot leave holes until the next rebuild.

#include "throng/crowd/neighbours.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace throng::crowd {

struct DelaunayStats {
  std::size_t rebuilds = 0;        // full CGAL rebuilds so far
  std::size_t repairs = 0;         // updates served by flips
  std::size_t flips = 0;           // edge flips so far
  std::size_t deferred_moves = 0;  // vertices moved one at a time because a triangle folded
};

class KineticDelaunay {
 public:
  KineticDelaunay();
  ~KineticDelaunay();
  KineticDelaunay(KineticDelaunay&&) noexcept;
  KineticDelaunay& operator=(KineticDelaunay&&) noexcept;

  // Brings the triangulation to the given positions (agent slot i at
  // (x[i], y[i])). Non-finite positions are left out of the graph.
  void update(std::span<const double> x, std::span<const double> y);
  // Forces a CGAL rebuild on the next update (used to benchmark against it).
  void invalidate();
  // Forgets the agent in `slot` and moves the last slot's agent into it, as
  // AgentState::remove_slot does, so that the next update takes positions
  // one shorter without a rebuild: the removed agent's vertex stays where it
  // was as a hole that neighbour lists look through, until enough holes make
  // the next update rebuild.
  void remove_slot(std::size_t slot);

  // Agents sharing a Delaunay edge with each agent (rings = 1), or within two
  // edges (rings = 2); sorted nearest first, at most query.max_neighbours,
  // within query.max_distance.
  void neighbours(std::size_t rings, const NeighbourQuery& query, NeighbourLists& out) const;

  // Number of finite Delaunay edges between agents (for tests and stats).
  std::size_t edge_count() const;
  // True when every finite edge is locally Delaunay and every triangle is
  // counter-clockwise, checked with exact predicates (for tests).
  bool is_delaunay() const;
  const DelaunayStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throng::crowd
