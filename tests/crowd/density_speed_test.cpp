// Weidmann's speed-density cap: the relation itself, a uniform crowd slowed
// to it, a lone agent and the front of a queue left at free speed.
#include "throng/crowd/density_speed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace throng::crowd {
namespace {

TEST(DensitySpeed, WeidmannValues) {
  // Weidmann's (1993) relation at 0.5 to 5 /m², to two decimals.
  const std::pair<double, double> table[] = {{0.5, 1.30}, {1, 1.06}, {2, 0.61}, {3, 0.33}, {4, 0.16}, {5, 0.04}};
  for (const auto& [rho, v] : table) EXPECT_NEAR(weidmann_speed(rho), v, 0.01) << rho;
  EXPECT_DOUBLE_EQ(weidmann_speed(0), 1.34);
  EXPECT_DOUBLE_EQ(weidmann_speed(6), 0);
}

// A square lattice of the given density, everyone walking +x at 1.34 m/s.
AgentState lattice(double density, int side) {
  AgentState agents;
  const double spacing = 1 / std::sqrt(density);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      AgentParams a;
      a.position = Vec2(i * spacing, j * spacing);
      a.radius = 0.2;
      a.preferred_speed = 1.34;
      a.max_speed = 2;
      agents.add(a);
    }
  // Walking at 20° to the rows: no lattice row lies on the half-disc's edge.
  for (std::size_t k = 0; k < agents.size(); ++k) {
    agents.pref_vx[k] = 1.34 * std::cos(0.35);
    agents.pref_vy[k] = 1.34 * std::sin(0.35);
  }
  return agents;
}

TEST(DensitySpeed, UniformCrowdSlowsToWeidmann) {
  for (const double rho : {1.0, 2.0, 3.0}) {
    AgentState agents = lattice(rho, 30);
    apply_density_speed(agents);
    // An agent in the middle: its half-disc lies wholly inside the crowd.
    const std::size_t middle = 15 * 30 + 15;
    const double speed = std::hypot(agents.pref_vx[middle], agents.pref_vy[middle]);
    // The count of a lattice inside a disc scatters by a point or two around ρπR².
    EXPECT_NEAR(speed, weidmann_speed(rho), 0.15) << rho;
    EXPECT_LT(speed, 1.34 - 0.2);
  }
}

TEST(DensitySpeed, LoneAgentAndQueueFrontWalkFreely) {
  AgentState agents = lattice(2.0, 10);
  apply_density_speed(agents);
  // The corner at the largest x and y has nobody ahead of it.
  const std::size_t front = 9 * 10 + 9, behind = 5 * 10 + 5;
  const double free = std::hypot(agents.pref_vx[front], agents.pref_vy[front]);
  EXPECT_NEAR(free, weidmann_speed(1 / (M_PI * 1.5 * 1.5)), 1e-9);
  EXPECT_LT(std::hypot(agents.pref_vx[behind], agents.pref_vy[behind]), free - 0.3);
  // Direction kept.
  EXPECT_NEAR(agents.pref_vy[behind] / agents.pref_vx[behind], std::tan(0.35), 1e-12);
}

TEST(DensitySpeed, DensestJamsKeepTheFloorAndStandingAgentsStand) {
  AgentState agents = lattice(8.0, 12);
  agents.pref_vx[0] = agents.pref_vy[0] = 0;
  apply_density_speed(agents);
  EXPECT_NEAR(std::hypot(agents.pref_vx[6 * 12 + 6], agents.pref_vy[6 * 12 + 6]), 0.1 * 1.34, 1e-9);
  EXPECT_EQ(agents.pref_vx[0], 0);
}

TEST(DensitySpeed, SameResultWhateverTheOrder) {
  // Random crowd (fixed seed), then the same crowd added in reverse order.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 8);
  std::vector<Vec2> points(300);
  for (Vec2& p : points) p = Vec2(u(rng), u(rng));
  const auto run = [&](bool reverse) {
    AgentState agents;
    for (std::size_t k = 0; k < points.size(); ++k) {
      AgentParams a;
      a.position = points[reverse ? points.size() - 1 - k : k];
      a.radius = 0.2;
      agents.add(a);
    }
    for (std::size_t k = 0; k < agents.size(); ++k) agents.pref_vx[k] = 1.0, agents.pref_vy[k] = 0.5;
    apply_density_speed(agents);
    std::vector<double> v(agents.size());
    for (std::size_t k = 0; k < agents.size(); ++k) v[reverse ? agents.size() - 1 - k : k] = agents.pref_vx[k];
    return v;
  };
  EXPECT_EQ(run(false), run(true));
}

}  // namespace
}  // namespace throng::crowd
