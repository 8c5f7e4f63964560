// Stage 4 of the bake (L&D 2004 §3.1, "Minimal distance between corners and
// walls"): walls are split at the orthogonal projections of corners until
// every free segment from a corner to a wall in its triangle is a true
// clearance.
//
// Termination: a split consumes a pair (corner A, wall W), where W is a
// constrained edge of the initial CDT and its pieces inherit its id, and no
// pair is used twice. A's projection on W's line is unique, so in exact
// arithmetic a second split of W by A could never happen anyway; the record
// makes that hold in doubles too, and bounds |D_p| by |C_p| x |C_s|.
#include "throng/navmesh/refine_bottlenecks.hpp"

#include "cdt.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <optional>
#include <unordered_map>
#include <unordered_set>

namespace throng::navmesh {

namespace {

using cdt::Cdt;
using cdt::Face_handle;
using cdt::Point;
using cdt::Vertex_handle;

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; }
std::uint64_t edge_key(Vertex_handle a, Vertex_handle b) {
  const std::uint32_t i = a->info().index, j = b->info().index;
  return i < j ? pair_key(i, j) : pair_key(j, i);
}

class Refiner {
 public:
  explicit Refiner(const NavigableArea& area) {
    cdt::insert_segments(cdt_, area.boundary);
    number_vertices();
    for (const Vec2& seed : area.seeds) cdt::flood_navigable(cdt_, cdt::locate_finite(cdt_, seed));
    name_walls();
  }

  // L&D 2004 §3.1: "This process is repeated until no more triangle
  // satisfies the condition of the rule." A pass queues every C_p vertex;
  // splits queue the neighbourhood they changed; a pass without a split
  // confirms the fixed point.
  void run(RefinementStats& stats) {
    if (cdt_.dimension() < 2) return;
    std::size_t before = 0;
    do {
      before = projections_;
      ++stats.iterations;
      for (const Vertex_handle v : cdt_.finite_vertex_handles()) enqueue(v);
      drain();
    } while (projections_ != before);
    stats.projections += projections_;
    // Debug builds: still a valid constrained Delaunay triangulation after
    // the hand-made constraint marks and flips.
    CGAL_postcondition(cdt_.is_valid());
  }

  const Cdt& triangulation() const { return cdt_; }
  std::size_t skipped() const { return skipped_; }

 private:
  void number_vertices() {
    for (const Vertex_handle v : cdt_.finite_vertex_handles()) v->info().index = next_index_++;
    // Coordinates are metres; the tolerance for "strictly inside a wall"
    // must exceed the rounding of a projection at the scene's magnitude.
    double scale = 1;
    for (const Vertex_handle v : cdt_.finite_vertex_handles())
      scale = std::max({scale, std::abs(v->point().x()), std::abs(v->point().y())});
    absolute_tolerance_ = 1e-12 * scale;
  }

  // Ids only name walls (their order follows CGAL's layout and matters not).
  void name_walls() {
    for (const Cdt::Edge& e : cdt_.finite_edges()) {
      if (!e.first->is_constrained(e.second)) continue;
      wall_of_[edge_key(e.first->vertex(cdt::ccw(e.second)), e.first->vertex(cdt::cw(e.second)))] =
          static_cast<std::uint32_t>(initial_walls_++);
    }
  }

  std::uint32_t wall_id(Vertex_handle b, Vertex_handle c) {
    // Every constrained edge is an initial wall or a piece of one; a miss
    // would be a bookkeeping bug, and a fresh id still keeps the loop finite.
    const auto [it, fresh] = wall_of_.try_emplace(edge_key(b, c), static_cast<std::uint32_t>(initial_walls_));
    if (fresh) ++initial_walls_;
    return it->second;
  }

  void enqueue(Vertex_handle v) {
    if (v->info().generated || v->info().queued || cdt_.is_infinite(v)) return;
    v->info().queued = true;
    queue_.push_back(v);
  }

  void drain() {
    while (!queue_.empty()) {
      const Vertex_handle a = queue_.front();
      queue_.pop_front();
      a->info().queued = false;
      if (try_split_from(a)) enqueue(a);  // a may see further walls
    }
  }

  // P_A when the projection of A falls strictly inside BC, by a relative
  // margin: a point at B or C would only add a degenerate piece.
  std::optional<Vec2> projection_inside(const Vec2& a, const Vec2& b, const Vec2& c) const {
    const Vec2 d = c - b;
    const double len2 = d.squaredNorm();
    if (!(len2 > 0)) return std::nullopt;
    const double t = (a - b).dot(d) / len2;
    const double len = std::sqrt(len2);
    const double margin = absolute_tolerance_ + 1e-9 * len;
    if (t * len <= margin || (1 - t) * len <= margin) return std::nullopt;
    return b + t * d;
  }

  struct Candidate {
    Face_handle face;
    int index = 0;  // of A in face
    Vec2 projection;
    std::uint32_t wall = 0;
    double distance2 = 0;
    std::array<std::uint32_t, 2> wall_ends{};
  };

  // The candidates ordered by geometry and vertex ids only, never by CGAL's
  // face layout: the nearest wall first (the tightest clearance), ties by
  // the wall's end points.
  static bool before(const Candidate& x, const Candidate& y) {
    return x.distance2 != y.distance2 ? x.distance2 < y.distance2 : x.wall_ends < y.wall_ends;
  }

  // One application of the rule with A = a, over every navigable triangle
  // around a (every labelling of its vertices). True when a (corner, wall)
  // pair was used, whether or not the split could be made.
  bool try_split_from(Vertex_handle a) {
    std::optional<Candidate> best;
    auto fc = cdt_.incident_faces(a), done = fc;
    do {
      const Face_handle f = fc;
      if (cdt_.is_infinite(f) || !f->info().navigable) continue;
      const int i = f->index(a);
      // BC ∈ C_s, and AC ∈ F_s for one of the two ways to name B and C.
      if (!f->is_constrained(i) || (f->is_constrained(cdt::ccw(i)) && f->is_constrained(cdt::cw(i)))) continue;
      const Vertex_handle b = f->vertex(cdt::ccw(i)), c = f->vertex(cdt::cw(i));
      const Vec2 pa = cdt::to_vec(a->point());
      const auto projection = projection_inside(pa, cdt::to_vec(b->point()), cdt::to_vec(c->point()));
      if (!projection) continue;
      const std::uint32_t wall = wall_id(b, c);
      if (used_.contains(pair_key(a->info().index, wall))) continue;
      const std::uint32_t bi = b->info().index, ci = c->info().index;
      const Candidate candidate{
          f, i, *projection, wall, (*projection - pa).squaredNorm(), {std::min(bi, ci), std::max(bi, ci)}};
      if (!best || before(candidate, *best)) best = candidate;
    } while (++fc != done);
    if (!best) return false;
    used_.insert(pair_key(a->info().index, best->wall));
    if (!split_wall(best->face, best->index, best->projection, best->wall)) ++skipped_;
    return true;
  }

  // Doubles put P_A a rounding error off BC. Behind the wall it would land in
  // another face (possibly outside the hull): step it towards A until it is
  // on BC or on A's side.
  Point place_on_wall_or_inside(const Point& a, const Point& b, const Point& c, Vec2 p) const {
    const Vec2 towards_a = cdt::to_vec(a) - p;
    Point q = cdt::to_point(p);
    for (double step = 0x1p-52; CGAL::orientation(b, c, q) == CGAL::RIGHT_TURN && step < 1; step *= 2)
      q = cdt::to_point(p + step * towards_a);
    return q;
  }

  // Splits the wall BC of face f (A = f->vertex(i)) at p: B-P and P-C become
  // constraints of the same wall, P joins D_p. False (nothing changed) in the
  // degenerate case where p does not fall in the closed triangle.
  bool split_wall(Face_handle f, int i, const Vec2& p, std::uint32_t wall) {
    const Vertex_handle va = f->vertex(i), vb = f->vertex(cdt::ccw(i)), vc = f->vertex(cdt::cw(i));
    const Point q = place_on_wall_or_inside(va->point(), vb->point(), vc->point(), p);
    const CGAL::Orientation side = CGAL::orientation(vb->point(), vc->point(), q);
    if (side == CGAL::RIGHT_TURN || CGAL::orientation(va->point(), vb->point(), q) != CGAL::LEFT_TURN ||
        CGAL::orientation(vc->point(), va->point(), q) != CGAL::LEFT_TURN)
      return false;
    const Face_handle across = f->neighbor(i);
    const bool across_navigable = !cdt_.is_infinite(across) && across->info().navigable;
    const bool on_wall = side == CGAL::COLLINEAR;

    // On BC exactly, CGAL splits the constraint itself. Inside the triangle,
    // the point goes in, B-P-C become constraints and BC is released; the
    // sliver B-C-P between them belongs to the far side of the wall.
    const Vertex_handle vp = on_wall ? cdt_.insert(q, Cdt::EDGE, f, i) : cdt_.insert(q, Cdt::FACE, f, 0);
    vp->info().index = next_index_++;
    vp->info().generated = true;
    if (!on_wall) {
      set_constrained(vb, vp, true);
      set_constrained(vp, vc, true);
    }
    label_star(vp, vb, vc, across_navigable);
    if (!on_wall) release_sliver(vp, vb, vc);

    wall_of_.erase(edge_key(vb, vc));
    wall_of_[edge_key(vb, vp)] = wall;
    wall_of_[edge_key(vp, vc)] = wall;
    ++projections_;
    // Triangles that changed are around P; their corners may now see a wall.
    // Queued by id, so the order does not follow CGAL's layout.
    std::vector<Vertex_handle> around;
    auto vc_it = cdt_.incident_vertices(vp), done = vc_it;
    do around.push_back(vc_it);
    while (++vc_it != done);
    std::sort(around.begin(), around.end(),
              [](Vertex_handle x, Vertex_handle y) { return x->info().index < y->info().index; });
    for (const Vertex_handle v : around) enqueue(v);
    return true;
  }

  // Insertion gives the faces around P default info. The faces from ray P→C
  // counter-clockwise to ray P→B lie on A's side of the wall (navigable); the
  // others on the far side. Faces away from P keep their info: CGAL only
  // flips edges whose two faces belong to one region.
  void label_star(Vertex_handle vp, Vertex_handle vb, Vertex_handle vc, bool across_navigable) {
    auto fc = cdt_.incident_faces(vp), done = fc;
    while (fc->vertex(cdt::ccw(fc->index(vp))) != vc)
      if (++fc == done) break;
    const auto first = fc;
    bool near_side = true;
    do {
      fc->info().navigable = !cdt_.is_infinite(fc) && (near_side || across_navigable);
      if (fc->vertex(cdt::cw(fc->index(vp))) == vb) near_side = false;
    } while (++fc != first);
  }

  // Makes BC free again once B-P-C carry the wall; Delaunay flips around P
  // then remove the sliver B-C-P (CDT flip_around: a deterministic order,
  // unlike remove_constrained_edge, whose edge set is ordered by address).
  // The sliver and the faces it flips with share the far side's info.
  void release_sliver(Vertex_handle vp, Vertex_handle vb, Vertex_handle vc) {
    set_constrained(vb, vc, false);
    cdt_.flip_around(vp);
  }

  // Edges incident to a just inserted point exist: marking them is all a
  // constraint insertion would do.
  void set_constrained(Vertex_handle x, Vertex_handle y, bool constrained) {
    Face_handle f;
    int i = 0;
    if (!cdt_.is_edge(x, y, f, i)) return;
    f->set_constraint(i, constrained);
    f->neighbor(i)->set_constraint(cdt_.mirror_index(f, i), constrained);
  }

  Cdt cdt_;
  std::uint32_t next_index_ = 0;
  double absolute_tolerance_ = 0;
  std::size_t initial_walls_ = 0;
  std::size_t projections_ = 0;
  std::size_t skipped_ = 0;                                   // degenerate projections that fell outside their triangle
  std::unordered_map<std::uint64_t, std::uint32_t> wall_of_;  // constrained edge -> initial wall id
  std::unordered_set<std::uint64_t> used_;                    // (corner, wall) pairs already projected
  std::deque<Vertex_handle> queue_;
};

// Counts over navigable faces, each edge once (an edge between two navigable
// faces is seen from the face with the smaller index).
void count_segments(const Triangulation& t, BakeContext& context) {
  double triangles = 0, constrained = 0, free_segments = 0;
  for (std::size_t f = 0; f < t.size(); ++f) {
    if (!t.navigable[f]) continue;
    ++triangles;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t n = t.neighbours[f][i];
      const bool other_navigable = n != Triangulation::kNoNeighbour && t.navigable[static_cast<std::size_t>(n)];
      if (other_navigable && static_cast<std::size_t>(n) < f) continue;
      (t.constrained[f][i] ? constrained : free_segments) += 1;
    }
  }
  context.add_count("triangles", triangles);
  context.add_count("constrained_segments", constrained);
  context.add_count("free_segments", free_segments);
}

}  // namespace

Triangulation refine_bottlenecks(const NavigableArea& area, BakeContext& context, RefinementStats* stats) {
  StageTimer timer(context, "bottlenecks");
  RefinementStats local;
  RefinementStats& out = stats ? *stats : local;
  Refiner refiner(area);
  const std::size_t before = out.projections;
  refiner.run(out);
  Triangulation result = cdt::to_triangulation(refiner.triangulation());
  context.add_count("projections", static_cast<double>(out.projections - before));
  if (refiner.skipped() > 0) context.add_count("projections_skipped", static_cast<double>(refiner.skipped()));
  count_segments(result, context);
  return result;
}

}  // namespace throng::navmesh
