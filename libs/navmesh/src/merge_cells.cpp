// Stage 5 of the bake: convex cell optimisation (L&D 2004 §3.1).
//
// Every navigable triangle starts as a cell. Free segments between navigable
// triangles are visited by decreasing length; the two cells sharing one are
// merged iff (1) their union is convex and (2) the shared segment is at least
// as long as every free segment bounding the union (the paper says "greater";
// equal lengths merge here, so that uniform corridors stay whole).
//
// Cells are a union-find over faces plus one boundary loop per cell, kept as
// a doubly linked list of the faces' half-edges. Two adjacent convex cells
// share exactly one straight stretch of boundary (a chain of collinear
// edges), so a merge splices the two loops at the chain's two ends, and the
// union is convex iff the two junction vertices are: every other vertex keeps
// the angle it had in its own convex cell. That makes a merge attempt cost the
// length of the chain, not of the polygon.

#include "throng/navmesh/cells.hpp"

#include "throng/core/geometry.hpp"
#include "throng/core/predicates.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace throng::navmesh {

namespace {

constexpr std::int32_t kNone = -1;

// Half-edge h = 3·face + i is edge i of the face, which runs from its vertex
// (i+1)%3 to its vertex (i+2)%3: the three edges of a counter-clockwise face in
// order i = 0, 1, 2 form its counter-clockwise loop.
std::uint32_t face_of(std::int32_t h) { return static_cast<std::uint32_t>(h) / 3; }
std::uint32_t corner_of(std::int32_t h) { return static_cast<std::uint32_t>(h) % 3; }
std::int32_t half_edge(std::uint32_t face, std::uint32_t i) { return static_cast<std::int32_t>(3 * face + i); }

std::uint32_t origin(const Triangulation& t, std::int32_t h) { return t.triangles[face_of(h)][(corner_of(h) + 1) % 3]; }
std::uint32_t target(const Triangulation& t, std::int32_t h) { return t.triangles[face_of(h)][(corner_of(h) + 2) % 3]; }

void check_input(const Triangulation& t) {
  const std::size_t n = t.size();
  if (t.neighbours.size() != n || t.constrained.size() != n || t.navigable.size() != n)
    throw std::invalid_argument("merge_cells: triangulation arrays differ in length (" + std::to_string(n) +
                                " triangles)");
  if (3 * n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("merge_cells: too many triangles");
  for (const auto& tri : t.triangles)
    for (const std::uint32_t v : tri)
      if (v >= t.vertices.size()) throw std::invalid_argument("merge_cells: triangle refers to a missing vertex");
}

// The half-edge across free edge i of navigable face f, or none when the edge
// is a wall: constrained on either side, on the hull, or towards a
// non-navigable face (which a correct flood never produces, but a wall is the
// safe reading).
std::int32_t twin_of(const Triangulation& t, std::uint32_t f, std::uint32_t i) {
  if (t.constrained[f][i]) return kNone;
  const std::int32_t n = t.neighbours[f][i];
  if (n < 0 || static_cast<std::size_t>(n) >= t.size()) return kNone;
  const auto g = static_cast<std::uint32_t>(n);
  if (!t.navigable[g]) return kNone;
  const std::int32_t h = half_edge(f, i);
  for (std::uint32_t j = 0; j < 3; ++j) {
    const std::int32_t k = half_edge(g, j);
    if (t.neighbours[g][j] == static_cast<std::int32_t>(f) && origin(t, k) == target(t, h) &&
        target(t, k) == origin(t, h))
      return t.constrained[g][j] ? kNone : k;
  }
  return kNone;  // inconsistent adjacency: do not cross it
}

// Lexicographic order of points, exact.
bool less_xy(const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); }

// The loop p -> v -> n turns left or goes straight on at v (a convex or flat
// vertex). A straight line that doubles back (a slit) is not convex.
bool convex_corner(const Vec2& p, const Vec2& v, const Vec2& n) {
  switch (orientation(p, v, n)) {
    case Orientation::counter_clockwise:
      return true;
    case Orientation::clockwise:
      return false;
    default:
      return (less_xy(p, v) && less_xy(v, n)) || (less_xy(n, v) && less_xy(v, p));
  }
}

// A free segment between two navigable faces, visited once.
struct FreeSegment {
  double length = 0;
  std::uint32_t low = 0, high = 0;  // its vertex indices, sorted: the tie-break
  std::int32_t edge = kNone;
};

// Decreasing length; equal lengths by vertex pair, so the order depends on the
// input only (L&D 2004 §3.1: "sorts all free segments on their decreasing length").
bool visited_before(const FreeSegment& a, const FreeSegment& b) {
  if (a.length != b.length) return a.length > b.length;
  if (a.low != b.low) return a.low < b.low;
  return a.high < b.high;
}

// Pairing heaps of half-edges by decreasing length, one per cell: the free
// edges on the cell's boundary, so condition (2) can ask for the longest in
// O(log n) amortised. Edges removed by a merge are dropped lazily when they
// reach the top; melding two cells' heaps is O(1). (Rescanning a loop each
// time its longest edge vanishes would be quadratic on a large convex cell
// fanned from one vertex, where every merge removes the cell's longest edge.)
class FreeEdgeHeaps {
 public:
  FreeEdgeHeaps(const std::vector<double>& length, std::size_t half_edges)
      : length_(length), child_(half_edges, kNone), sibling_(half_edges, kNone) {}

  std::int32_t meld(std::int32_t a, std::int32_t b) {
    if (a == kNone) return b;
    if (b == kNone) return a;
    if (length_[b] > length_[a]) std::swap(a, b);
    sibling_[b] = child_[a];
    child_[a] = b;
    return a;
  }

  // The heap without its top; the top becomes a lone node that may be melded again.
  std::int32_t pop(std::int32_t top) {
    std::int32_t first = child_[top];
    child_[top] = kNone;
    pairs_.clear();
    while (first != kNone) {  // two-pass pairing: left to right in pairs...
      const std::int32_t a = first, b = sibling_[a];
      first = b == kNone ? kNone : sibling_[b];
      sibling_[a] = kNone;
      if (b != kNone) sibling_[b] = kNone;
      pairs_.push_back(meld(a, b));
    }
    std::int32_t heap = kNone;  // ...then right to left into one
    for (auto it = pairs_.rbegin(); it != pairs_.rend(); ++it) heap = meld(*it, heap);
    return heap;
  }

 private:
  const std::vector<double>& length_;
  std::vector<std::int32_t> child_, sibling_;
  std::vector<std::int32_t> pairs_;  // scratch of pop
};

// What a root face of the union-find knows about its cell.
struct CellState {
  std::int32_t head = kNone;    // any half-edge of the boundary loop
  std::uint32_t loop_size = 0;  // edges in the loop
  std::uint32_t faces = 0;      // triangles in the cell: union by size
  std::int32_t heap = kNone;    // its boundary's free edges (and lazily, removed ones)
};

// The shared stretch of two cells: half-edges first..last in the first cell's
// loop (their twins run last..first in the second's).
struct SharedChain {
  std::int32_t first = kNone, last = kNone;
  std::uint32_t size = 0;
};

class CellMerger {
 public:
  explicit CellMerger(const Triangulation& t)
      : t_(t),
        parent_(t.size()),
        cells_(t.size()),
        twin_(3 * t.size(), kNone),
        next_(3 * t.size(), kNone),
        prev_(3 * t.size(), kNone),
        length_(3 * t.size(), 0.0),
        removed_(3 * t.size(), 0),
        stamp_(3 * t.size(), 0),
        heaps_(length_, 3 * t.size()) {
    for (std::uint32_t f = 0; f < t.size(); ++f) start_triangle_cell(f);
  }

  // L&D 2004 §3.1: visit the free segments by decreasing length, merge where allowed.
  void merge_all() {
    std::vector<FreeSegment> segments = free_segments();
    std::sort(segments.begin(), segments.end(), visited_before);
    for (const FreeSegment& s : segments) try_merge(s.edge);
  }

  std::uint32_t find(std::uint32_t f) {
    std::uint32_t root = f;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[f] != root) f = std::exchange(parent_[f], root);
    return root;
  }

  const CellState& cell(std::uint32_t root) const { return cells_[root]; }
  std::int32_t next(std::int32_t h) const { return next_[h]; }
  std::int32_t twin(std::int32_t h) const { return twin_[h]; }

 private:
  void start_triangle_cell(std::uint32_t f) {
    parent_[f] = f;
    if (!t_.navigable[f]) return;
    CellState& c = cells_[f];
    c.head = half_edge(f, 0);
    c.loop_size = 3;
    c.faces = 1;
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::int32_t h = half_edge(f, i);
      next_[h] = half_edge(f, (i + 1) % 3);
      prev_[h] = half_edge(f, (i + 2) % 3);
      length_[h] = (t_.vertices[target(t_, h)] - t_.vertices[origin(t_, h)]).norm();
      twin_[h] = twin_of(t_, f, i);
      if (twin_[h] != kNone) c.heap = heaps_.meld(c.heap, h);
    }
  }

  std::vector<FreeSegment> free_segments() const {
    std::vector<FreeSegment> segments;
    for (std::int32_t h = 0; h < static_cast<std::int32_t>(twin_.size()); ++h) {
      if (twin_[h] == kNone || twin_[h] < h) continue;  // walls; each pair once
      const std::uint32_t a = origin(t_, h), b = target(t_, h);
      segments.push_back({length_[h], std::min(a, b), std::max(a, b), h});
    }
    return segments;
  }

  // Extends the shared edge h of cell A (twin in cell B) to the whole shared
  // stretch: consecutive edges of A whose twins are consecutive in B. Two
  // adjacent convex cells share one straight stretch, so this finds all of it.
  SharedChain shared_chain(std::int32_t h, std::uint32_t limit) const {
    SharedChain chain{h, h, 1};
    while (chain.size < limit && twin_[next_[chain.last]] != kNone &&
           twin_[next_[chain.last]] == prev_[twin_[chain.last]]) {
      chain.last = next_[chain.last];
      ++chain.size;
    }
    while (chain.size < limit && twin_[prev_[chain.first]] != kNone &&
           twin_[prev_[chain.first]] == next_[twin_[chain.first]]) {
      chain.first = prev_[chain.first];
      ++chain.size;
    }
    return chain;
  }

  const Vec2& from(std::int32_t h) const { return t_.vertices[origin(t_, h)]; }
  const Vec2& to(std::int32_t h) const { return t_.vertices[target(t_, h)]; }

  // Condition (1): the union is convex iff both junction vertices are; every
  // other vertex keeps its angle in its own convex cell.
  bool union_convex(const SharedChain& chain) const {
    const std::int32_t a_prev = prev_[chain.first], b_next = next_[twin_[chain.first]];
    const std::int32_t b_prev = prev_[twin_[chain.last]], a_next = next_[chain.last];
    return convex_corner(from(a_prev), from(chain.first), to(b_next)) &&
           convex_corner(from(b_prev), to(chain.last), to(a_next));
  }

  void stamp_chain(const SharedChain& chain) {
    ++attempt_;
    std::int32_t h = chain.first;
    for (std::uint32_t k = 0; k < chain.size; ++k, h = next_[h]) stamp_[h] = stamp_[twin_[h]] = attempt_;
  }

  // The cell's longest free boundary edge, outside the stamped chain: removed
  // edges leave the heap for good, chain edges go to `set_aside` so that a
  // rejected merge can put them back.
  double longest_outside_chain(CellState& c, std::vector<std::int32_t>& set_aside) {
    while (c.heap != kNone) {
      const std::int32_t top = c.heap;
      if (!removed_[top] && stamp_[top] != attempt_) return length_[top];
      c.heap = heaps_.pop(top);
      if (!removed_[top]) set_aside.push_back(top);
    }
    return 0;
  }

  void put_back(CellState& c, const std::vector<std::int32_t>& set_aside) {
    for (const std::int32_t h : set_aside) c.heap = heaps_.meld(c.heap, h);
  }

  // Condition (2), cheap half: the cell's longest free edge is longer than
  // the shared one and cannot be in the chain (it faces a third cell).
  bool keeps_longer_edge(CellState& c, std::uint32_t other, double shared) {
    while (c.heap != kNone && removed_[c.heap]) c.heap = heaps_.pop(c.heap);
    return c.heap != kNone && length_[c.heap] > shared && find(face_of(twin_[c.heap])) != other;
  }

  void try_merge(std::int32_t h) {
    const std::uint32_t ra = find(face_of(h)), rb = find(face_of(twin_[h]));
    if (ra == rb) return;  // removed with an earlier collinear chain
    CellState &a = cells_[ra], &b = cells_[rb];
    const double shared = length_[h];
    if (keeps_longer_edge(a, rb, shared) || keeps_longer_edge(b, ra, shared)) return;
    // Both loops must keep two edges each, or the union is degenerate.
    const std::uint32_t limit = std::min(a.loop_size, b.loop_size) - 2;
    const SharedChain chain = shared_chain(h, limit + 1);
    if (chain.size > limit) return;
    if (!union_convex(chain)) return;  // condition (1)
    stamp_chain(chain);
    aside_a_.clear();
    aside_b_.clear();
    // Condition (2), exactly: at least as long as every remaining free edge.
    // Ties merge: a corridor of uniform width has no bottleneck inside it, so
    // its equal cross edges must not cut it into pieces.
    if (longest_outside_chain(a, aside_a_) > shared || longest_outside_chain(b, aside_b_) > shared) {
      put_back(a, aside_a_);
      put_back(b, aside_b_);
      return;
    }
    splice(chain, ra, rb);
  }

  // Joins the loops at the chain's two ends and makes one cell of both.
  void splice(const SharedChain& chain, std::uint32_t ra, std::uint32_t rb) {
    const std::int32_t a_prev = prev_[chain.first], b_next = next_[twin_[chain.first]];
    const std::int32_t b_prev = prev_[twin_[chain.last]], a_next = next_[chain.last];
    std::int32_t h = chain.first;
    for (std::uint32_t k = 0; k < chain.size; ++k, h = next_[h]) removed_[h] = removed_[twin_[h]] = 1;
    next_[a_prev] = b_next;
    prev_[b_next] = a_prev;
    next_[b_prev] = a_next;
    prev_[a_next] = b_prev;
    CellState merged;
    merged.head = a_prev;
    merged.loop_size = cells_[ra].loop_size + cells_[rb].loop_size - 2 * chain.size;
    merged.faces = cells_[ra].faces + cells_[rb].faces;
    merged.heap = heaps_.meld(cells_[ra].heap, cells_[rb].heap);
    const bool a_root = cells_[ra].faces >= cells_[rb].faces;
    const std::uint32_t root = a_root ? ra : rb, child = a_root ? rb : ra;
    parent_[child] = root;
    cells_[root] = merged;
    cells_[child] = CellState{};
  }

  const Triangulation& t_;
  std::vector<std::uint32_t> parent_;  // union-find over faces
  std::vector<CellState> cells_;       // valid at roots
  std::vector<std::int32_t> twin_, next_, prev_;
  std::vector<double> length_;
  std::vector<std::uint8_t> removed_;  // inside a cell since a merge
  std::vector<std::uint32_t> stamp_;   // == attempt_: in the chain being tried
  std::uint32_t attempt_ = 0;
  FreeEdgeHeaps heaps_;
  std::vector<std::int32_t> aside_a_, aside_b_;
};

// The loop of a cell as half-edges, starting at the one whose origin has the
// smallest vertex index, so the output does not depend on merge history.
std::vector<std::int32_t> cell_loop(const Triangulation& t, CellMerger& merger, std::uint32_t root) {
  const CellState& c = merger.cell(root);
  std::vector<std::int32_t> loop;
  loop.reserve(c.loop_size);
  std::int32_t h = c.head;
  for (std::uint32_t k = 0; k < c.loop_size; ++k, h = merger.next(h)) loop.push_back(h);
  const auto start = std::min_element(loop.begin(), loop.end(),
                                      [&](std::int32_t x, std::int32_t y) { return origin(t, x) < origin(t, y); });
  std::rotate(loop.begin(), start, loop.end());
  return loop;
}

double loop_area(const std::vector<Vec2>& vertices, const std::vector<std::uint32_t>& loop) {
  double twice = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    twice += cross(vertices[loop[i]], vertices[loop[(i + 1) % loop.size()]]);
  return twice / 2;
}

// Builds the output from the merged loops: vertices renumbered in order of
// first use, portals from the free edges left between cells.
class CellMeshBuilder {
 public:
  CellMeshBuilder(const Triangulation& t, CellMerger& merger, std::uint32_t level)
      : t_(t), merger_(merger), level_(level) {}

  CellMesh build() {
    number_cells();
    vertex_index_.assign(t_.vertices.size(), kNone);
    portal_of_edge_.assign(3 * t_.size(), kNone);
    for (std::uint32_t c = 0; c < roots_.size(); ++c) add_cell(c);
    return std::move(mesh_);
  }

 private:
  // Cells in order of their lowest face.
  void number_cells() {
    cell_of_root_.assign(t_.size(), kNone);
    for (std::uint32_t f = 0; f < t_.size(); ++f) {
      if (!t_.navigable[f]) continue;
      const std::uint32_t r = merger_.find(f);
      if (cell_of_root_[r] != kNone) continue;
      cell_of_root_[r] = static_cast<std::int32_t>(roots_.size());
      roots_.push_back(r);
    }
  }

  std::uint32_t vertex(std::uint32_t v) {
    if (vertex_index_[v] == kNone) {
      vertex_index_[v] = static_cast<std::int32_t>(mesh_.vertices.size());
      mesh_.vertices.push_back(t_.vertices[v]);
    }
    return static_cast<std::uint32_t>(vertex_index_[v]);
  }

  // The cell across a boundary edge, or none for a wall.
  std::int32_t cell_across(std::int32_t h) {
    const std::int32_t w = merger_.twin(h);
    return w == kNone ? kNone : cell_of_root_[merger_.find(face_of(w))];
  }

  // Edge h continues edge g's portal: same neighbour, same straight line.
  bool continues(std::int32_t g, std::int32_t h) {
    const std::int32_t d = cell_across(g);
    return d != kNone && d == cell_across(h) &&
           orientation(t_.vertices[origin(t_, g)], t_.vertices[target(t_, g)], t_.vertices[target(t_, h)]) ==
               Orientation::collinear;
  }

  void add_cell(std::uint32_t c) {
    const std::vector<std::int32_t> loop = cell_loop(t_, merger_, roots_[c]);
    ConvexCell cell;
    cell.level = level_;
    for (const std::int32_t h : loop) cell.vertices.push_back(vertex(origin(t_, h)));
    cell.edge_portal.assign(loop.size(), CellMesh::kNoPortal);
    // Group the loop into runs; begin at a run's first edge so no run wraps.
    const std::size_t n = loop.size();
    std::size_t begin = 0;
    while (begin < n && continues(loop[(begin + n - 1) % n], loop[begin])) ++begin;
    if (begin == n) begin = 0;
    for (std::size_t k = 0; k < n;) {
      std::size_t run = 1;
      while (k + run < n && continues(loop[(begin + k + run - 1) % n], loop[(begin + k + run) % n])) ++run;
      assign_portal(c, loop, begin + k, run, cell);
      k += run;
    }
    cell.area = loop_area(mesh_.vertices, cell.vertices);
    mesh_.cells.push_back(std::move(cell));
  }

  // A run of `run` edges from loop index `first` (mod size) towards one
  // neighbour is one portal; the lower-numbered cell creates it, so its a -> b
  // is counter-clockwise in cells[0].
  void assign_portal(std::uint32_t c, const std::vector<std::int32_t>& loop, std::size_t first, std::size_t run,
                     ConvexCell& cell) {
    const std::size_t n = loop.size();
    const std::int32_t head = loop[first % n], tail = loop[(first + run - 1) % n];
    const std::int32_t d = cell_across(head);
    if (d == kNone) return;
    std::int32_t portal = portal_of_edge_[head];
    if (portal == kNone) {
      Portal p;
      p.a = vertex(origin(t_, head));
      p.b = vertex(target(t_, tail));
      p.cells = {c, static_cast<std::uint32_t>(d)};
      p.width = (mesh_.vertices[p.b] - mesh_.vertices[p.a]).norm();
      portal = static_cast<std::int32_t>(mesh_.portals.size());
      mesh_.portals.push_back(p);
    }
    for (std::size_t k = 0; k < run; ++k) {
      const std::int32_t h = loop[(first + k) % n];
      portal_of_edge_[h] = portal_of_edge_[merger_.twin(h)] = portal;
      cell.edge_portal[(first + k) % n] = portal;
    }
  }

  const Triangulation& t_;
  CellMerger& merger_;
  std::uint32_t level_;
  CellMesh mesh_;
  std::vector<std::uint32_t> roots_;
  std::vector<std::int32_t> cell_of_root_, vertex_index_, portal_of_edge_;
};

}  // namespace

CellMesh merge_cells(const Triangulation& triangulation, std::uint32_t level, double level_height,
                     BakeContext& context) {
  StageTimer timer(context, "cells");
  check_input(triangulation);
  CellMerger merger(triangulation);
  merger.merge_all();
  CellMesh mesh = CellMeshBuilder(triangulation, merger, level).build();
  mesh.level_heights.assign(static_cast<std::size_t>(level) + 1, 0.0);
  mesh.level_heights[level] = level_height;
  // Added, not set: the bake calls this once per level on one context.
  context.add_count("cells", static_cast<double>(mesh.cells.size()));
  context.add_count("portals", static_cast<double>(mesh.portals.size()));
  return mesh;
}

}  // namespace throng::navmesh
