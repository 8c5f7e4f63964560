// Stage 6a tests, and the hand-made CellMesh inputs that the abstraction and
// roadmap tests (same executable) share through the declarations they repeat.
#include "throng/navmesh/topology.hpp"
#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace throng::navmesh::test_meshes {

// Cells given as vertex loops (either orientation; stored counter-clockwise).
// An edge used by two cells becomes a portal between them.
CellMesh mesh_from_polygons(std::vector<Vec2> vertices, std::vector<std::vector<std::uint32_t>> loops) {
  CellMesh mesh;
  mesh.vertices = std::move(vertices);
  mesh.level_heights = {0.0};
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, std::size_t>> first_use;
  for (auto& loop : loops) {
    double twice_area = 0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      twice_area += cross(mesh.vertices[loop[i]], mesh.vertices[loop[(i + 1) % loop.size()]]);
    if (twice_area < 0) std::reverse(loop.begin(), loop.end());
    ConvexCell cell;
    cell.vertices = loop;
    cell.edge_portal.assign(loop.size(), CellMesh::kNoPortal);
    cell.area = std::abs(twice_area) / 2;
    const auto c = static_cast<std::uint32_t>(mesh.cells.size());
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
      const auto key = std::minmax(a, b);
      auto found = first_use.find(key);
      if (found == first_use.end()) {
        first_use[key] = {c, i};
        continue;
      }
      const auto [other, other_edge] = found->second;
      const ConvexCell& first = mesh.cells[other];
      Portal portal;
      portal.a = first.vertices[other_edge];
      portal.b = first.vertices[(other_edge + 1) % first.vertices.size()];
      portal.cells = {other, c};
      portal.width = (mesh.vertices[portal.b] - mesh.vertices[portal.a]).norm();
      const auto index = static_cast<std::int32_t>(mesh.portals.size());
      mesh.portals.push_back(portal);
      mesh.cells[other].edge_portal[other_edge] = index;
      cell.edge_portal[i] = index;
    }
    mesh.cells.push_back(std::move(cell));
  }
  return mesh;
}

// Unit square cells; rows[0] is the top row, '.' is free and '#' an obstacle.
// Cells are numbered row by row from the bottom.
CellMesh grid_mesh(const std::vector<std::string>& rows) {
  const auto height = static_cast<std::uint32_t>(rows.size());
  const auto width = static_cast<std::uint32_t>(rows.front().size());
  std::vector<Vec2> vertices;
  for (std::uint32_t y = 0; y <= height; ++y)
    for (std::uint32_t x = 0; x <= width; ++x) vertices.emplace_back(x, y);
  const auto vertex = [width](std::uint32_t x, std::uint32_t y) { return y * (width + 1) + x; };
  std::vector<std::vector<std::uint32_t>> loops;
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x)
      if (rows[height - 1 - y][x] == '.')
        loops.push_back({vertex(x, y), vertex(x + 1, y), vertex(x + 1, y + 1), vertex(x, y + 1)});
  return mesh_from_polygons(std::move(vertices), std::move(loops));
}

std::vector<std::string> random_grid_rows(std::uint32_t width, std::uint32_t height, double obstacle_fraction,
                                          std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::string> rows(height, std::string(width, '.'));
  for (std::string& row : rows)
    for (char& c : row)
      if (rng.uniform() < obstacle_fraction) c = '#';
  return rows;
}

// City blocks of block×block obstacles separated by one-cell streets, with a
// share of the blocks left open as plazas and of the street cells blocked:
// mostly passages and crossroads, some dead ends, like a street network.
std::vector<std::string> city_grid_rows(std::uint32_t blocks, std::uint32_t block, std::uint64_t seed) {
  Rng rng(seed);
  const std::uint32_t size = blocks * (block + 1) + 1;
  std::vector<std::string> rows(size, std::string(size, '.'));
  for (std::uint32_t by = 0; by < blocks; ++by)
    for (std::uint32_t bx = 0; bx < blocks; ++bx) {
      if (rng.uniform() < 0.1) continue;  // a plaza
      for (std::uint32_t y = 0; y < block; ++y)
        for (std::uint32_t x = 0; x < block; ++x) rows[by * (block + 1) + 1 + y][bx * (block + 1) + 1 + x] = '#';
    }
  for (std::string& row : rows)
    for (char& c : row)
      if (c == '.' && rng.uniform() < 0.03) c = '#';  // a blocked street cell
  return rows;
}

// One crossroads (a regular polygon) with a rectangular dead-end arm on every edge.
CellMesh star_mesh(std::uint32_t arms) {
  std::vector<Vec2> vertices;
  for (std::uint32_t i = 0; i < arms; ++i) {
    const double angle = 2 * std::numbers::pi * i / arms;
    vertices.emplace_back(std::cos(angle), std::sin(angle));
  }
  std::vector<std::vector<std::uint32_t>> loops(1);
  for (std::uint32_t i = 0; i < arms; ++i) loops[0].push_back(i);
  for (std::uint32_t i = 0; i < arms; ++i) {
    const std::uint32_t j = (i + 1) % arms;
    const Vec2 edge = vertices[j] - vertices[i];
    const Vec2 outward = Vec2(edge.y(), -edge.x()).normalized() * 2.0;
    const auto far_i = static_cast<std::uint32_t>(vertices.size());
    vertices.push_back(vertices[i] + outward);
    vertices.push_back(vertices[j] + outward);
    loops.push_back({j, i, far_i, far_i + 1});
  }
  return mesh_from_polygons(std::move(vertices), std::move(loops));
}

}  // namespace throng::navmesh::test_meshes

namespace throng::navmesh {
namespace {

using test_meshes::grid_mesh;

TEST(Topology, KindOfArity) {
  EXPECT_EQ(kind_of_arity(0), CellKind::closed);
  EXPECT_EQ(kind_of_arity(1), CellKind::dead_end);
  EXPECT_EQ(kind_of_arity(2), CellKind::passage);
  EXPECT_EQ(kind_of_arity(3), CellKind::crossroads);
  EXPECT_EQ(kind_of_arity(12), CellKind::crossroads);
}

TEST(Topology, ChainOfCells) {
  const CellMesh mesh = grid_mesh({"....."});
  const Topology topology = build_topology(mesh);
  ASSERT_EQ(topology.arity.size(), 5u);
  EXPECT_EQ(topology.arity, (std::vector<std::uint32_t>{1, 2, 2, 2, 1}));
  EXPECT_EQ(topology.cell_portals[0].size(), 1u);
  EXPECT_EQ(topology.cell_portals[2].size(), 2u);
}

TEST(Topology, StarHasOneCrossroadsWithFiveDeadEnds) {
  const CellMesh mesh = test_meshes::star_mesh(5);
  ASSERT_EQ(mesh.cells.size(), 6u);
  ASSERT_EQ(mesh.portals.size(), 5u);
  const Topology topology = build_topology(mesh);
  EXPECT_EQ(topology.arity[0], 5u);
  EXPECT_EQ(kind_of_arity(topology.arity[0]), CellKind::crossroads);
  for (std::uint32_t c = 1; c < 6; ++c) EXPECT_EQ(kind_of_arity(topology.arity[c]), CellKind::dead_end);
}

// Against the grid picture itself: a cell's portals are its free 4-neighbours.
TEST(Topology, RandomGridsMatchTheirPicture) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto rows = test_meshes::random_grid_rows(12, 9, 0.3, seed);
    const CellMesh mesh = grid_mesh(rows);
    const Topology topology = build_topology(mesh);
    ASSERT_EQ(topology.cell_portals.size(), mesh.cells.size());
    std::uint32_t cell = 0;
    const auto h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
    const auto free_at = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < w && y < h &&
             rows[static_cast<std::size_t>(h - 1 - y)][static_cast<std::size_t>(x)] == '.';
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!free_at(x, y)) continue;
        const std::uint32_t expected = (free_at(x - 1, y) ? 1u : 0u) + (free_at(x + 1, y) ? 1u : 0u) +
                                       (free_at(x, y - 1) ? 1u : 0u) + (free_at(x, y + 1) ? 1u : 0u);
        EXPECT_EQ(topology.arity[cell], expected) << "seed " << seed << " cell " << cell;
        const auto& portals = topology.cell_portals[cell];
        EXPECT_EQ(portals.size(), expected);
        EXPECT_TRUE(std::is_sorted(portals.begin(), portals.end()));
        for (std::uint32_t p : portals)
          EXPECT_TRUE(mesh.portals[p].cells[0] == cell || mesh.portals[p].cells[1] == cell);
        ++cell;
      }
  }
}

// Two portals between the same cells count as one neighbour.
TEST(Topology, ArityCountsDistinctNeighbours) {
  CellMesh mesh = grid_mesh({"..."});
  Portal duplicate = mesh.portals[0];
  mesh.portals.push_back(duplicate);
  const Topology topology = build_topology(mesh);
  EXPECT_EQ(topology.cell_portals[0].size(), 2u);
  EXPECT_EQ(topology.arity[0], 1u);
  EXPECT_EQ(topology.arity[1], 2u);
}

TEST(Topology, RejectsPortalsToMissingCells) {
  CellMesh mesh = grid_mesh({".."});
  mesh.portals[0].cells[1] = 7;
  EXPECT_THROW(build_topology(mesh), std::invalid_argument);
}

}  // namespace
}  // namespace throng::navmesh
