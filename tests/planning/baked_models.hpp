#pragma once
// The scene models and external meshes, baked once per test program with
// default parameters, for planning tests.

#include "throng/core/rng.hpp"
#include "throng/navmesh/navmesh.hpp"

#include <string>

namespace throng::test {

// name: "building", "stadium", "city", "nav_test", "dungeon". Baked on first use.
const navmesh::NavMesh& baked(const std::string& name);

// A uniformly random point strictly inside a random cell (chosen with
// probability proportional to area), with its cell.
struct CellPoint {
  Vec2 point;
  std::uint32_t cell;
};
CellPoint random_cell_point(const navmesh::NavMesh& navmesh, Rng& rng);

}  // namespace throng::test
