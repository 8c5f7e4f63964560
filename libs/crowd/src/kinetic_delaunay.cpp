// Kinetic Delaunay triangulation: the previous step's triangles, repaired by
// Lawson flips after the agents move. Built by CGAL (delaunay_build.cpp) only
// when the repair cannot proceed; no CGAL header here.
#include "throng/crowd/kinetic_delaunay.hpp"

#include "delaunay_detail.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace throng::crowd {

namespace {

using detail::kFrameVertexCount;
using detail::kNoIndex;
using detail::Mesh;
using detail::Point;

// Shewchuk's first-stage error bounds ("Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997), epsilon = 2^-53.
// Past them the sign is certain; otherwise CGAL decides exactly.
constexpr double kEpsilon = 0x1p-53;
constexpr double kOrientBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
constexpr double kIncircleBound = (10.0 + 96.0 * kEpsilon) * kEpsilon;
// Those bounds are relative: this absolute slack covers products that
// underflow, given squared distances below kMaxLift (larger ones, which
// could overflow, go straight to the exact predicate).
constexpr double kUnderflowSlack = 1e-250;
constexpr double kMaxLift = 1e60;

// Frame half-size in agent extents, and at least kMinFrameHalf; an agent
// beyond half of it forces a rebuild. A hull edge of the agents is lost when
// all its empty circles reach a frame point, so the frame sits far out: with a
// box 64 times the extent, 12 of 300 random runs lost one; at 16384, none.
constexpr double kFrameScale = 8192.0;
constexpr double kMinFrameHalf = 1e3;
constexpr double kSafeFraction = 0.5;

// A deferred vertex gets this many partial moves, each at most this many
// halvings of the remaining step, before the triangulation is rebuilt.
constexpr int kMaxPartialMoves = 64;
constexpr int kMaxHalvings = 24;

// Removed agents leave holes until this many, or 1/kHoleFractionInverse of
// the vertices, then the next update rebuilds.
constexpr std::size_t kMinHolesBeforeRebuild = 64;
constexpr std::size_t kHoleFractionInverse = 32;

// Work is split in fixed blocks, so results never depend on the thread count.
constexpr std::size_t kBlock = 4096;

int orientation(const Point& a, const Point& b, const Point& c) {
  const double left = (a.x - c.x) * (b.y - c.y);
  const double right = (a.y - c.y) * (b.x - c.x);
  const double det = left - right;
  const double bound = kOrientBound * (std::abs(left) + std::abs(right)) + kUnderflowSlack;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return detail::exact_orientation(a, b, c);  // also NaN from an overflow
}

// +1 when d is strictly inside the circle through the counter-clockwise a, b, c.
int incircle(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double adx = a.x - d.x, ady = a.y - d.y;
  const double bdx = b.x - d.x, bdy = b.y - d.y;
  const double cdx = c.x - d.x, cdy = c.y - d.y;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  if (!(std::max({alift, blift, clift}) <= kMaxLift)) return detail::exact_incircle(a, b, c, d);
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                           (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                           (std::abs(adxbdy) + std::abs(bdxady)) * clift;
  const double bound = kIncircleBound * permanent + kUnderflowSlack;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return detail::exact_incircle(a, b, c, d);
}

std::uint32_t next(std::uint32_t corner) { return corner % 3 == 2 ? corner - 2 : corner + 1; }
std::uint32_t prev(std::uint32_t corner) { return corner % 3 == 0 ? corner + 2 : corner - 1; }
bool is_agent_vertex(std::uint32_t v) { return v >= kFrameVertexCount; }
bool is_finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

// Indices i < n for which selected(i) holds, in increasing order, tested in parallel.
template <class Selected>
std::vector<std::uint32_t> parallel_collect(std::size_t n, const Selected& selected) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<std::uint32_t>> found(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    for (std::size_t i = b * kBlock, end = std::min(n, i + kBlock); i < end; ++i)
      if (selected(i)) found[b].push_back(static_cast<std::uint32_t>(i));
  });
  std::vector<std::uint32_t> all;
  for (const auto& part : found) all.insert(all.end(), part.begin(), part.end());
  return all;
}

// Compressed rows: row i is items[begin[i] .. begin[i + 1]).
struct Rows {
  std::vector<std::uint32_t> begin{0};
  std::vector<std::uint32_t> items;
  std::span<const std::uint32_t> of(std::uint32_t i) const {
    return {items.data() + begin[i], items.data() + begin[i + 1]};
  }
};

// Fills `offsets` (n + 1 entries) and `items` in parallel with the rows
// row(i, out) appends to out, where row = make_row() once per block. Rows are
// gathered per fixed block and concatenated in order, so the result never
// depends on the threads.
template <class MakeRow>
void parallel_rows(std::size_t n, std::vector<std::vector<std::uint32_t>>& blocks, std::vector<std::uint32_t>& offsets,
                   std::vector<std::uint32_t>& items, const MakeRow& make_row) {
  offsets.assign(n + 1, 0);
  blocks.resize((n + kBlock - 1) / kBlock);
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t b) {
    const auto row = make_row();
    std::vector<std::uint32_t>& out = blocks[b];
    out.clear();
    for (std::size_t i = b * kBlock, end = std::min(n, i + kBlock); i < end; ++i) {
      const std::size_t before = out.size();
      row(i, out);
      offsets[i + 1] = static_cast<std::uint32_t>(out.size() - before);
    }
  });
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  items.resize(offsets[n]);
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t b) {
    std::copy(blocks[b].begin(), blocks[b].end(), items.begin() + offsets[b * kBlock]);
  });
}

// A neighbour candidate; a squared distance is never negative, so its bits
// order like the value.
struct Candidate {
  std::uint64_t squared_distance_bits;
  std::uint32_t slot;
  friend bool operator<(const Candidate& a, const Candidate& b) {
    return a.squared_distance_bits < b.squared_distance_bits ||
           (a.squared_distance_bits == b.squared_distance_bits && a.slot < b.slot);
  }
};

// Sorts the candidates and keeps the first `limit`.
void keep_nearest(std::vector<Candidate>& candidates, std::size_t limit) {
  if (candidates.size() > limit) {
    std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(limit), candidates.end());
    candidates.resize(limit);
  }
  std::sort(candidates.begin(), candidates.end());
}

// One thread's scratch for neighbour lists. visited[w] == stamp marks the
// vertices already reached from the current agent.
struct RingScratch {
  std::vector<std::uint32_t> visited;
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> frontier, reached;
  std::vector<Candidate> candidates;

  void prepare(std::size_t vertex_count) {
    if (visited.size() < vertex_count) visited.resize(vertex_count, 0);
  }
  std::uint32_t next_stamp() {
    if (++stamp == 0) {  // wrapped: forget every mark
      std::fill(visited.begin(), visited.end(), 0);
      stamp = 1;
    }
    return stamp;
  }
};

// Buffers of neighbours(), kept between calls: allocating megabytes afresh
// on every call costs more in page faults than the query itself.
struct QueryBuffers {
  Rows adjacency;  // agent neighbours of each vertex
  Rows near;       // the neighbour list shared by the agents at each vertex
  std::vector<std::vector<std::uint32_t>> blocks;
  tbb::enumerable_thread_specific<RingScratch> scratch;
};

// The arrays neighbours() reads, as raw pointers held by value: the hot loops
// then keep them in registers (stores into the output vectors could alias
// the vectors' own pointers, forcing reloads).
struct MeshView {
  const Point* points;
  const std::uint32_t* corner_vertex;
  const std::uint32_t* opposite;
  const std::uint32_t* vertex_corner;
  const std::uint32_t* slot_vertex;
  const std::uint32_t* slot_begin;  // slots of vertex v: slots[slot_begin[v] .. slot_begin[v + 1])
  const std::uint32_t* slots;       // kNoIndex: an agent removed since the last rebuild
  const std::uint32_t* live;        // per vertex: how many of its slots are not removed

  bool is_hole(std::uint32_t v) const { return live[v] == 0; }

  // Visits the agent vertices around agent vertex v (its star is closed).
  template <class Visit>
  void for_each_agent_neighbour(std::uint32_t v, const Visit& visit) const {
    const std::uint32_t first = vertex_corner[v];
    std::uint32_t corner = first;
    do {
      const std::uint32_t ahead = next(corner);
      const std::uint32_t w = corner_vertex[ahead];
      if (is_agent_vertex(w)) visit(w);
      corner = next(opposite[ahead]);
    } while (corner != first);
  }

  // Adds the agents at vertex w when within max_squared of `here`.
  void offer(std::uint32_t w, const Point& here, double max_squared, std::vector<Candidate>& candidates) const {
    const double dx = points[w].x - here.x, dy = points[w].y - here.y;
    const double squared = dx * dx + dy * dy;
    if (squared > max_squared) return;
    const auto bits = std::bit_cast<std::uint64_t>(squared);
    for (std::uint32_t i = slot_begin[w]; i < slot_begin[w + 1]; ++i)
      if (slots[i] != kNoIndex) candidates.push_back({bits, slots[i]});
  }

  // Visits the live agent vertices around live vertex v, looking through
  // holes: removing a vertex only adds edges between the vertices of its
  // star, so these are a superset of v's neighbours once the holes are gone.
  template <class Visit>
  void for_each_neighbour_through_holes(std::uint32_t v, RingScratch& scratch, const Visit& visit) const {
    std::uint32_t* const visited = scratch.visited.data();
    const std::uint32_t stamp = scratch.next_stamp();
    visited[v] = stamp;
    scratch.frontier.assign(1, v);
    while (!scratch.frontier.empty()) {
      const std::uint32_t u = scratch.frontier.back();
      scratch.frontier.pop_back();
      for_each_agent_neighbour(u, [&](std::uint32_t w) {
        if (visited[w] == stamp) return;
        visited[w] = stamp;
        if (is_hole(w))
          scratch.frontier.push_back(w);
        else
          visit(w);
      });
    }
  }
};

// Appends the agents within `rings` edges of agent vertex v (not those at v;
// never through a frame vertex), nearest first.
template <class ForEachNeighbour>
void append_vertex_neighbours(const MeshView mesh, std::uint32_t v, std::size_t rings, const NeighbourQuery& query,
                              const ForEachNeighbour& for_each_neighbour, RingScratch& scratch,
                              std::vector<std::uint32_t>& out) {
  const Point here = mesh.points[v];
  const double max_squared = query.max_distance * query.max_distance;
  std::vector<Candidate>& candidates = scratch.candidates;
  candidates.clear();
  if (rings == 1) {  // a star's vertices are distinct: no marks needed
    for_each_neighbour(v, [&](std::uint32_t w) { mesh.offer(w, here, max_squared, candidates); });
  } else if (rings > 1) {
    std::uint32_t* const visited = scratch.visited.data();
    const std::uint32_t stamp = scratch.next_stamp();
    visited[v] = stamp;
    scratch.frontier.assign(1, v);
    for (std::size_t ring = 0; ring < rings && !scratch.frontier.empty(); ++ring) {
      scratch.reached.clear();
      for (const std::uint32_t u : scratch.frontier) {
        for_each_neighbour(u, [&](std::uint32_t w) {
          if (visited[w] == stamp) return;
          visited[w] = stamp;
          scratch.reached.push_back(w);
          mesh.offer(w, here, max_squared, candidates);
        });
      }
      std::swap(scratch.frontier, scratch.reached);
    }
  }
  keep_nearest(candidates, query.max_neighbours);
  for (const Candidate& c : candidates) out.push_back(c.slot);
}

// Appends the list of `slot`: the other agents at its point (distance 0, by
// slot), then its vertex's list, up to max_neighbours in all.
void append_slot_neighbours(const MeshView mesh, std::uint32_t slot, const NeighbourQuery& query, const Rows& near,
                            std::vector<std::uint32_t>& out) {
  const std::uint32_t v = mesh.slot_vertex[slot];
  if (v == kNoIndex) return;
  std::size_t room = query.max_neighbours;
  for (std::uint32_t i = mesh.slot_begin[v]; i < mesh.slot_begin[v + 1] && room > 0; ++i) {
    if (mesh.slots[i] == slot || mesh.slots[i] == kNoIndex) continue;
    out.push_back(mesh.slots[i]);
    --room;
  }
  const auto list = near.of(v);
  out.insert(out.end(), list.begin(), list.begin() + static_cast<std::ptrdiff_t>(std::min(room, list.size())));
}

}  // namespace

struct KineticDelaunay::Impl {
  Mesh mesh;                                     // mesh.points are the current vertex positions
  std::vector<std::uint32_t> vertex_corner;      // one corner of each vertex
  std::vector<std::uint32_t> slot_vertex;        // kNoIndex for agents left out
  std::vector<std::uint32_t> vertex_slot_begin;  // slots of vertex v: vertex_slots[begin[v] .. begin[v + 1])
  std::vector<std::uint32_t> vertex_slots;       // the first live one is the vertex's owner
  std::vector<std::uint32_t> vertex_live;        // per vertex: slots not removed since the rebuild
  std::vector<std::uint32_t> excluded_slots;     // non-finite at the last rebuild
  std::size_t holes = 0;                         // vertices whose agents were all removed
  Point frame_centre;
  double safe_half = 0;
  bool built = false;
  DelaunayStats stats;

  // Scratch of the repair.
  std::vector<Point> previous;
  std::vector<std::uint32_t> flip_queue;
  std::vector<std::uint32_t> star;
  // Shared by calls of neighbours(); a call that finds them busy uses its own.
  mutable std::mutex query_mutex;
  mutable QueryBuffers query_buffers;

  std::size_t agent_count() const { return slot_vertex.size(); }
  std::size_t vertex_count() const { return mesh.points.size(); }
  std::size_t triangle_count() const { return mesh.corner_vertex.size() / 3; }
  const Point& point_at(std::uint32_t corner) const { return mesh.points[mesh.corner_vertex[corner]]; }
  // The first live slot at v (v must not be a hole).
  std::uint32_t owner(std::uint32_t v) const {
    std::uint32_t i = vertex_slot_begin[v];
    while (vertex_slots[i] == kNoIndex) ++i;
    return vertex_slots[i];
  }
  bool is_hole(std::uint32_t v) const { return vertex_live[v] == 0; }

  bool is_ccw(std::size_t triangle) const {
    const auto c = static_cast<std::uint32_t>(3 * triangle);
    return orientation(point_at(c), point_at(c + 1), point_at(c + 2)) > 0;
  }
  // The edge facing `corner` is not locally Delaunay: the far vertex is
  // strictly inside the circumcircle (cocircular points do not flip).
  bool is_illegal(std::uint32_t corner) const {
    const std::uint32_t far = mesh.opposite[corner];
    return far != kNoIndex &&
           incircle(point_at(corner), point_at(next(corner)), point_at(prev(corner)), point_at(far)) > 0;
  }

  // Visits the corners of v's triangles counter-clockwise. An agent's star is
  // closed: agents are strictly inside the frame.
  template <class Visit>
  void for_each_star_corner(std::uint32_t v, const Visit& visit) const {
    const std::uint32_t first = vertex_corner[v];
    std::uint32_t corner = first;
    do {
      visit(corner);
      const std::uint32_t across = mesh.opposite[next(corner)];
      if (across == kNoIndex) return;  // a frame vertex on the hull
      corner = next(across);
    } while (corner != first);
  }

  void rebuild(std::span<const double> x, std::span<const double> y);
  void place_frame(std::span<const double> x, std::span<const double> y, std::array<Point, 4>& frame);
  void index_slots();
  void index_vertex_corners();
  bool repair(std::span<const double> x, std::span<const double> y);
  bool move_all(std::span<const double> x, std::span<const double> y);
  std::vector<std::uint32_t> put_back_folded();
  void flip_queued();
  void flip(std::uint32_t corner);
  void link(std::uint32_t a, std::uint32_t b);
  void queue_star_edges(std::uint32_t v);
  bool move_vertex_to(std::uint32_t v, const Point& target);
  Point reachable_point(std::uint32_t v, const Point& target);

  MeshView view() const {
    return {.points = mesh.points.data(),
            .corner_vertex = mesh.corner_vertex.data(),
            .opposite = mesh.opposite.data(),
            .vertex_corner = vertex_corner.data(),
            .slot_vertex = slot_vertex.data(),
            .slot_begin = vertex_slot_begin.data(),
            .slots = vertex_slots.data(),
            .live = vertex_live.data()};
  }
  bool corner_is_consistent(std::uint32_t corner) const;
};

// --- Build ---------------------------------------------------------------

void KineticDelaunay::Impl::place_frame(std::span<const double> x, std::span<const double> y,
                                        std::array<Point, 4>& frame) {
  Point lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (std::size_t s = 0; s < x.size(); ++s) {
    if (!is_finite(x[s], y[s])) continue;
    lo = {std::min(lo.x, x[s]), std::min(lo.y, y[s])};
    hi = {std::max(hi.x, x[s]), std::max(hi.y, y[s])};
  }
  if (lo.x > hi.x) lo = hi = Point{};
  frame_centre = {lo.x + (hi.x - lo.x) / 2, lo.y + (hi.y - lo.y) / 2};
  const double half = std::max(kFrameScale * std::max(hi.x - lo.x, hi.y - lo.y), kMinFrameHalf);
  safe_half = kSafeFraction * half;
  const Point& c = frame_centre;
  frame = {Point{c.x - half, c.y - half}, Point{c.x + half, c.y - half}, Point{c.x + half, c.y + half},
           Point{c.x - half, c.y + half}};
}

void KineticDelaunay::Impl::index_slots() {
  vertex_slot_begin.assign(vertex_count() + 1, 0);
  excluded_slots.clear();
  for (std::size_t s = 0; s < agent_count(); ++s) {
    if (slot_vertex[s] == kNoIndex)
      excluded_slots.push_back(static_cast<std::uint32_t>(s));
    else
      ++vertex_slot_begin[slot_vertex[s] + 1];
  }
  for (std::size_t v = 0; v < vertex_count(); ++v) vertex_slot_begin[v + 1] += vertex_slot_begin[v];
  vertex_slots.resize(vertex_slot_begin.back());
  std::vector<std::uint32_t> fill(vertex_slot_begin.begin(), vertex_slot_begin.end() - 1);
  for (std::size_t s = 0; s < agent_count(); ++s)
    if (slot_vertex[s] != kNoIndex) vertex_slots[fill[slot_vertex[s]]++] = static_cast<std::uint32_t>(s);
  vertex_live.resize(vertex_count());
  for (std::size_t v = 0; v < vertex_count(); ++v) vertex_live[v] = vertex_slot_begin[v + 1] - vertex_slot_begin[v];
  // Frame vertices have no agent but are no holes.
  for (std::uint32_t v = 0; v < kFrameVertexCount && v < vertex_count(); ++v) vertex_live[v] = 1;
  holes = 0;
}

void KineticDelaunay::Impl::index_vertex_corners() {
  vertex_corner.assign(vertex_count(), kNoIndex);
  for (std::size_t c = 0; c < mesh.corner_vertex.size(); ++c)
    vertex_corner[mesh.corner_vertex[c]] = static_cast<std::uint32_t>(c);
}

void KineticDelaunay::Impl::rebuild(std::span<const double> x, std::span<const double> y) {
  std::array<Point, 4> frame;
  place_frame(x, y, frame);
  detail::build_delaunay(frame, x, y, mesh, slot_vertex);
  index_slots();
  index_vertex_corners();
  built = true;
  ++stats.rebuilds;
}

// --- Repair --------------------------------------------------------------

// Moves every vertex to its owner's new position. False when the repair
// cannot serve this update: the agents left out changed, an agent left the
// frame, or agents that shared a point no longer do.
bool KineticDelaunay::Impl::move_all(std::span<const double> x, std::span<const double> y) {
  for (const std::uint32_t s : excluded_slots)
    if (is_finite(x[s], y[s])) return false;
  previous = mesh.points;
  for (std::uint32_t v = kFrameVertexCount; v < vertex_count(); ++v) {
    if (is_hole(v)) continue;  // stays where its agent left
    const std::uint32_t o = owner(v);
    const Point p{x[o], y[o]};
    if (!(std::abs(p.x - frame_centre.x) < safe_half && std::abs(p.y - frame_centre.y) < safe_half)) return false;
    for (std::uint32_t i = vertex_slot_begin[v]; i < vertex_slot_begin[v + 1]; ++i)
      if (vertex_slots[i] != kNoIndex && !(Point{x[vertex_slots[i]], y[vertex_slots[i]]} == p)) return false;
    mesh.points[v] = p;
  }
  return true;
}

// Puts the vertices of folded (not strictly counter-clockwise) triangles back
// where they were until none folds; it ends at worst with the previous,
// valid positions. Returns the vertices put back, in increasing order.
std::vector<std::uint32_t> KineticDelaunay::Impl::put_back_folded() {
  std::vector<std::uint32_t> folded = parallel_collect(triangle_count(), [&](std::size_t t) { return !is_ccw(t); });
  std::vector<std::uint32_t> deferred;
  while (!folded.empty()) {
    const std::uint32_t t = folded.back();
    folded.pop_back();
    if (is_ccw(t)) continue;
    for (std::uint32_t c = 3 * t; c < 3 * t + 3; ++c) {
      const std::uint32_t v = mesh.corner_vertex[c];
      if (mesh.points[v] == previous[v]) continue;
      mesh.points[v] = previous[v];
      deferred.push_back(v);
      for_each_star_corner(v, [&](std::uint32_t corner) {
        if (!is_ccw(corner / 3)) folded.push_back(corner / 3);
      });
    }
  }
  std::sort(deferred.begin(), deferred.end());
  return deferred;
}

void KineticDelaunay::Impl::link(std::uint32_t a, std::uint32_t b) {
  mesh.opposite[a] = b;
  if (b != kNoIndex) mesh.opposite[b] = a;
}

// Flips the edge facing `corner`: triangles (a, b, e) and (f, e, b) become
// (a, b, f) and (f, e, a), reusing the same six corners.
void KineticDelaunay::Impl::flip(std::uint32_t corner) {
  auto& vertex = mesh.corner_vertex;
  const std::uint32_t c = corner, c1 = next(c), c2 = prev(c);
  const std::uint32_t d = mesh.opposite[c], d1 = next(d), d2 = prev(d);
  const std::uint32_t a = vertex[c], b = vertex[c1], e = vertex[c2], f = vertex[d];
  const std::uint32_t across_ab = mesh.opposite[c2], across_ea = mesh.opposite[c1];
  const std::uint32_t across_fe = mesh.opposite[d2], across_bf = mesh.opposite[d1];
  vertex[c2] = f;
  vertex[d2] = a;
  link(c, across_bf);
  link(c1, d1);
  link(c2, across_ab);
  link(d, across_ea);
  link(d2, across_fe);
  vertex_corner[a] = c;
  vertex_corner[b] = c1;
  vertex_corner[f] = d;
  vertex_corner[e] = d1;
  ++stats.flips;
}

// Lawson's flips from the queue, in queue order (deterministic); each flip
// queues the four outer edges of its quadrilateral.
void KineticDelaunay::Impl::flip_queued() {
  for (std::size_t head = 0; head < flip_queue.size(); ++head) {
    const std::uint32_t c = flip_queue[head];
    if (!is_illegal(c)) continue;
    const std::uint32_t d = mesh.opposite[c];
    flip(c);
    flip_queue.insert(flip_queue.end(), {c, prev(c), d, prev(d)});
  }
  flip_queue.clear();
}

void KineticDelaunay::Impl::queue_star_edges(std::uint32_t v) {
  for_each_star_corner(v, [&](std::uint32_t c) { flip_queue.insert(flip_queue.end(), {c, next(c), prev(c)}); });
}

// The furthest of target, and the points half, a quarter, ... of the way
// there, that keeps v's star counter-clockwise; v's position if none.
Point KineticDelaunay::Impl::reachable_point(std::uint32_t v, const Point& target) {
  star.clear();
  for_each_star_corner(v, [&](std::uint32_t c) { star.push_back(c); });
  const Point from = mesh.points[v];
  double fraction = 1.0;
  for (int halving = 0; halving <= kMaxHalvings; ++halving, fraction *= 0.5) {
    const Point p =
        halving == 0 ? target : Point{from.x + fraction * (target.x - from.x), from.y + fraction * (target.y - from.y)};
    const bool keeps_ccw = std::all_of(star.begin(), star.end(), [&](std::uint32_t c) {
      return orientation(p, point_at(next(c)), point_at(prev(c))) > 0;
    });
    if (keeps_ccw) return p;
  }
  return from;
}

// Moves v to target through valid triangulations, restoring the Delaunay
// property after each partial move. False when it gets stuck (e.g. the
// target is another vertex's position).
bool KineticDelaunay::Impl::move_vertex_to(std::uint32_t v, const Point& target) {
  for (int move = 0; move < kMaxPartialMoves; ++move) {
    if (mesh.points[v] == target) return true;
    const Point p = reachable_point(v, target);
    if (p == mesh.points[v]) return false;
    mesh.points[v] = p;
    queue_star_edges(v);
    flip_queued();
  }
  return mesh.points[v] == target;
}

bool KineticDelaunay::Impl::repair(std::span<const double> x, std::span<const double> y) {
  if (x.size() != agent_count() || !move_all(x, y)) return false;
  const std::vector<std::uint32_t> deferred = put_back_folded();
  flip_queue = parallel_collect(mesh.opposite.size(), [&](std::size_t c) {
    return mesh.opposite[c] != kNoIndex && c < mesh.opposite[c] && is_illegal(static_cast<std::uint32_t>(c));
  });
  flip_queued();
  for (const std::uint32_t v : deferred) {
    const std::uint32_t o = owner(v);
    if (!move_vertex_to(v, Point{x[o], y[o]})) return false;
  }
  stats.deferred_moves += deferred.size();
  ++stats.repairs;
  return true;
}

// --- Queries -------------------------------------------------------------

bool KineticDelaunay::Impl::corner_is_consistent(std::uint32_t c) const {
  const auto& vertex = mesh.corner_vertex;
  if (vertex[c] >= vertex_count()) return false;
  if (c % 3 == 0 && !is_ccw(c / 3)) return false;
  const std::uint32_t d = mesh.opposite[c];
  if (d == kNoIndex) return !is_agent_vertex(vertex[next(c)]) && !is_agent_vertex(vertex[prev(c)]);
  return d < vertex.size() && mesh.opposite[d] == c && vertex[next(c)] == vertex[prev(d)] &&
         vertex[prev(c)] == vertex[next(d)] && !is_illegal(c);
}

// --- Interface -----------------------------------------------------------

KineticDelaunay::KineticDelaunay() : impl_(std::make_unique<Impl>()) {}
KineticDelaunay::~KineticDelaunay() = default;
KineticDelaunay::KineticDelaunay(KineticDelaunay&&) noexcept = default;
KineticDelaunay& KineticDelaunay::operator=(KineticDelaunay&&) noexcept = default;

void KineticDelaunay::update(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("KineticDelaunay::update: x and y differ in length");
  if (x.size() >= kNoIndex) throw std::invalid_argument("KineticDelaunay::update: too many agents");
  if (!impl_->built || !impl_->repair(x, y)) impl_->rebuild(x, y);
}

void KineticDelaunay::invalidate() { impl_->built = false; }

void KineticDelaunay::remove_slot(std::size_t slot) {
  Impl& impl = *impl_;
  if (slot >= impl.agent_count()) throw std::out_of_range("KineticDelaunay::remove_slot: no such slot");
  const auto removed = static_cast<std::uint32_t>(slot);
  const auto last = static_cast<std::uint32_t>(impl.agent_count() - 1);
  if (impl.built) {
    const std::uint32_t v = impl.slot_vertex[removed];
    if (v == kNoIndex) {
      std::erase(impl.excluded_slots, removed);
    } else {
      for (std::uint32_t i = impl.vertex_slot_begin[v]; i < impl.vertex_slot_begin[v + 1]; ++i)
        if (impl.vertex_slots[i] == removed) impl.vertex_slots[i] = kNoIndex;
      if (--impl.vertex_live[v] == 0) ++impl.holes;
    }
    if (last != removed) {  // the last agent takes the freed slot
      const std::uint32_t w = impl.slot_vertex[last];
      if (w == kNoIndex) {
        std::replace(impl.excluded_slots.begin(), impl.excluded_slots.end(), last, removed);
      } else {
        for (std::uint32_t i = impl.vertex_slot_begin[w]; i < impl.vertex_slot_begin[w + 1]; ++i)
          if (impl.vertex_slots[i] == last) impl.vertex_slots[i] = removed;
      }
    }
    // Holes make lists dearer and stay in the way of the flips: past a
    // fraction of the vertices a rebuild is cheaper.
    if (impl.holes > std::max<std::size_t>(kMinHolesBeforeRebuild, impl.vertex_count() / kHoleFractionInverse))
      impl.built = false;
  }
  impl.slot_vertex[removed] = impl.slot_vertex[last];
  impl.slot_vertex.pop_back();
}

// Lists are computed per vertex, in the spatially coherent vertex order
// whatever the slot order, then handed to the slots at each vertex.
void KineticDelaunay::neighbours(std::size_t rings, const NeighbourQuery& query, NeighbourLists& out) const {
  const Impl& impl = *impl_;
  const MeshView mesh = impl.view();
  const std::size_t vertices = impl.vertex_count();
  const std::unique_lock lock(impl.query_mutex, std::try_to_lock);
  QueryBuffers own;
  QueryBuffers& buffers = lock.owns_lock() ? impl.query_buffers : own;
  const bool none = rings == 0 || query.max_neighbours == 0 || !(query.max_distance >= 0.0);

  const auto vertex_lists_by = [&](const auto& for_each_neighbour) {
    parallel_rows(vertices, buffers.blocks, buffers.near.begin, buffers.near.items, [&] {
      RingScratch& scratch = buffers.scratch.local();
      scratch.prepare(vertices);
      return [&](std::size_t v, std::vector<std::uint32_t>& list) {
        if (!none && is_agent_vertex(static_cast<std::uint32_t>(v)) && !mesh.is_hole(static_cast<std::uint32_t>(v)))
          append_vertex_neighbours(mesh, static_cast<std::uint32_t>(v), rings, query, for_each_neighbour, scratch,
                                   list);
      };
    });
  };
  if (rings <= 1 && impl.holes == 0) {  // straight from the stars
    vertex_lists_by([mesh](std::uint32_t v, const auto& visit) { mesh.for_each_agent_neighbour(v, visit); });
  } else {
    // Each star walked once, not once per vertex reaching it; holes looked through.
    Rows& adjacency = buffers.adjacency;
    tbb::enumerable_thread_specific<RingScratch> hole_scratch;
    parallel_rows(vertices, buffers.blocks, adjacency.begin, adjacency.items, [&] {
      RingScratch& scratch = hole_scratch.local();
      scratch.prepare(vertices);
      return [&](std::size_t v, std::vector<std::uint32_t>& row) {
        const auto u = static_cast<std::uint32_t>(v);
        if (!is_agent_vertex(u) || mesh.is_hole(u)) return;
        const auto add = [&](std::uint32_t w) { row.push_back(w); };
        if (impl.holes == 0)
          mesh.for_each_agent_neighbour(u, add);
        else
          mesh.for_each_neighbour_through_holes(u, scratch, add);
      };
    });
    const std::uint32_t* const begin = adjacency.begin.data();
    const std::uint32_t* const items = adjacency.items.data();
    vertex_lists_by([begin, items](std::uint32_t v, const auto& visit) {
      for (std::uint32_t i = begin[v]; i < begin[v + 1]; ++i) visit(items[i]);
    });
  }
  parallel_rows(impl.agent_count(), buffers.blocks, out.offsets, out.slots, [&] {
    return [&](std::size_t s, std::vector<std::uint32_t>& list) {
      if (!none) append_slot_neighbours(mesh, static_cast<std::uint32_t>(s), query, buffers.near, list);
    };
  });
}

std::size_t KineticDelaunay::edge_count() const {
  const Impl& impl = *impl_;
  std::size_t count = 0;
  for (std::uint32_t c = 0; c < impl.mesh.opposite.size(); ++c) {
    const std::uint32_t d = impl.mesh.opposite[c];
    if ((d == kNoIndex || c < d) && is_agent_vertex(impl.mesh.corner_vertex[next(c)]) &&
        is_agent_vertex(impl.mesh.corner_vertex[prev(c)]))
      ++count;
  }
  return count;
}

bool KineticDelaunay::is_delaunay() const {
  const Impl& impl = *impl_;
  if (impl.mesh.corner_vertex.empty()) return true;  // never updated
  // A triangulation of V points whose hull is the 4-point frame has 2V - 6 triangles.
  if (impl.triangle_count() != 2 * impl.vertex_count() - 6) return false;
  for (std::uint32_t v = 0; v < impl.vertex_count(); ++v) {
    const std::uint32_t c = impl.vertex_corner[v];
    if (c >= impl.mesh.corner_vertex.size() || impl.mesh.corner_vertex[c] != v) return false;
  }
  return parallel_collect(impl.mesh.opposite.size(),
                          [&](std::size_t c) { return !impl.corner_is_consistent(static_cast<std::uint32_t>(c)); })
      .empty();
}

const DelaunayStats& KineticDelaunay::stats() const { return impl_->stats; }

}  // namespace throng::crowd
