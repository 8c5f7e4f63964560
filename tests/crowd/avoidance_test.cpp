// Every local model through solve_velocities, on the inputs a simulation
// should survive: no crash, and no NaN reaching agents that were fine.
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace throng::crowd {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr LocalModel kModels[] = {LocalModel::clearpath1, LocalModel::clearpath2, LocalModel::orca,
                                  LocalModel::reactive};

// A small crowd walking towards the origin from a ring.
AgentState ring(int n) {
  AgentState agents;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * 3.141592653589793 * k / n;
    AgentParams p;
    p.position = Vec2(3 * std::cos(a), 3 * std::sin(a));
    p.radius = 0.4;
    p.max_acceleration = 100;  // reach the preferred velocity within a step
    agents.add(p);
    agents.pref_vx.back() = -std::cos(a);
    agents.pref_vy.back() = -std::sin(a);
  }
  return agents;
}

std::vector<Vec2> solve_all(LocalModel model, const AgentState& agents, const WallIndex* walls = nullptr) {
  NeighbourLists lists;
  // Every agent sees every other, bad ones included (as a stale graph would).
  lists.offsets.assign(agents.size() + 1, 0);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (std::size_t j = 0; j < agents.size(); ++j)
      if (j != i) lists.slots.push_back(static_cast<std::uint32_t>(j));
    lists.offsets[i + 1] = static_cast<std::uint32_t>(lists.slots.size());
  }
  std::vector<Vec2> v;
  solve_velocities(model, agents, lists, walls, AvoidanceParams{}, v);
  return v;
}

void expect_finite_except(const std::vector<Vec2>& v, std::size_t bad, LocalModel model) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_TRUE(v[i].allFinite()) << to_string(model) << " agent " << i;
    if (i == bad) {
      EXPECT_EQ(v[i], Vec2::Zero()) << to_string(model);
    }
  }
}

TEST(Avoidance, NonFinitePositionStaysWithItsAgent) {
  for (LocalModel m : kModels)
    for (double bad : {kNan, kInf, -kInf}) {
      AgentState agents = ring(8);
      agents.px[3] = bad;
      expect_finite_except(solve_all(m, agents), 3, m);
    }
}

TEST(Avoidance, NonFiniteVelocityStaysWithItsAgent) {
  for (LocalModel m : kModels)
    for (double bad : {kNan, kInf}) {
      AgentState agents = ring(8);
      agents.vy[5] = bad;
      expect_finite_except(solve_all(m, agents), 5, m);
      agents = ring(8);
      agents.pref_vx[5] = bad;
      for (const Vec2& v : solve_all(m, agents)) EXPECT_TRUE(v.allFinite()) << to_string(m);
    }
}

TEST(Avoidance, ZeroAndNegativeRadiusDoNotPoisonOthers) {
  for (LocalModel m : kModels)
    for (double r : {0.0, -0.5}) {
      AgentState agents = ring(8);
      agents.radius[2] = r;
      expect_finite_except(solve_all(m, agents), 2, m);
    }
}

TEST(Avoidance, TwoAgentsAtExactlyTheSamePoint) {
  for (LocalModel m : kModels) {
    AgentState agents = ring(6);
    agents.px[1] = agents.px[0];
    agents.py[1] = agents.py[0];
    const auto v = solve_all(m, agents);
    for (const Vec2& x : v) EXPECT_TRUE(x.allFinite()) << to_string(m);
  }
}

TEST(Avoidance, NoAgentsAndOneAgent) {
  for (LocalModel m : kModels) {
    EXPECT_TRUE(solve_all(m, AgentState{}).empty());
    AgentState one = ring(1);
    const auto v = solve_all(m, one);
    ASSERT_EQ(v.size(), 1u);
    EXPECT_NEAR((v[0] - Vec2(one.pref_vx[0], one.pref_vy[0])).norm(), 0.0, 1e-9) << to_string(m);
  }
}

TEST(Avoidance, NonFiniteWallsAreIgnored) {
  for (LocalModel m : kModels) {
    const WallIndex walls({{{kNan, 0}, {1, 1}}, {{-10, 5}, {10, 5}}});
    for (const Vec2& v : solve_all(m, ring(8), &walls)) EXPECT_TRUE(v.allFinite()) << to_string(m);
  }
}

TEST(Avoidance, StatsCountTheSolvedAgents) {
  AvoidanceStats stats;
  NeighbourLists lists;
  AgentState agents = ring(12);
  nearest_neighbours(agents, {}, lists);
  std::vector<Vec2> v;
  solve_velocities(LocalModel::clearpath1, agents, lists, nullptr, AvoidanceParams{}, v, &stats);
  EXPECT_LE(stats.solved, agents.size());
  EXPECT_LE(stats.infeasible, agents.size());
}

}  // namespace
}  // namespace throng::crowd
