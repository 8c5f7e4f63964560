#pragma once
// Plain geometric value types shared by every stage.

#include "throng/core/vec.hpp"

#include <algorithm>
#include <limits>
#include <span>
#include <vector>

namespace throng {

struct Segment2 {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  double length() const { return (b - a).norm(); }
  Vec2 direction() const { return b - a; }
  // The point of the segment closest to p (a, when the segment is a point).
  Vec2 closest_point(const Vec2& p) const {
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return a + t * d;
  }
  double distance(const Vec2& p) const { return (closest_point(p) - p).norm(); }
};

// Axis-aligned box; empty (min > max) until something is added.
template <int N>
struct Aabb {
  using V = Eigen::Matrix<double, N, 1>;
  V min = V::Constant(std::numeric_limits<double>::infinity());
  V max = V::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  void add(const V& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void add(const Aabb& o) {
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  V size() const { return empty() ? V::Zero() : V(max - min); }
  V center() const { return (min + max) / 2; }
  bool contains(const V& p) const { return (p.array() >= min.array()).all() && (p.array() <= max.array()).all(); }
  bool overlaps(const Aabb& o) const { return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all(); }
};
using Aabb2 = Aabb<2>;
using Aabb3 = Aabb<3>;

// A simple polygon as its vertex loop (no repeated closing vertex).
struct Polygon2 {
  std::vector<Vec2> vertices;

  // Positive when counter-clockwise.
  double signed_area() const;
  double area() const { return std::abs(signed_area()); }
  Aabb2 bounds() const;
  std::size_t size() const { return vertices.size(); }
  Segment2 edge(std::size_t i) const { return {vertices[i], vertices[(i + 1) % vertices.size()]}; }
};

}  // namespace throng
