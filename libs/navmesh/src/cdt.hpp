#pragma once
// Private to navigable_area.cpp and refine_bottlenecks.cpp, and included by
// nothing else: CGAL's triangulation headers cost ~14 s and ~850 MB of
// compiler memory per translation unit.
//
// The constrained Delaunay triangulation both CDT stages use (L&D 2004 §3.1):
// exact predicates, so topology decisions never contradict each other, and
// Exact_predicates_tag, so CGAL splits intersecting constraints at their
// (rounded) intersection points instead of failing.

#include "throng/core/error.hpp"
#include "throng/core/geometry.hpp"
#include "throng/navmesh/triangulation.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace throng::navmesh::cdt {

struct VertexInfo {
  std::uint32_t index = 0;  // dense id; renumbered by to_triangulation
  bool generated = false;   // D_p (made by bottleneck refinement), else C_p
  bool queued = false;      // on the refinement work list
};

struct FaceInfo {
  std::int32_t index = -1;  // position in the exported Triangulation
  bool navigable = false;
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using FaceBase =
    CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel, CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Vertex_handle = Cdt::Vertex_handle;
using Face_handle = Cdt::Face_handle;

inline Point to_point(const Vec2& v) { return {v.x(), v.y()}; }
inline Vec2 to_vec(const Point& p) { return {p.x(), p.y()}; }

inline int ccw(int i) { return Cdt::ccw(i); }
inline int cw(int i) { return Cdt::cw(i); }

// The CDT of `segments`, inserted in input order after a deterministic
// spatial sort of their end points (CGAL's sort shuffles with a locally
// seeded generator): identical input gives an identical triangulation.
// Zero-length segments are skipped; non-finite coordinates are an InputError.
inline void insert_segments(Cdt& cdt, std::span<const Segment2> segments) {
  std::vector<Point> points;
  std::vector<std::pair<std::size_t, std::size_t>> constraints;
  points.reserve(2 * segments.size());
  constraints.reserve(segments.size());
  for (const Segment2& s : segments) {
    if (!s.a.allFinite() || !s.b.allFinite()) throw InputError("obstacle segment with a non-finite coordinate");
    if (s.a == s.b) continue;
    constraints.emplace_back(points.size(), points.size() + 1);
    points.push_back(to_point(s.a));
    points.push_back(to_point(s.b));
  }
  cdt.insert_constraints(points.begin(), points.end(), constraints.begin(), constraints.end());
}

// The finite face containing p, or nullptr outside the convex hull. A point
// on an edge or a vertex gets one of the incident faces.
inline Face_handle locate_finite(const Cdt& cdt, const Vec2& p, Face_handle hint = Face_handle()) {
  if (cdt.dimension() < 2) return Face_handle();
  Cdt::Locate_type type;
  int li = 0;
  Face_handle f = cdt.locate(to_point(p), type, li, hint);
  if (type == Cdt::OUTSIDE_CONVEX_HULL || type == Cdt::OUTSIDE_AFFINE_HULL) return Face_handle();
  if (cdt.is_infinite(f)) {
    // On a hull edge or vertex: take a finite incident face.
    if (type == Cdt::EDGE) f = f->neighbor(li);
    if (type == Cdt::VERTEX) {
      auto fc = cdt.incident_faces(f->vertex(li)), done = fc;
      do {
        if (!cdt.is_infinite(fc)) return fc;
      } while (++fc != done);
    }
  }
  return cdt.is_infinite(f) ? Face_handle() : f;
}

// Marks navigable every finite face reachable from `start` without crossing a
// constraint (the transitive closure of L&D 2004 §3.1).
inline void flood_navigable(const Cdt& cdt, Face_handle start) {
  if (start == Face_handle() || start->info().navigable) return;
  std::vector<Face_handle> stack{start};
  start->info().navigable = true;
  while (!stack.empty()) {
    const Face_handle f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const Face_handle n = f->neighbor(i);
      if (f->is_constrained(i) || cdt.is_infinite(n) || n->info().navigable) continue;
      n->info().navigable = true;
      stack.push_back(n);
    }
  }
}

// The plain-data form handed to later stages: finite faces only, CGAL's own
// convention (vertex i opposite edge i, counter-clockwise), neighbours -1
// across the convex hull. Vertices keep CGAL's creation order; faces are put
// in a canonical order (each rotated to start at its smallest vertex, then
// sorted), because CGAL's face layout depends on flip orders that follow
// memory addresses (its edge sets are ordered by handle). Sets the info
// indices to the exported positions.
inline Triangulation to_triangulation(const Cdt& cdt) {
  Triangulation out;
  out.vertices.reserve(cdt.number_of_vertices());
  std::uint32_t vertex_count = 0;
  for (const Vertex_handle v : cdt.finite_vertex_handles()) {
    v->info().index = vertex_count++;
    out.vertices.push_back(to_vec(v->point()));
    out.vertex_generated.push_back(v->info().generated ? 1 : 0);
  }
  if (cdt.dimension() < 2) return out;

  struct Entry {
    std::array<std::uint32_t, 3> key;
    Face_handle face;
    int first;  // CGAL index of the vertex exported first
  };
  std::vector<Entry> faces;
  faces.reserve(cdt.number_of_faces());
  for (const Face_handle f : cdt.finite_face_handles()) {
    int first = 0;
    for (int i = 1; i < 3; ++i)
      if (f->vertex(i)->info().index < f->vertex(first)->info().index) first = i;
    faces.push_back(
        {{f->vertex(first)->info().index, f->vertex(ccw(first))->info().index, f->vertex(cw(first))->info().index},
         f,
         first});
  }
  std::sort(faces.begin(), faces.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  for (const Face_handle f : cdt.all_face_handles()) f->info().index = Triangulation::kNoNeighbour;
  for (std::size_t k = 0; k < faces.size(); ++k) faces[k].face->info().index = static_cast<std::int32_t>(k);

  out.triangles.reserve(faces.size());
  out.neighbours.reserve(faces.size());
  out.constrained.reserve(faces.size());
  out.navigable.reserve(faces.size());
  for (const Entry& e : faces) {
    std::array<std::int32_t, 3> n{};
    std::array<std::uint8_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const int i = (e.first + k) % 3;
      n[static_cast<std::size_t>(k)] = e.face->neighbor(i)->info().index;
      c[static_cast<std::size_t>(k)] = e.face->is_constrained(i) ? 1 : 0;
    }
    out.triangles.push_back(e.key);
    out.neighbours.push_back(n);
    out.constrained.push_back(c);
    out.navigable.push_back(e.face->info().navigable ? 1 : 0);
  }
  return out;
}

}  // namespace throng::navmesh::cdt
