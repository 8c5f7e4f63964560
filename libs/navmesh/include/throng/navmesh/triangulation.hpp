#pragma once
// A 2D triangulation as plain data, the form in which the CDT stages hand
// their result on. Edge i of a triangle is the edge opposite its vertex i,
// i.e. from vertices[(i+1)%3] to vertices[(i+2)%3]; triangles are
// counter-clockwise.

#include "throng/core/vec.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace throng::navmesh {

struct Triangulation {
  static constexpr std::int32_t kNoNeighbour = -1;

  std::vector<Vec2> vertices;                          // [m]
  std::vector<std::uint8_t> vertex_generated;          // 1: made by bottleneck refinement (D_p), 0: from the environment (C_p)
  std::vector<std::array<std::uint32_t, 3>> triangles;  // finite faces only, counter-clockwise
  std::vector<std::array<std::int32_t, 3>> neighbours;  // across edge i, or kNoNeighbour
  std::vector<std::array<std::uint8_t, 3>> constrained; // edge i is a constraint (C_s), else free (F_s)
  std::vector<std::uint8_t> navigable;                 // face lies in the navigable area

  std::size_t size() const { return triangles.size(); }
};

}  // namespace throng::navmesh
