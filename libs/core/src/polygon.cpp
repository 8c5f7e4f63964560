#include "throng/core/geometry.hpp"

namespace throng {

double Polygon2::signed_area() const {
  double twice = 0;
  for (std::size_t i = 0, n = vertices.size(); i < n; ++i) twice += cross(vertices[i], vertices[(i + 1) % n]);
  return 0.5 * twice;
}

Aabb2 Polygon2::bounds() const {
  Aabb2 box;
  for (const Vec2& v : vertices) box.add(v);
  return box;
}

}  // namespace throng
