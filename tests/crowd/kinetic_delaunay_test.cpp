#include "throng/crowd/kinetic_delaunay.hpp"
#include "throng/core/rng.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

namespace throng::crowd {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;
using EdgeSet = std::set<Edge>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const NeighbourQuery kEverything{std::numeric_limits<std::size_t>::max(), kInf};

struct Crowd {
  std::vector<double> x, y;
  std::size_t size() const { return x.size(); }
  void add(double px, double py) {
    x.push_back(px);
    y.push_back(py);
  }
};

Crowd random_crowd(std::uint64_t seed, std::size_t n, double side) {
  Rng rng(seed);
  Crowd crowd;
  for (std::size_t i = 0; i < n; ++i) crowd.add(rng.uniform(0, side), rng.uniform(0, side));
  return crowd;
}

Crowd grid_crowd(std::size_t columns, std::size_t rows, double spacing) {
  Crowd crowd;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c)
      crowd.add(static_cast<double>(c) * spacing, static_cast<double>(r) * spacing);
  return crowd;
}

void jiggle(Crowd& crowd, Rng& rng, double step) {
  for (std::size_t i = 0; i < crowd.size(); ++i) {
    crowd.x[i] += rng.uniform(-step, step);
    crowd.y[i] += rng.uniform(-step, step);
  }
}

NeighbourLists lists_of(const KineticDelaunay& graph, std::size_t rings, const NeighbourQuery& query = kEverything) {
  NeighbourLists lists;
  graph.neighbours(rings, query, lists);
  return lists;
}

// The 1-ring as undirected slot pairs.
EdgeSet edges_of(const KineticDelaunay& graph) {
  const NeighbourLists lists = lists_of(graph, 1);
  EdgeSet edges;
  for (std::uint32_t i = 0; i < lists.agent_count(); ++i)
    for (const std::uint32_t j : lists.of(i)) edges.emplace(std::min(i, j), std::max(i, j));
  return edges;
}

// The same points triangulated from scratch by CGAL.
EdgeSet fresh_edges(const Crowd& crowd) {
  KineticDelaunay fresh;
  fresh.update(crowd.x, crowd.y);
  fresh.invalidate();
  fresh.update(crowd.x, crowd.y);
  EXPECT_EQ(fresh.stats().rebuilds, 2u);
  return edges_of(fresh);
}

double distance(const Crowd& crowd, std::uint32_t i, std::uint32_t j) {
  return std::hypot(crowd.x[i] - crowd.x[j], crowd.y[i] - crowd.y[j]);
}

void expect_well_formed(const Crowd& crowd, const NeighbourLists& lists, const NeighbourQuery& query) {
  ASSERT_EQ(lists.agent_count(), crowd.size());
  for (std::uint32_t i = 0; i < crowd.size(); ++i) {
    const auto list = lists.of(i);
    EXPECT_LE(list.size(), query.max_neighbours);
    for (std::size_t k = 0; k < list.size(); ++k) {
      EXPECT_NE(list[k], i);
      EXPECT_LE(distance(crowd, i, list[k]), query.max_distance + 1e-12);
      if (k == 0) continue;
      const double before = distance(crowd, i, list[k - 1]), here = distance(crowd, i, list[k]);
      EXPECT_TRUE(before < here || (before == here && list[k - 1] < list[k])) << "agent " << i << " entry " << k;
    }
  }
}

TEST(KineticDelaunay, EmptyCrowdHasNoEdges) {
  KineticDelaunay graph;
  const Crowd crowd;
  graph.update(crowd.x, crowd.y);
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.edge_count(), 0u);
  EXPECT_TRUE(graph.is_delaunay());
  const NeighbourLists lists = lists_of(graph, 2);
  EXPECT_EQ(lists.offsets.size(), 1u);
  EXPECT_TRUE(lists.slots.empty());
}

TEST(KineticDelaunay, OneAndTwoAgents) {
  KineticDelaunay graph;
  Crowd crowd;
  crowd.add(1, 2);
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.edge_count(), 0u);
  EXPECT_TRUE(graph.is_delaunay());
  EXPECT_TRUE(lists_of(graph, 1).of(0).empty());

  crowd.add(3, 2);
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.edge_count(), 1u);
  EXPECT_EQ(graph.stats().rebuilds, 2u);  // the count changed
  const NeighbourLists lists = lists_of(graph, 1);
  ASSERT_EQ(lists.of(0).size(), 1u);
  EXPECT_EQ(lists.of(0)[0], 1u);
  ASSERT_EQ(lists.of(1).size(), 1u);
  EXPECT_EQ(lists.of(1)[0], 0u);
}

TEST(KineticDelaunay, ThreeCollinearAgentsFormAPath) {
  KineticDelaunay graph;
  Crowd crowd;
  crowd.add(0, 0);
  crowd.add(1, 1);
  crowd.add(2, 2);
  for (int step = 0; step < 5; ++step) {
    graph.update(crowd.x, crowd.y);
    EXPECT_TRUE(graph.is_delaunay());
    EXPECT_EQ(graph.edge_count(), 2u);
    EXPECT_EQ(edges_of(graph), (EdgeSet{{0, 1}, {1, 2}}));
    const NeighbourLists two = lists_of(graph, 2);
    EXPECT_EQ(std::vector<std::uint32_t>(two.of(0).begin(), two.of(0).end()), (std::vector<std::uint32_t>{1, 2}));
    for (std::size_t i = 0; i < 3; ++i) crowd.x[i] = crowd.y[i] += 0.25;  // slide along the line
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);
  EXPECT_EQ(graph.stats().repairs, 4u);
}

TEST(KineticDelaunay, SmallRandomStepsStayDelaunayAndMatchCgal) {
  Crowd crowd = random_crowd(1, 600, 30.0);
  Rng rng(2);
  KineticDelaunay graph;
  for (int step = 0; step < 60; ++step) {
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay()) << "step " << step;
    ASSERT_EQ(edges_of(graph), fresh_edges(crowd)) << "step " << step;
    jiggle(crowd, rng, 0.15);
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);
  EXPECT_EQ(graph.stats().repairs, 59u);
  EXPECT_GT(graph.stats().flips, 100u);
}

TEST(KineticDelaunay, LargeJumpsThatFoldTrianglesStillGiveDelaunay) {
  Crowd crowd = random_crowd(3, 400, 20.0);  // about 1 m apart
  Rng rng(4);
  KineticDelaunay graph;
  for (int step = 0; step < 30; ++step) {
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay()) << "step " << step;
    ASSERT_EQ(edges_of(graph), fresh_edges(crowd)) << "step " << step;
    jiggle(crowd, rng, 1.5);
  }
  EXPECT_GT(graph.stats().deferred_moves, 0u);
  EXPECT_EQ(graph.stats().rebuilds + graph.stats().repairs, 30u);
}

TEST(KineticDelaunay, RegularGridIsDelaunayWhileCocircularAndAfterMoving) {
  Crowd crowd = grid_crowd(20, 15, 1.2);
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  ASSERT_TRUE(graph.is_delaunay());
  // Every triangulation of the grid has 3n - 3 - h edges (h = 66 hull points).
  EXPECT_EQ(graph.edge_count(), 3u * 300 - 3 - 66);
  for (int step = 0; step < 5; ++step) {  // a rigid translation keeps every square cocircular
    for (std::size_t i = 0; i < crowd.size(); ++i) crowd.x[i] += 0.125;
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay());
    EXPECT_EQ(graph.edge_count(), 3u * 300 - 3 - 66);
  }
  Rng rng(5);
  for (int step = 0; step < 20; ++step) {
    jiggle(crowd, rng, 0.1);
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay()) << "step " << step;
    ASSERT_EQ(edges_of(graph), fresh_edges(crowd)) << "step " << step;
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);
  EXPECT_GT(graph.stats().flips, 0u);
}

// A unit grid whose coordinates are moved by a few ulps: every square is
// nearly cocircular, so the floating-point incircle is often wrong and only
// the exact fallback decides. The points are in general position, so the
// Delaunay triangulation is unique and must equal CGAL's.
void nudge_by_ulps(Crowd& crowd, const Crowd& grid, Rng& rng) {
  const auto nudge = [&](double v) {
    const double toward = rng.uniform() < 0.5 ? -kInf : kInf;
    for (auto ulps = rng.below(4); ulps > 0; --ulps) v = std::nextafter(v, toward);
    return v;
  };
  for (std::size_t i = 0; i < crowd.size(); ++i) {
    crowd.x[i] = nudge(grid.x[i]);
    crowd.y[i] = nudge(grid.y[i]);
  }
}

TEST(KineticDelaunay, NearlyCocircularPointsNeedTheExactFallback) {
  const Crowd grid = grid_crowd(15, 15, 1.0);
  Crowd crowd = grid;
  Rng rng(14);
  KineticDelaunay graph;
  for (int step = 0; step < 10; ++step) {
    nudge_by_ulps(crowd, grid, rng);
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay()) << "step " << step;
    ASSERT_EQ(edges_of(graph), fresh_edges(crowd)) << "step " << step;
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);
  EXPECT_GT(graph.stats().flips, 0u);
}

TEST(KineticDelaunay, AgentsAtTheSamePointShareTheirVertex) {
  Crowd crowd = random_crowd(6, 50, 10.0);
  crowd.add(crowd.x[7], crowd.y[7]);  // slot 50 duplicates slot 7
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  ASSERT_TRUE(graph.is_delaunay());
  NeighbourLists lists = lists_of(graph, 1);
  ASSERT_FALSE(lists.of(7).empty());
  EXPECT_EQ(lists.of(7)[0], 50u);  // at distance 0
  EXPECT_EQ(lists.of(50)[0], 7u);
  std::vector<std::uint32_t> of7(lists.of(7).begin() + 1, lists.of(7).end());
  std::vector<std::uint32_t> of50(lists.of(50).begin() + 1, lists.of(50).end());
  EXPECT_EQ(of7, of50);

  Rng rng(7);
  for (int step = 0; step < 3; ++step) {  // moving together: the repair serves it
    jiggle(crowd, rng, 0.1);
    crowd.x[50] = crowd.x[7];
    crowd.y[50] = crowd.y[7];
    graph.update(crowd.x, crowd.y);
    ASSERT_TRUE(graph.is_delaunay());
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);

  crowd.x[50] += 0.3;  // they part: rebuilt
  graph.update(crowd.x, crowd.y);
  EXPECT_TRUE(graph.is_delaunay());
  EXPECT_EQ(graph.stats().rebuilds, 2u);
  EXPECT_EQ(edges_of(graph), fresh_edges(crowd));

  crowd.x[3] = crowd.x[4];  // a distinct agent lands exactly on another
  crowd.y[3] = crowd.y[4];
  graph.update(crowd.x, crowd.y);
  EXPECT_TRUE(graph.is_delaunay());
  EXPECT_EQ(graph.stats().rebuilds, 3u);  // the repair gets stuck short of the other vertex
  lists = lists_of(graph, 1);
  ASSERT_FALSE(lists.of(3).empty());
  EXPECT_EQ(lists.of(3)[0], 4u);
  EXPECT_EQ(edges_of(graph), fresh_edges(crowd));
}

TEST(KineticDelaunay, NonFinitePositionsAreLeftOut) {
  Crowd crowd = random_crowd(8, 200, 15.0);
  const std::vector<std::uint32_t> lost = {0, 17, 99, 199};
  crowd.x[0] = kNaN;
  crowd.y[17] = kInf;
  crowd.x[99] = -kInf;
  crowd.y[199] = kNaN;
  Crowd finite;
  std::vector<std::uint32_t> slot_of;  // finite index -> slot
  for (std::uint32_t i = 0; i < crowd.size(); ++i) {
    if (std::find(lost.begin(), lost.end(), i) != lost.end()) continue;
    finite.add(crowd.x[i], crowd.y[i]);
    slot_of.push_back(i);
  }
  KineticDelaunay graph, reference;
  Rng rng(9);
  for (int step = 0; step < 10; ++step) {
    graph.update(crowd.x, crowd.y);
    reference.update(finite.x, finite.y);
    ASSERT_TRUE(graph.is_delaunay());
    const NeighbourLists lists = lists_of(graph, 2);
    ASSERT_EQ(lists.offsets.size(), crowd.size() + 1);
    for (const std::uint32_t i : lost) EXPECT_TRUE(lists.of(i).empty());
    EdgeSet expected;
    for (const auto& [a, b] : edges_of(reference)) expected.emplace(slot_of[a], slot_of[b]);
    ASSERT_EQ(edges_of(graph), expected);
    for (std::size_t k = 0; k < finite.size(); ++k) {
      const double dx = rng.uniform(-0.1, 0.1), dy = rng.uniform(-0.1, 0.1);
      finite.x[k] += dx;
      finite.y[k] += dy;
      crowd.x[slot_of[k]] += dx;
      crowd.y[slot_of[k]] += dy;
    }
  }
  EXPECT_EQ(graph.stats().rebuilds, 1u);

  crowd.x[0] = 3.0;  // back among the finite: rebuilt with it
  crowd.y[0] = 4.0;
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().rebuilds, 2u);
  EXPECT_FALSE(lists_of(graph, 1).of(0).empty());
}

TEST(KineticDelaunay, LeavingTheFrameOrChangingTheCountRebuilds) {
  Crowd crowd = random_crowd(10, 100, 10.0);
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  crowd.x[5] = 1e5;  // far outside the frame
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().rebuilds, 2u);
  EXPECT_TRUE(graph.is_delaunay());
  EXPECT_EQ(edges_of(graph), fresh_edges(crowd));
  crowd.add(5, 5);
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().rebuilds, 3u);
  EXPECT_EQ(lists_of(graph, 1).agent_count(), 101u);
  graph.update(crowd.x, crowd.y);  // unchanged positions: repaired without a flip
  EXPECT_EQ(graph.stats().rebuilds, 3u);
  const std::size_t flips = graph.stats().flips;
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().flips, flips);
}

TEST(KineticDelaunay, SameResultWithOneAndTwoThreads) {
  auto run = [](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    Crowd crowd = random_crowd(11, 20000, 150.0);
    Rng rng(12);
    KineticDelaunay graph;
    for (int step = 0; step < 8; ++step) {
      graph.update(crowd.x, crowd.y);
      jiggle(crowd, rng, step == 4 ? 1.5 : 0.3);
    }
    graph.update(crowd.x, crowd.y);
    const NeighbourQuery query{8, 3.0};
    return std::make_tuple(lists_of(graph, 1, query).slots, lists_of(graph, 2, query).slots, graph.stats().flips,
                           graph.stats().deferred_moves);
  };
  const auto one = run(1), two = run(2);
  EXPECT_GT(std::get<0>(one).size(), 0u);
  EXPECT_GT(std::get<3>(one), 0u);
  EXPECT_TRUE(one == two);
}

TEST(KineticDelaunay, NeighbourListsAreSortedAndTruncated) {
  const Crowd crowd = random_crowd(13, 800, 25.0);
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  const NeighbourQuery tight{4, 1.2};
  for (const std::size_t rings : {1u, 2u}) {
    expect_well_formed(crowd, lists_of(graph, rings, tight), tight);
    expect_well_formed(crowd, lists_of(graph, rings), kEverything);
  }
  const NeighbourLists one = lists_of(graph, 1), two = lists_of(graph, 2);
  std::size_t strictly_more = 0;
  for (std::uint32_t i = 0; i < crowd.size(); ++i) {
    const std::set<std::uint32_t> ring1(one.of(i).begin(), one.of(i).end()), ring2(two.of(i).begin(), two.of(i).end());
    EXPECT_TRUE(std::includes(ring2.begin(), ring2.end(), ring1.begin(), ring1.end()));
    strictly_more += ring2.size() > ring1.size();
    for (const std::uint32_t j : one.of(i)) {  // an edge is seen from both ends
      const auto back = one.of(j);
      EXPECT_NE(std::find(back.begin(), back.end(), i), back.end());
    }
  }
  EXPECT_EQ(strictly_more, crowd.size());
  EXPECT_EQ(one.slots.size(), 2 * graph.edge_count());
  const NeighbourLists truncated = lists_of(graph, 2, tight);  // a prefix of the full list
  for (std::uint32_t i = 0; i < crowd.size(); ++i)
    EXPECT_TRUE(std::equal(truncated.of(i).begin(), truncated.of(i).end(), two.of(i).begin()));
  const NeighbourLists none = lists_of(graph, 1, NeighbourQuery{0, kInf});
  EXPECT_EQ(none.offsets.size(), crowd.size() + 1);
  EXPECT_TRUE(none.slots.empty());
}

// Removing agents through remove_slot (as AgentState does: the last agent
// takes the freed slot) repairs instead of rebuilding, and the lists, which
// look through the holes, contain every true Delaunay neighbour.
TEST(KineticDelaunay, RemovedAgentsLeaveHolesThatListsLookThrough) {
  Crowd crowd = random_crowd(21, 3000, 60.0);
  Rng rng(22);
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  std::size_t removed = 0;
  for (int step = 0; step < 6; ++step) {
    for (int k = 0; k < 10; ++k) {  // 60 in all: below the rebuild threshold
      const auto slot = static_cast<std::size_t>(rng.uniform(0, static_cast<double>(crowd.size())));
      graph.remove_slot(slot);
      crowd.x[slot] = crowd.x.back();
      crowd.y[slot] = crowd.y.back();
      crowd.x.pop_back();
      crowd.y.pop_back();
      ++removed;
    }
    jiggle(crowd, rng, 0.05);
    graph.update(crowd.x, crowd.y);
    ASSERT_EQ(graph.stats().rebuilds, 1u) << "step " << step;
    const EdgeSet truth = fresh_edges(crowd);
    const NeighbourLists lists = lists_of(graph, 1);
    ASSERT_EQ(lists.agent_count(), crowd.size());
    for (const auto& [i, j] : truth) {
      const auto list = lists.of(i);
      EXPECT_NE(std::find(list.begin(), list.end(), j), list.end()) << i << "-" << j << " at step " << step;
    }
    for (std::uint32_t i = 0; i < crowd.size(); ++i)
      for (const std::uint32_t j : lists.of(i)) EXPECT_LT(j, crowd.size());
    expect_well_formed(crowd, lists_of(graph, 2, NeighbourQuery{8, 5.0}), NeighbourQuery{8, 5.0});
  }
  EXPECT_EQ(removed, 60u);
  // Past the threshold of holes the next update rebuilds, and the lists are
  // exactly Delaunay again.
  for (int k = 0; k < 200; ++k) {
    graph.remove_slot(0);
    crowd.x[0] = crowd.x.back();
    crowd.y[0] = crowd.y.back();
    crowd.x.pop_back();
    crowd.y.pop_back();
  }
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().rebuilds, 2u);
  EXPECT_EQ(edges_of(graph), fresh_edges(crowd));
}

TEST(KineticDelaunay, RemovingEveryAgentAndAgentsSharingAPoint) {
  Crowd crowd;
  for (int i = 0; i < 5; ++i) crowd.add(1.0 + i, 2.0);
  crowd.add(3.0, 2.0);  // shares agent 2's point
  KineticDelaunay graph;
  graph.update(crowd.x, crowd.y);
  graph.remove_slot(2);  // the shared vertex keeps its other agent
  crowd.x[2] = crowd.x.back();
  crowd.y[2] = crowd.y.back();
  crowd.x.pop_back();
  crowd.y.pop_back();
  graph.update(crowd.x, crowd.y);
  EXPECT_EQ(graph.stats().rebuilds, 1u);
  EXPECT_EQ(edges_of(graph), fresh_edges(crowd));
  while (crowd.size() > 0) {
    graph.remove_slot(crowd.size() - 1);
    crowd.x.pop_back();
    crowd.y.pop_back();
    graph.update(crowd.x, crowd.y);
    EXPECT_EQ(lists_of(graph, 1).agent_count(), crowd.size());
  }
  EXPECT_THROW(graph.remove_slot(0), std::out_of_range);
}

}  // namespace
}  // namespace throng::crowd
