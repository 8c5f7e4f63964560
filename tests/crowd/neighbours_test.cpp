#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace throng::crowd {
namespace {

AgentState crowd_at(const std::vector<Vec2>& points) {
  AgentState agents;
  for (const Vec2& p : points) {
    AgentParams params;
    params.position = Vec2::Zero();
    agents.add(params);
    agents.px.back() = p.x();  // written directly so tests can place NaN agents
    agents.py.back() = p.y();
  }
  return agents;
}

// Brute force: the k nearest within d, ties by slot.
std::vector<std::uint32_t> brute_nearest(const AgentState& a, std::size_t i, const NeighbourQuery& q) {
  std::vector<std::pair<double, std::uint32_t>> all;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (j == i || !std::isfinite(a.px[j]) || !std::isfinite(a.py[j])) continue;
    const double d2 = std::pow(a.px[j] - a.px[i], 2) + std::pow(a.py[j] - a.py[i], 2);
    if (d2 <= q.max_distance * q.max_distance) all.push_back({d2, static_cast<std::uint32_t>(j)});
  }
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> out;
  for (std::size_t k = 0; k < std::min(all.size(), q.max_neighbours); ++k) out.push_back(all[k].second);
  return out;
}

TEST(NearestNeighbours, MatchesBruteForceOnRandomCrowds) {
  Rng rng(7, 0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Vec2> points;
    for (int i = 0; i < 500; ++i) points.emplace_back(rng.uniform(-30, 30), rng.uniform(-30, 30));
    const AgentState agents = crowd_at(points);
    const NeighbourQuery query{8, 5.0};
    NeighbourLists lists;
    nearest_neighbours(agents, query, lists);
    ASSERT_EQ(lists.agent_count(), agents.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const auto got = lists.of(i);
      EXPECT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), brute_nearest(agents, i, query)) << "agent " << i;
    }
  }
}

TEST(NearestNeighbours, TiesOnAGridAreBrokenBySlot) {
  std::vector<Vec2> points;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) points.emplace_back(x * 1.2, y * 1.2);
  const AgentState agents = crowd_at(points);
  const NeighbourQuery query{6, 15.0};
  NeighbourLists lists;
  nearest_neighbours(agents, query, lists);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto got = lists.of(i);
    EXPECT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), brute_nearest(agents, i, query));
  }
}

TEST(NearestNeighbours, NonFiniteAgentsAreLeftOutAndGetNoNeighbours) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const AgentState agents = crowd_at({{0, 0}, {nan, 0}, {1, 0}, {std::numeric_limits<double>::infinity(), 1}});
  NeighbourLists lists;
  nearest_neighbours(agents, {10, 15.0}, lists);
  ASSERT_EQ(lists.agent_count(), 4u);
  EXPECT_EQ(std::vector<std::uint32_t>(lists.of(0).begin(), lists.of(0).end()), std::vector<std::uint32_t>{2});
  EXPECT_TRUE(lists.of(1).empty());
  EXPECT_TRUE(lists.of(3).empty());
}

TEST(NearestNeighbours, ZeroAndOneAgent) {
  NeighbourLists lists;
  nearest_neighbours(AgentState{}, {}, lists);
  EXPECT_EQ(lists.agent_count(), 0u);
  nearest_neighbours(crowd_at({{3, 4}}), {}, lists);
  ASSERT_EQ(lists.agent_count(), 1u);
  EXPECT_TRUE(lists.of(0).empty());
}

TEST(NearestNeighbours, CoincidentAgentsSeeEachOther) {
  NeighbourLists lists;
  nearest_neighbours(crowd_at({{1, 1}, {1, 1}}), {}, lists);
  EXPECT_EQ(std::vector<std::uint32_t>(lists.of(0).begin(), lists.of(0).end()), std::vector<std::uint32_t>{1});
  EXPECT_EQ(std::vector<std::uint32_t>(lists.of(1).begin(), lists.of(1).end()), std::vector<std::uint32_t>{0});
}

TEST(FilterNeighbours, AWallHidesTheAgentsBehindIt) {
  // Agent 0 at the origin; 1 in front, 2 behind a wall at x = 2.
  const AgentState agents = crowd_at({{0, 0}, {1.5, 0.5}, {3, 0}, {-1, 0}});
  NeighbourLists lists;
  nearest_neighbours(agents, {10, 15.0}, lists);
  const WallIndex walls({{{2, -5}, {2, 5}}});
  filter_neighbours(agents, walls, {10, 15.0}, lists);
  EXPECT_EQ(std::vector<std::uint32_t>(lists.of(0).begin(), lists.of(0).end()), (std::vector<std::uint32_t>{3, 1}));
  EXPECT_EQ(std::vector<std::uint32_t>(lists.of(2).begin(), lists.of(2).end()), std::vector<std::uint32_t>{});
}

TEST(WallIndex, NearFindsExactlyTheWallsWithinTheDistance) {
  Rng rng(3, 0);
  std::vector<Segment2> segments;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a(rng.uniform(-50, 50), rng.uniform(-50, 50));
    segments.push_back({a, a + Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5))});
  }
  const WallIndex index(segments, 3.0);
  for (int q = 0; q < 200; ++q) {
    const Vec2 p(rng.uniform(-60, 60), rng.uniform(-60, 60));
    std::vector<std::uint32_t> got;
    index.near(p, 4.0, got);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t w = 0; w < segments.size(); ++w) {
      const Vec2 d = segments[w].b - segments[w].a;
      const double t = std::clamp((p - segments[w].a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((segments[w].a + t * d - p).norm() <= 4.0) expected.push_back(w);
    }
    EXPECT_EQ(got, expected);
  }
}

TEST(ModelNames, RoundTripAndRejectUnknownNames) {
  for (const char* name : {"clearpath1", "clearpath2", "orca", "reactive"})
    EXPECT_EQ(to_string(parse_local_model(name)), name);
  for (const char* name : {"delaunay", "delaunay2", "kdtree"}) EXPECT_EQ(to_string(parse_neighbour_graph(name)), name);
  EXPECT_THROW(parse_local_model("rvo"), std::invalid_argument);
  EXPECT_THROW(parse_neighbour_graph(""), std::invalid_argument);
}

}  // namespace
}  // namespace throng::crowd
