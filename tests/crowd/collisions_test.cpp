#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/collisions.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace throng::crowd {
namespace {

// ---- Collision metrics --------------------------------------------------

AgentState crowd_of(const std::vector<Vec2>& points, const std::vector<double>& radii) {
  AgentState agents;
  for (std::size_t i = 0; i < points.size(); ++i) {
    AgentParams params;
    params.radius = radii[i];
    agents.add(params);
    agents.px.back() = points[i].x();  // written directly so NaN agents are possible
    agents.py.back() = points[i].y();
  }
  return agents;
}

CollisionCount brute_force(const AgentState& a, const std::vector<Segment2>& walls, double tolerance) {
  CollisionCount c;
  const auto measurable = [&](std::size_t i) { return std::isfinite(a.px[i]) && std::isfinite(a.py[i]); };
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!measurable(i)) continue;
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      if (!measurable(j)) continue;
      const double d = std::hypot(a.px[j] - a.px[i], a.py[j] - a.py[i]);
      const double clearance = d - a.radius[i] - a.radius[j];
      c.min_clearance_m = std::min(c.min_clearance_m, clearance);
      if (d < a.radius[i] + a.radius[j] - tolerance) {
        ++c.pairs;
        c.max_penetration_m = std::max(c.max_penetration_m, -clearance);
      }
    }
    const Vec2 p(a.px[i], a.py[i]);
    for (const Segment2& s : walls) {
      const Vec2 d = s.b - s.a;
      const double t = std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((s.a + t * d - p).norm() < a.radius[i] - tolerance) {
        ++c.wall_penetrations;
        break;
      }
    }
  }
  if (c.min_clearance_m >= kClearanceSearch) c.min_clearance_m = std::numeric_limits<double>::infinity();
  return c;
}

TEST(CountCollisions, MatchesBruteForceOnRandomCrowds) {
  Rng rng(42);
  std::size_t total_pairs = 0, total_wall_penetrations = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const std::size_t n = 50 + rng.below(1200);
    const double side = std::sqrt(static_cast<double>(n)) * rng.uniform(0.5, 3.0);
    const bool mixed_radii = trial % 2 == 1;
    std::vector<Vec2> points;
    std::vector<double> radii;
    for (std::size_t i = 0; i < n; ++i) {
      points.emplace_back(rng.uniform(-side, side) + 1000.0 * (trial % 3), rng.uniform(-side, side));
      radii.push_back(mixed_radii ? rng.uniform(0.1, 1.2) : 0.5);
    }
    points[n / 3] = Vec2(std::nan(""), 0.0);
    points[n / 2] = Vec2(0.0, std::numeric_limits<double>::infinity());
    std::vector<Segment2> walls;
    for (int w = 0; w < 12; ++w) {
      const Vec2 a(rng.uniform(-side, side) + 1000.0 * (trial % 3), rng.uniform(-side, side));
      walls.push_back({a, a + Vec2(rng.uniform(-8, 8), rng.uniform(-8, 8))});
    }
    const AgentState agents = crowd_of(points, radii);
    const WallIndex index(walls);
    const CollisionCount expected = brute_force(agents, walls, 1e-4);
    const CollisionCount got = count_collisions(agents, &index);
    EXPECT_EQ(got.pairs, expected.pairs) << "trial " << trial;
    EXPECT_EQ(got.max_penetration_m, expected.max_penetration_m) << "trial " << trial;
    EXPECT_EQ(got.min_clearance_m, expected.min_clearance_m) << "trial " << trial;
    EXPECT_EQ(got.wall_penetrations, expected.wall_penetrations) << "trial " << trial;
    total_pairs += expected.pairs;
    total_wall_penetrations += expected.wall_penetrations;
    EXPECT_EQ(count_collisions(agents, nullptr).wall_penetrations, 0u);
  }
  EXPECT_GT(total_pairs, 100u);
  EXPECT_GT(total_wall_penetrations, 10u);
}

TEST(CountCollisions, SameResultWithOneOrTwoThreads) {
  Rng rng(7);
  std::vector<Vec2> points;
  std::vector<double> radii;
  for (int i = 0; i < 20000; ++i) {
    points.emplace_back(rng.uniform(-70, 70), rng.uniform(-70, 70));
    radii.push_back(0.5);
  }
  const AgentState agents = crowd_of(points, radii);
  CollisionCount one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = count_collisions(agents, nullptr);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = count_collisions(agents, nullptr);
  }
  EXPECT_GT(one.pairs, 0u);
  EXPECT_EQ(one.pairs, two.pairs);
  EXPECT_EQ(one.max_penetration_m, two.max_penetration_m);
  EXPECT_EQ(one.min_clearance_m, two.min_clearance_m);
}

TEST(CountCollisions, TouchingIsNotACollisionButAMillimetreIs) {
  const CollisionCount touching = count_collisions(crowd_of({{0, 0}, {1, 0}}, {0.5, 0.5}), nullptr);
  EXPECT_EQ(touching.pairs, 0u);
  EXPECT_EQ(touching.max_penetration_m, 0.0);
  EXPECT_EQ(touching.min_clearance_m, 0.0);

  const CollisionCount within_tolerance = count_collisions(crowd_of({{0, 0}, {1 - 5e-5, 0}}, {0.5, 0.5}), nullptr);
  EXPECT_EQ(within_tolerance.pairs, 0u);

  const CollisionCount overlap = count_collisions(crowd_of({{0, 0}, {0.999, 0}, {5, 5}}, {0.5, 0.5, 0.5}), nullptr);
  EXPECT_EQ(overlap.pairs, 1u);
  EXPECT_NEAR(overlap.max_penetration_m, 1e-3, 1e-12);
  EXPECT_NEAR(overlap.min_clearance_m, -1e-3, 1e-12);

  // Different radii: 0.3 + 0.9 = 1.2.
  EXPECT_EQ(count_collisions(crowd_of({{0, 0}, {0, 1.2}}, {0.3, 0.9}), nullptr).pairs, 0u);
  EXPECT_EQ(count_collisions(crowd_of({{0, 0}, {0, 1.19}}, {0.3, 0.9}), nullptr).pairs, 1u);

  // Far apart: nothing within the search range.
  const CollisionCount apart = count_collisions(crowd_of({{0, 0}, {10, 0}}, {0.5, 0.5}), nullptr);
  EXPECT_EQ(apart.pairs, 0u);
  EXPECT_TRUE(std::isinf(apart.min_clearance_m));
  EXPECT_EQ(count_collisions(AgentState{}, nullptr).pairs, 0u);
}

TEST(CountCollisions, SkipsNonFiniteAgents) {
  const double nan = std::nan("");
  const CollisionCount c = count_collisions(crowd_of({{0, 0}, {nan, 0}, {0, nan}, {0.1, 0}}, {0.5, 0.5, 0.5, 0.5}), nullptr);
  EXPECT_EQ(c.pairs, 1u);
  EXPECT_NEAR(c.max_penetration_m, 0.9, 1e-12);
}

TEST(CountCollisions, WallPenetration) {
  const WallIndex walls({{{-5, 0.25}, {5, 0.25}}, {{20, -5}, {20, 5}}});
  // Centre 0.25 m from the first wall (in), exactly 0.5 m (out), 0.45 m from
  // the end point of the second (in), and a NaN agent.
  const AgentState agents =
      crowd_of({{0, 0}, {0, -0.25}, {20, 5.45}, {std::nan(""), 0.25}}, {0.5, 0.5, 0.5, 0.5});
  const CollisionCount c = count_collisions(agents, &walls);
  EXPECT_EQ(c.wall_penetrations, 2u);
  EXPECT_EQ(c.pairs, 1u);  // the first two overlap each other as well
}

}  // namespace
}  // namespace throng::crowd
