// Stage 7 tests: the roadmap of L&D 2004 §3.3 and its abstraction.
#include "throng/navmesh/roadmap.hpp"
#include "throng/core/timer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <utility>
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
constexpr double kTolerance = 1e-9;

struct Baked {
  CellMesh mesh;
  Topology topology;
  AbstractionTree tree;
  Roadmap roadmap;
};

// No cap on the size of the nodes that store paths, unless a test asks.
constexpr int kUnlimitedBoundary = 1 << 30;

BakeParams params_with(int keys, double radius, int max_boundary_keys = kUnlimitedBoundary) {
  BakeParams params;
  params.key_points = keys;
  params.agent_radius = radius;
  params.max_node_boundary_keys = max_boundary_keys;
  return params;
}

Baked bake(CellMesh mesh, int keys = 1, double radius = 0.25, int max_boundary_keys = kUnlimitedBoundary) {
  Baked baked{std::move(mesh), {}, {}, {}};
  baked.topology = build_topology(baked.mesh);
  baked.tree = build_abstraction(baked.mesh, baked.topology);
  baked.roadmap = build_roadmap(baked.mesh, baked.tree, params_with(keys, radius, max_boundary_keys));
  return baked;
}

std::uint32_t node_of_path(const Roadmap& roadmap, std::uint32_t path) {
  const auto& first = roadmap.node_first_path;
  return static_cast<std::uint32_t>(std::upper_bound(first.begin(), first.end(), path) - first.begin() - 1);
}

const Vec2& key_position(const Roadmap& roadmap, std::uint32_t key) { return roadmap.key_points[key].position; }

// A stored path as the polyline of its leaves' straight segments, walked
// from -> to (or to -> from). Counts the joints where a part does not start
// where the previous one ended.
struct Expansion {
  std::vector<Vec2> points;
  int breaks = 0;
};

void expand(const Roadmap& roadmap, std::uint32_t index, bool reversed, Expansion& out) {
  const RoadmapPath& path = roadmap.paths[index];
  if (path.part_count == 0) {
    const Vec2& start = key_position(roadmap, reversed ? path.to : path.from);
    const Vec2& end = key_position(roadmap, reversed ? path.from : path.to);
    if (out.points.empty())
      out.points.push_back(start);
    else if (out.points.back() != start)
      ++out.breaks;
    out.points.push_back(end);
    return;
  }
  for (std::uint32_t i = 0; i < path.part_count; ++i) {
    const PathRef& part = roadmap.parts[path.first_part + (reversed ? path.part_count - 1 - i : i)];
    expand(roadmap, part.path, part.reversed != reversed, out);
  }
}

double polyline_length(const std::vector<Vec2>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

std::vector<Ids> leaves_under(const AbstractionTree& tree) {
  std::vector<Ids> leaves(tree.nodes.size());
  for (std::uint32_t n = 0; n < tree.nodes.size(); ++n) {
    if (tree.nodes[n].children.empty()) leaves[n] = {n};
    for (std::uint32_t child : tree.nodes[n].children)
      leaves[n].insert(leaves[n].end(), leaves[child].begin(), leaves[child].end());
  }
  return leaves;
}

// Shortest distances from one key point over the leaf-level roadmap of the
// given cells only: the independent reference for an abstract node's paths.
std::vector<double> leaf_level_distances(const Baked& baked, const Ids& cells, std::uint32_t source) {
  const Roadmap& roadmap = baked.roadmap;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> arcs(roadmap.key_points.size());
  for (std::uint32_t c : cells)
    for (std::uint32_t i = roadmap.node_first_path[c]; i < roadmap.node_first_path[c + 1]; ++i) {
      const RoadmapPath& path = roadmap.paths[i];
      arcs[path.from].push_back({path.to, path.length});
      arcs[path.to].push_back({path.from, path.length});
    }
  std::vector<double> distance(roadmap.key_points.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance[source] = 0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > distance[v]) continue;
    for (const auto& [to, length] : arcs[v])
      if (d + length < distance[to]) {
        distance[to] = d + length;
        open.push({distance[to], to});
      }
  }
  return distance;
}

void expect_ranges_and_references(const Baked& baked) {
  const Roadmap& roadmap = baked.roadmap;
  const AbstractionTree& tree = baked.tree;
  ASSERT_EQ(roadmap.node_first_path.size(), tree.nodes.size() + 1);
  EXPECT_EQ(roadmap.node_first_path.front(), 0u);
  EXPECT_EQ(roadmap.node_first_path.back(), roadmap.paths.size());
  EXPECT_TRUE(std::is_sorted(roadmap.node_first_path.begin(), roadmap.node_first_path.end()));
  for (std::uint32_t i = 0; i < roadmap.paths.size(); ++i) {
    const RoadmapPath& path = roadmap.paths[i];
    const std::uint32_t node = node_of_path(roadmap, i);
    EXPECT_LT(path.from, path.to);
    EXPECT_NE(roadmap.key_points[path.from].portal, roadmap.key_points[path.to].portal);
    const Ids& children = tree.nodes[node].children;
    EXPECT_EQ(path.part_count == 0, children.empty()) << "parts exactly for abstract nodes";
    for (std::uint32_t j = 0; j < path.part_count; ++j) {
      const PathRef& part = roadmap.parts[path.first_part + j];
      EXPECT_NE(std::find(children.begin(), children.end(), part.node), children.end()) << "parts are children's";
      EXPECT_EQ(node_of_path(roadmap, part.path), part.node);
    }
  }
}

// Every abstract path expands into a continuous polyline of leaf segments
// from its `from` key point to its `to` key point, as long as stored, and is
// the shortest inside its node; a pair without a path has none.
void expect_abstract_paths_are_shortest(const Baked& baked) {
  const Roadmap& roadmap = baked.roadmap;
  const AbstractionTree& tree = baked.tree;
  const std::uint32_t k = roadmap.keys_per_portal;
  const std::vector<Ids> leaves = leaves_under(tree);
  std::size_t checked = 0;
  for (std::uint32_t n = tree.leaf_count; n < tree.nodes.size(); ++n) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> stored;
    for (std::uint32_t i = roadmap.node_first_path[n]; i < roadmap.node_first_path[n + 1]; ++i) {
      const RoadmapPath& path = roadmap.paths[i];
      stored[{path.from, path.to}] = i;
      Expansion expansion;
      expand(roadmap, i, false, expansion);
      EXPECT_EQ(expansion.breaks, 0) << "node " << n << " path " << i;
      ASSERT_GE(expansion.points.size(), 2u);
      EXPECT_EQ(expansion.points.front(), key_position(roadmap, path.from));
      EXPECT_EQ(expansion.points.back(), key_position(roadmap, path.to));
      EXPECT_NEAR(polyline_length(expansion.points), path.length, kTolerance);
    }
    Ids keys;
    for (std::uint32_t p : tree.nodes[n].boundary_portals)
      for (std::uint32_t key = p * k; key < p * k + k; ++key) keys.push_back(key);
    for (std::uint32_t s : keys) {
      const std::vector<double> distance = leaf_level_distances(baked, leaves[n], s);
      for (std::uint32_t t : keys) {
        if (t <= s || t / k == s / k) continue;
        const auto found = stored.find({s, t});
        const bool reachable = distance[t] < std::numeric_limits<double>::infinity();
        ASSERT_EQ(found != stored.end(), reachable) << "node " << n << " keys " << s << "-" << t;
        if (!reachable) continue;
        EXPECT_NEAR(roadmap.paths[found->second].length, distance[t], kTolerance) << "node " << n;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0u);
}

TEST(Roadmap, KeyPointsLieOnTheirPortalsClearOfTheEnds) {
  const double radius = 0.25;
  for (int k = 1; k <= 4; ++k) {
    for (const CellMesh& mesh : {grid_mesh(test_meshes::random_grid_rows(10, 8, 0.2, 5)), test_meshes::star_mesh(5)}) {
      const Roadmap roadmap = bake(mesh, k, radius).roadmap;
      ASSERT_EQ(roadmap.keys_per_portal, static_cast<std::uint32_t>(k));
      ASSERT_EQ(roadmap.key_points.size(), mesh.portals.size() * static_cast<std::size_t>(k));
      for (std::uint32_t key = 0; key < roadmap.key_points.size(); ++key) {
        const KeyPoint& point = roadmap.key_points[key];
        ASSERT_EQ(point.portal, key / static_cast<std::uint32_t>(k));
        const Vec2& a = mesh.vertices[mesh.portals[point.portal].a];
        const Vec2& b = mesh.vertices[mesh.portals[point.portal].b];
        const Vec2 along = (b - a).normalized();
        EXPECT_NEAR(cross(along, point.position - a), 0.0, kTolerance) << "on the portal's line";
        EXPECT_GE((point.position - a).dot(along), radius - kTolerance);
        EXPECT_GE((b - point.position).dot(along), radius - kTolerance);
      }
    }
  }
}

TEST(Roadmap, KeyPointsSpreadEvenlyBetweenTheClearances) {
  const Roadmap roadmap = bake(grid_mesh({".."}), 3, 0.25).roadmap;
  ASSERT_EQ(roadmap.key_points.size(), 3u);
  EXPECT_NEAR(roadmap.key_points[0].position.y(), 0.25, kTolerance);
  EXPECT_NEAR(roadmap.key_points[1].position.y(), 0.5, kTolerance);
  EXPECT_NEAR(roadmap.key_points[2].position.y(), 0.75, kTolerance);
  for (const KeyPoint& point : roadmap.key_points) EXPECT_NEAR(point.position.x(), 1.0, kTolerance);
}

TEST(Roadmap, NarrowPortalsGetAllKeysAtTheMiddle) {
  const Baked baked = bake(grid_mesh({"...", ".#."}), 3, 0.6);  // portals 1 m wide, agent 1.2 m
  for (const KeyPoint& point : baked.roadmap.key_points) {
    const Portal& portal = baked.mesh.portals[point.portal];
    const Vec2 middle = (baked.mesh.vertices[portal.a] + baked.mesh.vertices[portal.b]) / 2;
    EXPECT_NEAR((point.position - middle).norm(), 0.0, kTolerance);
  }
}

TEST(Roadmap, CellsJoinEveryPairOfKeyPointsOnDifferentPortals) {
  for (int k = 1; k <= 3; ++k) {
    const Baked baked = bake(grid_mesh(test_meshes::random_grid_rows(9, 7, 0.25, 11)), k);
    const Roadmap& roadmap = baked.roadmap;
    const auto kk = static_cast<std::size_t>(k * k);
    for (std::uint32_t c = 0; c < baked.tree.leaf_count; ++c) {
      const Ids& portals = baked.topology.cell_portals[c];
      const std::size_t n = portals.size();
      ASSERT_EQ(roadmap.node_first_path[c + 1] - roadmap.node_first_path[c], n * (n - 1) * kk / 2) << "cell " << c;
      for (std::uint32_t i = roadmap.node_first_path[c]; i < roadmap.node_first_path[c + 1]; ++i) {
        const RoadmapPath& path = roadmap.paths[i];
        EXPECT_EQ(path.part_count, 0u);
        for (std::uint32_t key : {path.from, path.to})
          EXPECT_TRUE(std::binary_search(portals.begin(), portals.end(), roadmap.key_points[key].portal));
        EXPECT_NEAR(path.length, (key_position(roadmap, path.to) - key_position(roadmap, path.from)).norm(),
                    kTolerance);
      }
    }
    expect_ranges_and_references(baked);
  }
}

// The seven corridor cells x = 3..9 of the middle row: one abstract path
// from the portal at x = 3 to the one at x = 10, straight, 7 m.
TEST(Roadmap, CorridorNodeHasOneStraightPath) {
  // clang-format off
  const Baked baked = bake(grid_mesh({"...#######...",
                                      ".............",
                                      "...#######..."}));
  // clang-format on
  const std::vector<Ids> leaves = leaves_under(baked.tree);
  std::uint32_t corridor = AbstractNode::kNone;
  for (std::uint32_t n = baked.tree.leaf_count; n < baked.tree.nodes.size(); ++n) {
    Ids sorted = leaves[n];
    std::sort(sorted.begin(), sorted.end());
    if (sorted == Ids{9, 10, 11, 12, 13, 14, 15}) corridor = n;
  }
  ASSERT_NE(corridor, AbstractNode::kNone);
  const Roadmap& roadmap = baked.roadmap;
  ASSERT_EQ(roadmap.node_first_path[corridor + 1] - roadmap.node_first_path[corridor], 1u);
  const RoadmapPath& path = roadmap.paths[roadmap.node_first_path[corridor]];
  EXPECT_NEAR(path.length, 7.0, kTolerance);
  Expansion expansion;
  expand(roadmap, roadmap.node_first_path[corridor], false, expansion);
  EXPECT_EQ(expansion.points.size(), 8u);
  EXPECT_EQ(expansion.breaks, 0);
}

TEST(Roadmap, AbstractPathsAreContinuousShortestReferencePaths) {
  std::vector<CellMesh> meshes;
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    meshes.push_back(grid_mesh(test_meshes::random_grid_rows(12, 9, 0.05 * static_cast<double>(seed), seed)));
  meshes.push_back(grid_mesh(test_meshes::city_grid_rows(4, 3, 7)));
  meshes.push_back(grid_mesh({"...", ".#.", "..."}));
  meshes.push_back(grid_mesh({"..#...", "..#...", "..#.#."}));
  meshes.push_back(test_meshes::star_mesh(5));
  for (int k = 1; k <= 3; ++k)
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      SCOPED_TRACE("mesh " + std::to_string(m) + " k " + std::to_string(k));
      const Baked baked = bake(meshes[m], k);
      expect_ranges_and_references(baked);
      expect_abstract_paths_are_shortest(baked);
    }
}

TEST(Roadmap, LargeNodesAndTheirAncestorsStoreNoPaths) {
  const CellMesh mesh = grid_mesh(test_meshes::random_grid_rows(14, 12, 0.15, 5));
  const int cap = 6;
  const Baked capped = bake(mesh, 1, 0.25, cap), full = bake(mesh, 1, 0.25);
  const auto& tree = capped.tree;
  ASSERT_EQ(capped.roadmap.node_has_paths.size(), tree.nodes.size());
  std::size_t without = 0;
  for (std::uint32_t n = 0; n < tree.nodes.size(); ++n) {
    const auto& node = tree.nodes[n];
    const std::uint32_t stored = capped.roadmap.node_first_path[n + 1] - capped.roadmap.node_first_path[n];
    if (node.children.empty()) {
      EXPECT_EQ(capped.roadmap.node_has_paths[n], 1) << "cells always keep their straight paths";
      continue;
    }
    bool child_without = false;
    for (std::uint32_t c : node.children) child_without |= capped.roadmap.node_has_paths[c] == 0;
    const bool expected = node.boundary_portals.size() <= static_cast<std::size_t>(cap) && !child_without;
    EXPECT_EQ(capped.roadmap.node_has_paths[n] == 1, expected) << "node " << n;
    if (!expected) {
      EXPECT_EQ(stored, 0u) << "node " << n;
      ++without;
    } else {
      // Nodes under the cap keep exactly the paths of the uncapped roadmap.
      EXPECT_EQ(stored, full.roadmap.node_first_path[n + 1] - full.roadmap.node_first_path[n]) << "node " << n;
    }
  }
  EXPECT_GT(without, 0u) << "the cap should bite on this mesh";
  EXPECT_LT(capped.roadmap.paths.size(), full.roadmap.paths.size());
}

TEST(Roadmap, MemoryGrowsWithKeyPoints) {
  const CellMesh mesh = grid_mesh(test_meshes::random_grid_rows(12, 12, 0.2, 3));
  std::size_t previous = 0;
  for (int k = 1; k <= 3; ++k) {
    const Roadmap roadmap = bake(mesh, k).roadmap;
    const std::size_t bytes = roadmap.memory_bytes();
    EXPECT_GT(bytes, previous) << "k " << k;
    EXPECT_GE(bytes, roadmap.paths.size() * sizeof(RoadmapPath) + roadmap.parts.size() * sizeof(PathRef));
    previous = bytes;
  }
}

TEST(Roadmap, Deterministic) {
  const CellMesh mesh = grid_mesh(test_meshes::random_grid_rows(15, 15, 0.15, 42));
  const Roadmap a = bake(mesh, 2).roadmap, b = bake(mesh, 2).roadmap;
  ASSERT_EQ(a.paths.size(), b.paths.size());
  ASSERT_EQ(a.parts.size(), b.parts.size());
  EXPECT_EQ(a.node_first_path, b.node_first_path);
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    EXPECT_EQ(a.paths[i].from, b.paths[i].from);
    EXPECT_EQ(a.paths[i].to, b.paths[i].to);
    EXPECT_EQ(a.paths[i].length, b.paths[i].length);
    EXPECT_EQ(a.paths[i].first_part, b.paths[i].first_part);
  }
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    EXPECT_EQ(a.parts[i].path, b.parts[i].path);
    EXPECT_EQ(a.parts[i].reversed, b.parts[i].reversed);
  }
}

TEST(Roadmap, RejectsBadParameters) {
  const Baked baked = bake(grid_mesh({".."}));
  EXPECT_ANY_THROW(build_roadmap(baked.mesh, baked.tree, params_with(0, 0.25)));
}

// Performance guard on city-sized inputs (~10–20K cells). The target is well
// under 2 s for tree + roadmap; the bound here is loose so a loaded machine
// does not fail it, the printed figures are what to watch. (An open grid of
// unit squares is left out: step 4's add favours one growing node peeling
// the grid layer by layer, depth ~1.5·sqrt(cells); real open areas arrive
// as a few large convex cells instead.)
TEST(Roadmap, LargeSyntheticMeshesBakeQuickly) {
  struct Case {
    const char* name;
    std::vector<std::string> rows;
  };
  const std::vector<Case> cases{{"city 40x40 blocks", test_meshes::city_grid_rows(40, 4, 1)},
                                {"random 150x130 25%", test_meshes::random_grid_rows(150, 130, 0.25, 2)}};
  for (const Case& c : cases) {
    const CellMesh mesh = grid_mesh(c.rows);
    Stopwatch watch;
    const Topology topology = build_topology(mesh);
    const double topology_s = watch.seconds();
    watch.restart();
    const AbstractionTree tree = build_abstraction(mesh, topology);
    const double tree_s = watch.seconds();
    for (int k = 1; k <= 2; ++k) {
      watch.restart();
      const Roadmap roadmap = build_roadmap(mesh, tree, params_with(k, 0.25));
      const double roadmap_s = watch.seconds();
      std::printf(
          "[ perf ] %-20s k=%d cells %zu portals %zu nodes %zu depth %u | topology %.3f s tree %.3f s "
          "roadmap %.3f s | paths %zu parts %zu %.1f MB\n",
          c.name, k, mesh.cells.size(), mesh.portals.size(), tree.nodes.size(), tree.depth, topology_s, tree_s,
          roadmap_s, roadmap.paths.size(), roadmap.parts.size(), static_cast<double>(roadmap.memory_bytes()) / 1e6);
      EXPECT_EQ(roadmap.node_first_path.back(), roadmap.paths.size());
      EXPECT_LT(tree_s + roadmap_s, 20.0) << c.name;
    }
    ASSERT_NE(tree.root, AbstractNode::kNone);
    EXPECT_EQ(tree.nodes[tree.root].parent, AbstractNode::kNone);
  }
}

}  // namespace
}  // namespace throng::navmesh
