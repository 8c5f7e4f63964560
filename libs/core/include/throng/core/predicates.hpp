#pragma once
// Robust geometric predicates. Orientation and intersection tests are exact
// (CGAL's exact-predicates kernel behind this header), so topology decisions
// never contradict each other; constructions are ordinary doubles.

#include "throng/core/geometry.hpp"

#include <optional>

namespace throng {

enum class Orientation { clockwise = -1, collinear = 0, counter_clockwise = 1 };

// Side of c relative to the directed line a -> b, exactly.
Orientation orientation(const Vec2& a, const Vec2& b, const Vec2& c);

// True when the closed segments share at least one point, exactly.
bool segments_intersect(const Segment2& s, const Segment2& t);

// The intersection point of two segments that cross at a single point;
// nullopt when they are disjoint or overlap along a stretch.
std::optional<Vec2> segment_intersection(const Segment2& s, const Segment2& t);

enum class PolygonSide { outside, boundary, inside };

// Exact point-in-polygon classification for a simple polygon.
PolygonSide locate_in_polygon(const Polygon2& polygon, const Vec2& p);

// True when the polygon is convex (collinear vertices allowed), exactly.
bool is_convex(const Polygon2& polygon);

}  // namespace throng
