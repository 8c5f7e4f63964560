#include "throng/mesh/triangle_mesh.hpp"

#include <string_view>

namespace throng::mesh {

Aabb3 TriangleMesh::bounds() const {
  Aabb3 box;
  for (const auto& tri : triangles)
    for (std::uint32_t i : tri) box.add(positions[i].cast<double>());
  return box;
}

Vec3 TriangleMesh::normal(std::size_t t) const {
  const auto& [i, j, k] = triangles[t];
  const Vec3 a = positions[i].cast<double>(), b = positions[j].cast<double>(), c = positions[k].cast<double>();
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double TriangleMesh::area(std::size_t t) const {
  const auto& [i, j, k] = triangles[t];
  const Vec3 a = positions[i].cast<double>(), b = positions[j].cast<double>(), c = positions[k].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

std::vector<std::uint32_t> TriangleMesh::objects_named(std::string_view prefix) const {
  std::vector<std::uint32_t> found;
  for (std::uint32_t i = 0; i < objects.size(); ++i)
    if (std::string_view(objects[i].name).starts_with(prefix)) found.push_back(i);
  return found;
}

}  // namespace throng::mesh
