// The one place where core meets CGAL: exact predicates on double inputs.
#include "throng/core/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <vector>

namespace throng {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

Point to_cgal(const Vec2& v) { return {v.x(), v.y()}; }
}  // namespace

Orientation orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  switch (CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c))) {
    case CGAL::LEFT_TURN: return Orientation::counter_clockwise;
    case CGAL::RIGHT_TURN: return Orientation::clockwise;
    default: return Orientation::collinear;
  }
}

bool segments_intersect(const Segment2& s, const Segment2& t) {
  return CGAL::do_intersect(Kernel::Segment_2(to_cgal(s.a), to_cgal(s.b)),
                            Kernel::Segment_2(to_cgal(t.a), to_cgal(t.b)));
}

std::optional<Vec2> segment_intersection(const Segment2& s, const Segment2& t) {
  const Kernel::Segment_2 cs(to_cgal(s.a), to_cgal(s.b)), ct(to_cgal(t.a), to_cgal(t.b));
  if (!CGAL::do_intersect(cs, ct)) return std::nullopt;
  const auto result = CGAL::intersection(cs, ct);
  if (!result) return std::nullopt;
  if (const Point* p = boost::get<Point>(&*result)) return Vec2(p->x(), p->y());
  return std::nullopt;  // collinear overlap along a stretch
}

PolygonSide locate_in_polygon(const Polygon2& polygon, const Vec2& p) {
  std::vector<Point> pts;
  pts.reserve(polygon.size());
  for (const Vec2& v : polygon.vertices) pts.push_back(to_cgal(v));
  switch (CGAL::bounded_side_2(pts.begin(), pts.end(), to_cgal(p), Kernel())) {
    case CGAL::ON_BOUNDED_SIDE: return PolygonSide::inside;
    case CGAL::ON_BOUNDARY: return PolygonSide::boundary;
    default: return PolygonSide::outside;
  }
}

bool is_convex(const Polygon2& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  // Convex iff no two turns have opposite signs and the loop winds once.
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto o = orientation(polygon.vertices[i], polygon.vertices[(i + 1) % n], polygon.vertices[(i + 2) % n]);
    if (o == Orientation::collinear) continue;
    const int s = o == Orientation::counter_clockwise ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  if (sign == 0) return false;  // all vertices collinear
  // Same-sign turns can still wind more than once (a star); the total turning
  // of a simple convex loop is exactly one revolution.
  double turning = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d0 = polygon.vertices[(i + 1) % n] - polygon.vertices[i];
    const Vec2 d1 = polygon.vertices[(i + 2) % n] - polygon.vertices[(i + 1) % n];
    turning += std::atan2(cross(d0, d1), d0.dot(d1));
  }
  return std::abs(std::abs(turning) - 2 * M_PI) < 1e-6;
}

}  // namespace throng
