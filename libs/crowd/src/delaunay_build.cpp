// CGAL side of the kinetic Delaunay triangulation: the initial build,
// exported to plain arrays, and the exact fallback of the two predicates.
// The only translation unit of throng_crowd that includes CGAL.
#include "delaunay_detail.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace throng::crowd::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_2;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<std::uint32_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

CgalPoint to_cgal(const Point& p) { return {p.x, p.y}; }

// Inserts p; gives a new vertex the next id. Returns the vertex's id (an
// existing one when p duplicates an earlier point: CGAL merges them).
std::uint32_t insert_point(Delaunay& dt, const CgalPoint& p, Delaunay::Face_handle& hint, Mesh& mesh) {
  const std::size_t before = dt.number_of_vertices();
  const Delaunay::Vertex_handle v = dt.insert(p, hint);
  hint = v->face();
  if (dt.number_of_vertices() > before) {
    v->info() = static_cast<std::uint32_t>(mesh.points.size());
    mesh.points.push_back({p.x(), p.y()});
  }
  return v->info();
}

// CGAL's spatial sort (Hilbert-sorted rounds of a biased random order): each
// insertion starts its walk next to the previous one, and the vertex ids,
// given in insertion order, are mostly spatially coherent.
std::vector<std::size_t> spatial_order(const std::vector<CgalPoint>& points) {
  using PointMap = CGAL::Pointer_property_map<CgalPoint>::const_type;
  using SortTraits = CGAL::Spatial_sort_traits_adapter_2<Kernel, PointMap>;
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (!points.empty()) CGAL::spatial_sort(order.begin(), order.end(), SortTraits(CGAL::make_property_map(points)));
  return order;
}

// Triangles numbered by their smallest vertex id: as vertex ids follow the
// spatial order, a vertex's triangles lie close together in memory.
void number_triangles(Delaunay& dt, std::size_t vertex_count) {
  const auto smallest_vertex = [](Delaunay::Face_handle f) {
    return std::min({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  };
  std::vector<std::uint32_t> first(vertex_count + 1, 0);
  for (const Delaunay::Face_handle f : dt.finite_face_handles()) ++first[smallest_vertex(f) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  for (const Delaunay::Face_handle f : dt.finite_face_handles()) f->info() = first[smallest_vertex(f)]++;
}

void export_triangles(Delaunay& dt, Mesh& mesh) {
  number_triangles(dt, mesh.points.size());
  const std::size_t count = dt.number_of_faces();
  mesh.corner_vertex.resize(3 * count);
  mesh.opposite.resize(3 * count);
  for (const Delaunay::Face_handle f : dt.finite_face_handles()) {
    for (int i = 0; i < 3; ++i) {
      const std::size_t corner = std::size_t{3} * f->info() + static_cast<std::size_t>(i);
      mesh.corner_vertex[corner] = f->vertex(i)->info();
      const Delaunay::Face_handle n = f->neighbor(i);
      mesh.opposite[corner] = dt.is_infinite(n) ? kNoIndex : 3 * n->info() + static_cast<std::uint32_t>(n->index(f));
    }
  }
}

}  // namespace

void build_delaunay(std::span<const Point> frame, std::span<const double> x, std::span<const double> y, Mesh& mesh,
                    std::vector<std::uint32_t>& slot_vertex) {
  std::vector<CgalPoint> points;
  std::vector<std::uint32_t> slots;
  points.reserve(x.size());
  slots.reserve(x.size());
  for (std::size_t s = 0; s < x.size(); ++s) {
    if (!std::isfinite(x[s]) || !std::isfinite(y[s])) continue;
    points.emplace_back(x[s], y[s]);
    slots.push_back(static_cast<std::uint32_t>(s));
  }

  Delaunay dt;
  Delaunay::Face_handle hint;
  mesh.points.clear();
  mesh.points.reserve(frame.size() + points.size());
  for (const Point& p : frame) insert_point(dt, to_cgal(p), hint, mesh);

  slot_vertex.assign(x.size(), kNoIndex);
  for (const std::size_t i : spatial_order(points)) slot_vertex[slots[i]] = insert_point(dt, points[i], hint, mesh);
  export_triangles(dt, mesh);
}

int exact_orientation(const Point& a, const Point& b, const Point& c) {
  return static_cast<int>(CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c)));
}

int exact_incircle(const Point& a, const Point& b, const Point& c, const Point& d) {
  return static_cast<int>(CGAL::side_of_oriented_circle(to_cgal(a), to_cgal(b), to_cgal(c), to_cgal(d)));
}

}  // namespace throng::crowd::detail
