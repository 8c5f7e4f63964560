// Stage 6b tests: the abstraction tree of L&D 2004 §3.2.
#include "throng/navmesh/abstraction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

// Defined in topology_test.cpp, linked into the same test executable.
namespace throng::navmesh::test_meshes {
CellMesh grid_mesh(const std::vector<std::string>& rows);
std::vector<std::string> random_grid_rows(std::uint32_t width, std::uint32_t height, double obstacle_fraction,
                                          std::uint64_t seed);
std::vector<std::string> city_grid_rows(std::uint32_t blocks, std::uint32_t block, std::uint64_t seed);
CellMesh star_mesh(std::uint32_t arms);
}  // namespace throng::navmesh::test_meshes

namespace throng::navmesh {
namespace {

using test_meshes::grid_mesh;
using Ids = std::vector<std::uint32_t>;
constexpr std::uint32_t kNone = AbstractNode::kNone;

// Connected components of the cell graph, as a component id per cell.
Ids cell_components(const CellMesh& mesh, const Topology& topology, std::uint32_t& count) {
  Ids component(mesh.cells.size(), kNone);
  count = 0;
  for (std::uint32_t start = 0; start < mesh.cells.size(); ++start) {
    if (component[start] != kNone) continue;
    std::deque<std::uint32_t> open{start};
    component[start] = count;
    while (!open.empty()) {
      const std::uint32_t c = open.front();
      open.pop_front();
      for (std::uint32_t p : topology.cell_portals[c])
        for (std::uint32_t other : mesh.portals[p].cells)
          if (component[other] == kNone) {
            component[other] = count;
            open.push_back(other);
          }
    }
    ++count;
  }
  return component;
}

// Leaves under every node, from the children lists alone.
std::vector<Ids> leaves_under(const AbstractionTree& tree) {
  std::vector<Ids> leaves(tree.nodes.size());
  for (std::uint32_t n = 0; n < tree.nodes.size(); ++n) {
    if (tree.nodes[n].children.empty()) leaves[n] = {n};
    for (std::uint32_t child : tree.nodes[n].children) {
      EXPECT_LT(child, n) << "children come before their parent";
      if (child >= n) continue;
      leaves[n].insert(leaves[n].end(), leaves[child].begin(), leaves[child].end());
    }
    std::sort(leaves[n].begin(), leaves[n].end());
  }
  return leaves;
}

// Leaves connected through portals with both sides in the set?
bool connected_inside(const CellMesh& mesh, const Topology& topology, const Ids& leaves) {
  std::vector<bool> inside(mesh.cells.size(), false), seen(mesh.cells.size(), false);
  for (std::uint32_t c : leaves) inside[c] = true;
  std::deque<std::uint32_t> open{leaves.front()};
  seen[leaves.front()] = true;
  std::size_t reached = 1;
  while (!open.empty()) {
    const std::uint32_t c = open.front();
    open.pop_front();
    for (std::uint32_t p : topology.cell_portals[c])
      for (std::uint32_t other : mesh.portals[p].cells)
        if (inside[other] && !seen[other]) {
          seen[other] = true;
          ++reached;
          open.push_back(other);
        }
  }
  return reached == leaves.size();
}

Ids expected_boundary(const CellMesh& mesh, const Topology& topology, const Ids& leaves) {
  std::vector<bool> inside(mesh.cells.size(), false);
  for (std::uint32_t c : leaves) inside[c] = true;
  Ids boundary;
  for (std::uint32_t c : leaves)
    for (std::uint32_t p : topology.cell_portals[c])
      if (inside[mesh.portals[p].cells[0]] != inside[mesh.portals[p].cells[1]]) boundary.push_back(p);
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  return boundary;
}

std::uint32_t distance_to_root(const AbstractionTree& tree, std::uint32_t node) {
  std::uint32_t steps = 0;
  while (tree.nodes[node].parent != kNone && steps <= tree.nodes.size()) {
    node = tree.nodes[node].parent;
    ++steps;
  }
  EXPECT_EQ(node, tree.root) << "walking up ends at the root";
  return steps;
}

// Everything the header promises about a tree, checked from first principles.
void expect_valid_tree(const CellMesh& mesh, const Topology& topology, const AbstractionTree& tree) {
  const auto cells = static_cast<std::uint32_t>(mesh.cells.size());
  ASSERT_EQ(tree.leaf_count, cells);
  ASSERT_LT(tree.root, tree.nodes.size());
  EXPECT_EQ(tree.nodes[tree.root].parent, kNone);
  EXPECT_EQ(tree.depth, tree.nodes[tree.root].height);
  std::uint32_t components = 0;
  cell_components(mesh, topology, components);
  // Binary merges take the cells down to one node per component; several
  // components add one joining root.
  EXPECT_EQ(tree.nodes.size(), 2 * cells - components + (components > 1 ? 1u : 0u));
  const std::vector<Ids> leaves = leaves_under(tree);
  EXPECT_EQ(leaves[tree.root].size(), cells);
  EXPECT_TRUE(std::adjacent_find(leaves[tree.root].begin(), leaves[tree.root].end()) == leaves[tree.root].end())
      << "every leaf under exactly one child";
  for (std::uint32_t n = 0; n < tree.nodes.size(); ++n) {
    const AbstractNode& node = tree.nodes[n];
    EXPECT_EQ(node.children.empty(), n < cells) << "nodes below leaf_count are the leaves";
    EXPECT_EQ(node.parent == kNone, n == tree.root) << "only the root lacks a parent: " << n;
    std::uint32_t height = 0;
    for (std::uint32_t child : node.children) {
      EXPECT_EQ(tree.nodes[child].parent, n);
      height = std::max(height, tree.nodes[child].height + 1);
    }
    EXPECT_NE(node.children.size(), 1u) << "an abstract node has two children or more";
    EXPECT_EQ(node.height, height) << "node " << n;
    EXPECT_EQ(node.boundary_portals, expected_boundary(mesh, topology, leaves[n])) << "node " << n;
    const bool joins_components = n == tree.root && components > 1;
    EXPECT_TRUE(joins_components || connected_inside(mesh, topology, leaves[n])) << "node " << n;
  }
  for (std::uint32_t c = 0; c < cells; ++c) distance_to_root(tree, c);
}

AbstractionTree build(const CellMesh& mesh) { return build_abstraction(mesh, build_topology(mesh)); }

TEST(Abstraction, ChainOfEightPassagesIsABalancedBinaryTree) {
  const CellMesh mesh = grid_mesh({"........"});
  const Topology topology = build_topology(mesh);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  EXPECT_EQ(tree.depth, 3u);
  EXPECT_EQ(tree.nodes.size(), 15u);
  for (std::uint32_t c = 0; c < 8; ++c) EXPECT_EQ(distance_to_root(tree, c), 3u) << "cell " << c;
  for (std::uint32_t n = 8; n < tree.nodes.size(); ++n) EXPECT_EQ(tree.nodes[n].children.size(), 2u);
}

// A chain whose ends open on crossroads stays one node, balanced inside.
TEST(Abstraction, CorridorBetweenTwoRoomsIsOneBalancedNode) {
  // clang-format off
  const CellMesh mesh = grid_mesh({"...#######...",
                                   ".............",
                                   "...#######..."});
  // clang-format on
  const Topology topology = build_topology(mesh);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  // The seven corridor cells, in the middle row, are cells 9..15.
  const std::vector<Ids> leaves = leaves_under(tree);
  const Ids corridor{9, 10, 11, 12, 13, 14, 15};
  for (std::uint32_t c : corridor) ASSERT_EQ(topology.arity[c], 2u);
  auto node = std::find(leaves.begin(), leaves.end(), corridor);
  ASSERT_NE(node, leaves.end()) << "the corridor is one abstract node";
  EXPECT_EQ(tree.nodes[static_cast<std::size_t>(node - leaves.begin())].height, 3u);  // ceil(log2 7)
}

TEST(Abstraction, RingCorridorCollapsesAsAChain) {
  const CellMesh mesh = grid_mesh({"...", ".#.", "..."});
  const Topology topology = build_topology(mesh);
  for (std::uint32_t arity : topology.arity) ASSERT_EQ(arity, 2u);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  EXPECT_EQ(tree.depth, 3u);
  for (std::uint32_t c = 0; c < 8; ++c) EXPECT_EQ(distance_to_root(tree, c), 3u);
}

// Collapsing the ring (cells 0–5, 7) leaves its crossroads 6 a passage in the
// middle of step 1: the tail's chain must not walk into it.
TEST(Abstraction, RingWithATailCollapsesInTwoPasses) {
  // clang-format off
  const CellMesh mesh = grid_mesh({"#.#",
                                   "#.#",
                                   "...",
                                   ".#.",
                                   "..."});
  // clang-format on
  const Topology topology = build_topology(mesh);
  ASSERT_EQ(topology.arity[6], 3u);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  const AbstractNode& root = tree.nodes[tree.root];
  ASSERT_EQ(root.children.size(), 2u);
  const std::vector<Ids> leaves = leaves_under(tree);
  // The second pass collapses the chain ring node – cell 6 – tail node, so
  // cell 6 hangs just below the root.
  EXPECT_EQ(leaves[root.children[0]].size() + leaves[root.children[1]].size(), 10u);
  EXPECT_LE(distance_to_root(tree, 6), 2u);
}

// Step 2: the dead ends merge into the crossroads one after the other.
TEST(Abstraction, StarMergesDeadEndsIntoTheCrossroads) {
  const CellMesh mesh = test_meshes::star_mesh(5);
  const Topology topology = build_topology(mesh);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  EXPECT_EQ(tree.depth, 5u);
  const std::vector<Ids> leaves = leaves_under(tree);
  for (std::uint32_t n = tree.leaf_count; n < tree.nodes.size(); ++n)
    EXPECT_TRUE(std::binary_search(leaves[n].begin(), leaves[n].end(), 0u)) << "node " << n << " holds the centre";
}

TEST(Abstraction, DisconnectedComponentsJoinUnderOneRoot) {
  // clang-format off
  const CellMesh mesh = grid_mesh({"..#...",
                                   "..#...",
                                   "..#.#."});
  // clang-format on
  const Topology topology = build_topology(mesh);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  const AbstractNode& root = tree.nodes[tree.root];
  ASSERT_EQ(root.children.size(), 2u);
  EXPECT_TRUE(root.boundary_portals.empty());
  const std::vector<Ids> leaves = leaves_under(tree);
  std::uint32_t count = 0;
  const Ids component = cell_components(mesh, topology, count);
  ASSERT_EQ(count, 2u);
  for (std::uint32_t child : root.children) {
    EXPECT_TRUE(tree.nodes[child].boundary_portals.empty()) << "each component ends closed";
    for (std::uint32_t c : leaves[child]) EXPECT_EQ(component[c], component[leaves[child].front()]);
  }
  EXPECT_EQ(leaves[root.children[0]].size() + leaves[root.children[1]].size(), mesh.cells.size());
}

TEST(Abstraction, SingleCellAndEmptyMesh) {
  const AbstractionTree one = build(grid_mesh({"."}));
  EXPECT_EQ(one.root, 0u);
  EXPECT_EQ(one.depth, 0u);
  const AbstractionTree empty = build_abstraction(CellMesh{}, Topology{});
  EXPECT_EQ(empty.root, kNone);
  EXPECT_TRUE(empty.nodes.empty());
}

// Realistic mixes of dead ends, passages and crossroads, several components,
// abstract nodes sharing several portals.
TEST(Abstraction, RandomGridsGiveValidTrees) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const double fraction = 0.05 * static_cast<double>(seed % 6);
    const CellMesh mesh = grid_mesh(test_meshes::random_grid_rows(16, 11, fraction, seed));
    const Topology topology = build_topology(mesh);
    const AbstractionTree tree = build_abstraction(mesh, topology);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_valid_tree(mesh, topology, tree);
  }
}

TEST(Abstraction, CityGridGivesAValidShallowTree) {
  const CellMesh mesh = grid_mesh(test_meshes::city_grid_rows(8, 4, 3));
  const Topology topology = build_topology(mesh);
  const AbstractionTree tree = build_abstraction(mesh, topology);
  expect_valid_tree(mesh, topology, tree);
  EXPECT_LT(tree.depth, 4 * static_cast<std::uint32_t>(std::log2(mesh.cells.size()))) << "no degenerate spine";
}

TEST(Abstraction, Deterministic) {
  const CellMesh mesh = grid_mesh(test_meshes::random_grid_rows(20, 20, 0.2, 99));
  const AbstractionTree a = build(mesh), b = build(mesh);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.root, b.root);
  for (std::size_t n = 0; n < a.nodes.size(); ++n) {
    EXPECT_EQ(a.nodes[n].children, b.nodes[n].children);
    EXPECT_EQ(a.nodes[n].parent, b.nodes[n].parent);
    EXPECT_EQ(a.nodes[n].boundary_portals, b.nodes[n].boundary_portals);
  }
}

}  // namespace
}  // namespace throng::navmesh
