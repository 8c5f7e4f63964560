// Keeping right: who counts as oncoming, how far the heading turns, and
// that the result does not depend on the thread count. Positions are chosen
// clear of the 1.25 m counting cells' edges.
#include "throng/core/rng.hpp"
#include "throng/crowd/keep_right.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace throng::crowd {
namespace {

// Agents at `positions` wanting to walk at `preferred`.
AgentState crowd_of(const std::vector<Vec2>& positions, const std::vector<Vec2>& preferred) {
  AgentState agents;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    agents.add({.position = positions[i], .radius = 0.25, .preferred_speed = 1.3});
    agents.pref_vx[i] = preferred[i].x();
    agents.pref_vy[i] = preferred[i].y();
  }
  return agents;
}

double heading_deg(const AgentState& a, std::size_t i) {
  return std::atan2(a.pref_vy[i], a.pref_vx[i]) * 180 / std::numbers::pi;
}

TEST(KeepRight, OncomingPairBothTurnToTheirRight) {
  // 2.5 m apart head-on, on cell centres of the 1.25 m grid: each sees the
  // other two cells ahead, weight 1 - 2/4 = 0.5, and turns 35° · 0.5 / 2.
  AgentState a = crowd_of({{0.6, 0.6}, {3.1, 0.6}}, {{1.3, 0}, {-1.3, 0}});
  apply_keep_right(a);
  const double expected = 35.0 * 0.5 / 2;
  EXPECT_NEAR(heading_deg(a, 0), -expected, 1e-9);          // east-bound turns south
  EXPECT_NEAR(heading_deg(a, 1), 180 - expected, 1e-9);     // west-bound turns north
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(std::hypot(a.pref_vx[i], a.pref_vy[i]), 1.3, 1e-12);
}

TEST(KeepRight, OnlyOncomingPeopleAheadCount) {
  // Same direction ahead, oncoming behind, crossing at 90°, and oncoming
  // beyond 5 m: none of them turns agent 0.
  AgentState a = crowd_of({{0, 0}, {2, 0}, {-2, 0}, {2, 2}, {6.5, 0}},
                          {{1, 0}, {1, 0}, {-1, 0}, {0, 1}, {-1, 0}});
  apply_keep_right(a);
  EXPECT_NEAR(heading_deg(a, 0), 0, 1e-12);
}

TEST(KeepRight, TurnGrowsWithTheOncomingAndStopsAtTheMaximum) {
  std::vector<Vec2> positions{{0, 0}}, preferred{{1, 0}};
  double last = 0;
  for (int k = 1; k <= 8; ++k) {
    positions.emplace_back(2.0, 0.3 * k - 1.2);
    preferred.emplace_back(-1, 0);
    AgentState a = crowd_of(positions, preferred);
    apply_keep_right(a);
    const double turn = -heading_deg(a, 0);
    EXPECT_GE(turn, last - 1e-12) << k << " oncoming";
    EXPECT_LE(turn, 35 + 1e-9);
    last = turn;
  }
  EXPECT_NEAR(last, 35, 1e-9);
}

TEST(KeepRight, StandingAgentsStayAndCountAsNothing) {
  AgentState a = crowd_of({{0, 0}, {2, 0}}, {{0, 0}, {-1, 0}});
  apply_keep_right(a);
  EXPECT_EQ(a.pref_vx[0], 0);
  EXPECT_EQ(a.pref_vy[0], 0);
  EXPECT_NEAR(heading_deg(a, 1), 180, 1e-12);  // a standing agent is not oncoming
}

TEST(KeepRight, SameResultWithOneOrTwoThreads) {
  Rng rng(7);
  std::vector<Vec2> positions, preferred;
  for (int i = 0; i < 3000; ++i) {
    positions.emplace_back(rng.uniform(0, 60), rng.uniform(0, 20));
    const double angle = rng.uniform(0, 2 * std::numbers::pi);
    preferred.emplace_back(std::cos(angle), std::sin(angle));
  }
  const auto run = [&](std::size_t threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    AgentState a = crowd_of(positions, preferred);
    apply_keep_right(a);
    return std::make_pair(a.pref_vx, a.pref_vy);
  };
  EXPECT_EQ(run(1), run(2));
}

}  // namespace
}  // namespace throng::crowd
