#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/clearance.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace throng::crowd {
namespace {

constexpr double kDt = 0.1;

AgentState crowd_of(const std::vector<Vec2>& positions, double radius = 0.5) {
  AgentState agents;
  for (const Vec2& p : positions) {
    AgentParams a;
    a.position = p;
    a.radius = radius;
    agents.add(a);
  }
  return agents;
}

double distance_to_segment(const Vec2& p, const Segment2& s) {
  const Vec2 d = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (s.a + t * d - p).norm();
}

// Closest distance between two agents over the step (fine sampling).
double closest_over_step(const AgentState& a, std::size_t i, std::size_t j, const std::vector<Vec2>& v) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 1000; ++k) {
    const double t = kDt * k / 1000.0;
    const Vec2 pi = Vec2(a.px[i], a.py[i]) + v[i] * t, pj = Vec2(a.px[j], a.py[j]) + v[j] * t;
    best = std::min(best, (pi - pj).norm());
  }
  return best;
}

TEST(Clearance, AHeadOnPairIsSlowedToContact) {
  const AgentState agents = crowd_of({{0, 0}, {1.2, 0}});
  std::vector<Vec2> v{{1.5, 0}, {-1.5, 0}};  // would close 0.3 m, only 0.2 m of gap
  const ClearanceStats stats = enforce_clearance(agents, nullptr, kDt, v);
  EXPECT_EQ(stats.slowed, 2u);
  EXPECT_NEAR(v[0].x(), 1.0, 1e-5);  // both at 2/3 of their speed: they just touch
  EXPECT_NEAR(v[1].x(), -1.0, 1e-5);
  EXPECT_EQ(v[0].y(), 0.0);
  EXPECT_GE(closest_over_step(agents, 0, 1, v), 1.0 - 1e-9);
}

TEST(Clearance, PairsThatDoNotMeetAreLeftAlone) {
  const AgentState agents = crowd_of({{0, 0}, {1.2, 0}, {0, 5}});
  std::vector<Vec2> v{{-1, 0}, {1, 0}, {1, 1}};
  const std::vector<Vec2> before = v;
  EXPECT_EQ(enforce_clearance(agents, nullptr, kDt, v).slowed, 0u);
  EXPECT_EQ(v, before);
}

TEST(Clearance, AnOverlappingPairMayPartButNotCloseIn) {
  const AgentState agents = crowd_of({{0, 0}, {0.8, 0}});
  std::vector<Vec2> apart{{-0.5, 0}, {0.5, 0}};
  EXPECT_EQ(enforce_clearance(agents, nullptr, kDt, apart).slowed, 0u);
  std::vector<Vec2> closer{{0.5, 0}, {0, 0}};
  const ClearanceStats stats = enforce_clearance(agents, nullptr, kDt, closer);
  EXPECT_EQ(stats.stopped, 1u);  // the one closing in; the other stands anyway
  EXPECT_EQ(closer[0], Vec2::Zero());
  EXPECT_EQ(closer[1], Vec2::Zero());
}

// The head of a queue walking away is never slowed by someone pushing from
// behind faster than it walks: only the pusher yields.
TEST(Clearance, OnlyTheAgentClosingInYields) {
  const AgentState agents = crowd_of({{0, 0}, {0.5, 0}});  // touching
  std::vector<Vec2> v{{1.5, 0}, {1.0, 0}};                 // 0 pushes 1, which walks away
  const ClearanceStats stats = enforce_clearance(agents, nullptr, kDt, v);
  EXPECT_EQ(v[1], Vec2(1.0, 0));
  EXPECT_LE(v[0].x(), 1.0 + 1e-9);  // no faster than the head: never closer than touching
  EXPECT_GE((Vec2(0.5, 0) + v[1] * kDt - v[0] * kDt).norm(), 0.5 - 1e-9);
  EXPECT_EQ(stats.slowed, 1u);
}

TEST(Clearance, WallsStopAgentsShortOfTheirRadius) {
  const AgentState agents = crowd_of({{0, 0}, {0, 3}, {5, 0.2}});
  const WallIndex walls({{{0.6, -2}, {0.6, 2}}, {{-1, 3.6}, {1, 3.6}}});
  std::vector<Vec2> v{{1.5, 0}, {0.5, 1.5}, {1.0, 0}};
  enforce_clearance(agents, &walls, kDt, v);
  EXPECT_NEAR(v[0].x(), 1.0, 1e-5);  // 0.1 m of gap, covered in the 0.1 s step at 1 m/s
  EXPECT_GE(distance_to_segment(Vec2(0, 0) + v[0] * kDt, walls.walls()[0]), 0.5 - 1e-9);
  EXPECT_GE(distance_to_segment(Vec2(0, 3) + v[1] * kDt, walls.walls()[1]), 0.5 - 1e-9);
  EXPECT_EQ(v[2], Vec2(1.0, 0));  // far from every wall
}

TEST(Clearance, RandomCrowdsGetNoNewOverlapsAndOnlySlowDown) {
  Rng rng(17, 0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec2> positions;
    while (positions.size() < 300) {
      const Vec2 p(rng.uniform(-12, 12), rng.uniform(-12, 12));
      if (std::all_of(positions.begin(), positions.end(), [&](const Vec2& q) { return (p - q).norm() >= 0.9; }))
        positions.push_back(p);
    }
    const AgentState agents = crowd_of(positions, 0.45);
    std::vector<Segment2> segments;
    for (int k = 0; k < 10; ++k) {
      const Vec2 c(rng.uniform(-12, 12), rng.uniform(-12, 12));
      segments.push_back({c, c + Vec2(rng.uniform(-4, 4), rng.uniform(-4, 4))});
    }
    const WallIndex walls(segments);
    std::vector<Vec2> v(agents.size());
    for (Vec2& x : v) x = Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2));
    const std::vector<Vec2> before = v;
    enforce_clearance(agents, &walls, kDt, v);
    for (std::size_t i = 0; i < agents.size(); ++i) {
      // Only scaled, by a factor in [0, 1].
      EXPECT_LE(v[i].norm(), before[i].norm() + 1e-12);
      EXPECT_NEAR(cross(v[i], before[i]), 0.0, 1e-12);
      EXPECT_GE(v[i].dot(before[i]), 0.0);
      const Vec2 end = Vec2(agents.px[i], agents.py[i]) + v[i] * kDt;
      for (const Segment2& s : segments) {
        const double start = distance_to_segment(Vec2(agents.px[i], agents.py[i]), s);
        if (start >= 0.45) {
          EXPECT_GE(distance_to_segment(end, s), 0.45 - 1e-9) << "trial " << trial;
        }
      }
      for (std::size_t j = i + 1; j < agents.size(); ++j) {
        const double d0 = Vec2(agents.px[j] - agents.px[i], agents.py[j] - agents.py[i]).norm();
        if (d0 > 3) continue;
        EXPECT_GE(closest_over_step(agents, i, j, v), std::min(0.9, d0) - 1e-9) << "trial " << trial;
      }
    }
  }
}

TEST(Clearance, NonFiniteAgentsAreSkipped) {
  AgentState agents = crowd_of({{0, 0}, {1.2, 0}, {0.6, 0}});
  agents.px[2] = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec2> v{{0.5, 0}, {-0.5, 0}, {std::numeric_limits<double>::infinity(), 0}};
  enforce_clearance(agents, nullptr, kDt, v);
  EXPECT_TRUE(v[0].allFinite());
  EXPECT_TRUE(v[1].allFinite());
  EXPECT_EQ(v[0], Vec2(0.5, 0));
}

TEST(Clearance, EmptyCrowdAndZeroStep) {
  std::vector<Vec2> none;
  EXPECT_EQ(enforce_clearance(AgentState{}, nullptr, kDt, none).slowed, 0u);
  const AgentState agents = crowd_of({{0, 0}, {0.5, 0}});
  std::vector<Vec2> v{{1, 0}, {-1, 0}};
  EXPECT_EQ(enforce_clearance(agents, nullptr, 0.0, v).slowed, 0u);
}

}  // namespace
}  // namespace throng::crowd
