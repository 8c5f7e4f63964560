#pragma once
// The one in-memory form of a 3D model that every later stage reads:
// triangles in metres with Z up, each tagged with the model object it came from.

#include "throng/core/geometry.hpp"
#include "throng/core/vec.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace throng::mesh {

// One object of the source model: a node's mesh with its material.
struct MeshObject {
  std::string name;      // node name (mesh name when the node has none)
  std::string material;  // material name, may be empty
  std::array<float, 3> base_colour{0.8f, 0.8f, 0.8f};  // linear RGB in [0, 1]
};

struct TriangleMesh {
  std::vector<Vec3f> positions;                       // metres, Z up
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into positions
  std::vector<std::uint32_t> triangle_object;         // per triangle, index into objects
  std::vector<MeshObject> objects;

  std::size_t triangle_count() const { return triangles.size(); }
  Aabb3 bounds() const;
  // Unit normal of triangle t (zero for a degenerate triangle).
  Vec3 normal(std::size_t t) const;
  double area(std::size_t t) const;
  // Indices of objects whose name starts with `prefix` (e.g. "exit").
  std::vector<std::uint32_t> objects_named(std::string_view prefix) const;
};

}  // namespace throng::mesh
