#pragma once
// What the kinetic repair (kinetic_delaunay.cpp, no CGAL) and the CGAL side
// (delaunay_build.cpp: initial build, exact predicates) share: plain arrays.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace throng::crowd::detail {

inline constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();
// Static points far outside the agents, so every agent is strictly inside the
// hull and no infinite vertex is needed. They are vertices 0 .. 3.
inline constexpr std::uint32_t kFrameVertexCount = 4;

struct Point {
  double x = 0;
  double y = 0;
  friend bool operator==(const Point&, const Point&) = default;
};

// Corner table: corner 3t + i is vertex i of triangle t, counter-clockwise.
// opposite[c] is the corner of the neighbouring triangle facing the edge
// across from corner c, or kNoIndex on the frame's hull.
struct Mesh {
  std::vector<Point> points;  // frame vertices first, then one per distinct agent position
  std::vector<std::uint32_t> corner_vertex;
  std::vector<std::uint32_t> opposite;
};

// Delaunay triangulation (CGAL, spatially sorted insertion) of the frame
// points and the finite agent positions. slot_vertex[s] is the vertex of
// agent s, kNoIndex when its position is not finite; agents at the same
// point share one vertex.
void build_delaunay(std::span<const Point> frame, std::span<const double> x, std::span<const double> y, Mesh& mesh,
                    std::vector<std::uint32_t>& slot_vertex);

// Exact signs (CGAL), for when the floating-point filter cannot decide.
// +1: c is left of a -> b.
int exact_orientation(const Point& a, const Point& b, const Point& c);
// +1: d is strictly inside the circle through the counter-clockwise a, b, c.
int exact_incircle(const Point& a, const Point& b, const Point& c, const Point& d);

}  // namespace throng::crowd::detail
