// The reactive model of Lamarche & Donikian 2004 §4.2: collision prediction,
// collision types, quality η, single solves, small simulations and
// property tests.

#include "throng/core/rng.hpp"
#include "throng/crowd/reactive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace throng::crowd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kReactionTime = 0.5;  // mirrors kReactionTime of reactive.cpp [s]

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

LocalResult solve(const SelfAgent& self, const std::vector<Disc>& neighbours = {},
                  const std::vector<Segment2>& walls = {}, const AvoidanceParams& params = {}) {
  return reactive_velocity({self, neighbours, walls}, params);
}

SelfAgent walking(const Vec2& position, const Vec2& velocity, double radius = 0.3) {
  SelfAgent self;
  self.position = position;
  self.velocity = velocity;
  self.preferred_velocity = velocity;
  self.radius = radius;
  return self;
}

// ---- Collision prediction (§4.2, the quadratic in t) -------------------------

TEST(ReactivePrediction, HeadOnContactTimeIsExact) {
  // H at x = 10 walking at −1.3 m/s, N at 0 walking at +1.3 m/s, R = 1 m:
  // |10 − 2.6 t| = 1 at t = 9/2.6 and 11/2.6; closest at 10/2.6, distance 0.
  const CollisionPrediction p = predict_collision({10, 0}, {-2.6, 0}, 1.0);
  ASSERT_TRUE(p.contact);
  EXPECT_NEAR(p.first_contact, 9 / 2.6, 1e-12);
  EXPECT_NEAR(p.last_contact, 11 / 2.6, 1e-12);
  EXPECT_NEAR(p.closest_time, 10 / 2.6, 1e-12);
  EXPECT_NEAR(p.closest_distance, 0.0, 1e-12);
}

TEST(ReactivePrediction, OffsetPassTouchesAtTheHandComputedTime) {
  // Lateral offset 0.6, R = 1: contact when the x gap is sqrt(1 − 0.36) = 0.8,
  // i.e. at t = (10 − 0.8)/2 = 4.6 s, leaving at (10 + 0.8)/2 = 5.4 s.
  const CollisionPrediction p = predict_collision({10, 0.6}, {-2, 0}, 1.0);
  ASSERT_TRUE(p.contact);
  EXPECT_NEAR(p.first_contact, 4.6, 1e-12);
  EXPECT_NEAR(p.last_contact, 5.4, 1e-12);
  EXPECT_NEAR(p.closest_time, 5.0, 1e-12);
  EXPECT_NEAR(p.closest_distance, 0.6, 1e-12);
}

TEST(ReactivePrediction, MissGrazeAndPastAreNoCollision) {
  const CollisionPrediction miss = predict_collision({10, 1.5}, {-2, 0}, 1.0);
  EXPECT_FALSE(miss.contact);
  EXPECT_NEAR(miss.closest_distance, 1.5, 1e-12);
  EXPECT_FALSE(predict_collision({10, 1.0}, {-2, 0}, 1.0).contact);  // one root: a graze
  const CollisionPrediction past = predict_collision({10, 0}, {2, 0}, 1.0);  // moving apart
  EXPECT_FALSE(past.contact);
  EXPECT_LT(past.last_contact, 0.0);
}

TEST(ReactivePrediction, OverlapNowHasRootsOfBothSigns) {
  const CollisionPrediction now = predict_collision({0.5, 0}, {-1, 0}, 1.0);
  ASSERT_TRUE(now.contact);
  EXPECT_NEAR(now.first_contact, -0.5, 1e-12);
  EXPECT_NEAR(now.last_contact, 1.5, 1e-12);
  const CollisionPrediction still = predict_collision({0.5, 0}, {0, 0}, 1.0);
  EXPECT_TRUE(still.contact);
  EXPECT_FALSE(predict_collision({2, 0}, {0, 0}, 1.0).contact);
}

TEST(ReactivePrediction, WallContactOnTheSideAndAtAnEnd) {
  const Segment2 wall{{-5, 0}, {5, 0}};
  EXPECT_NEAR(predict_wall_contact({0, -3}, {0, 1}, wall, 0.5), 2.5, 1e-12);    // side: (3 − 0.5)/1
  EXPECT_NEAR(predict_wall_contact({7, 0}, {-1, 0}, wall, 0.5), 1.5, 1e-12);    // end disc at x = 5.5
  EXPECT_NEAR(predict_wall_contact({4, 3}, {-1, -3}, wall, 0.5), 5 / 6.0, 1e-12);  // side, y = 0.5 at t = 5/6
  EXPECT_EQ(predict_wall_contact({0, -1}, {1, 0}, wall, 0.5), kInf);            // parallel, outside
  EXPECT_EQ(predict_wall_contact({0, -0.3}, {0, -1}, wall, 0.5), kInf);         // inside, leaving
  EXPECT_EQ(predict_wall_contact({0, -0.3}, {0, 1}, wall, 0.5), 0.0);           // inside, entering
}

TEST(ReactivePrediction, CollisionTypesOfFigure10) {
  const Vec2 p{0, 0}, v{1, 0};
  EXPECT_EQ(classify_collision(p, v, {5, 0}, {-1, 0}, 2.0), CollisionType::front);
  EXPECT_EQ(classify_collision(p, v, {5, 0}, {0.5, 0}, 8.0), CollisionType::back);
  EXPECT_EQ(classify_collision(p, v, {-5, 0}, {2, 0}, 4.0), CollisionType::rear);
  EXPECT_EQ(classify_collision(p, v, {5, 0}, {0, 0}, 4.0), CollisionType::static_obstacle);
}

TEST(ReactiveQuality, EtaRatesDirectionAndNorm) {
  const Vec2 s{1.3, 0};
  EXPECT_DOUBLE_EQ(reaction_quality(s, s, 1, 1), 1.0);
  EXPECT_NEAR(reaction_quality(-s, s, 1, 1), 0.0, 1e-15);
  EXPECT_NEAR(reaction_quality({0, 1.3}, s, 1, 1), 0.5, 1e-15);  // 90°: (1 + 0)/2
  EXPECT_NEAR(reaction_quality(s / 2, s, 1, 1), 0.5, 1e-15);
  EXPECT_NEAR(reaction_quality(s * 1.2, s, 1, 5), std::pow(1 / 1.2, 5), 1e-15);  // b_n = 5 penalises
  EXPECT_NEAR(reaction_quality({0, 1.3}, s, 2, 1), 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(reaction_quality(Vec2::Zero(), Vec2::Zero(), 1, 1), 1.0);
  EXPECT_DOUBLE_EQ(reaction_quality(Vec2::Zero(), s, 1, 1), 0.0);  // stopping keeps no speed
}

// ---- Single solves -------------------------------------------------------------

TEST(ReactiveSolve, AloneKeepsThePreferredVelocity) {
  const LocalResult r = solve(walking({0, 0}, {1.3, 0}));
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR((r.velocity - Vec2(1.3, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.halvings, 0);
  EXPECT_EQ(r.dropped, 0);
}

TEST(ReactiveSolve, PreferredVelocityIsClampedToTheLimits) {
  SelfAgent self = walking({0, 0}, {0, 0});
  self.preferred_velocity = {5, 0};  // beyond max_speed 2 m/s
  self.max_acceleration = 10;        // 1 m/s per 0.1 s step
  const LocalResult r = solve(self);
  EXPECT_NEAR((r.velocity - Vec2(1, 0)).norm(), 0.0, 1e-12);
}

TEST(ReactiveSolve, HeadOnTurnsKeepingTheSpeedAndLeavesNoContact) {
  const SelfAgent self = walking({0, 0}, {1.3, 0});
  const Disc other{{3, 0}, {-1.3, 0}, 0.3};  // contact in (3 − 0.6)/2.6 ≈ 0.92 s
  const LocalResult r = solve(self, {other});
  EXPECT_GT(std::abs(r.velocity.y()), 0.2) << "turned left or right";
  EXPECT_NEAR(r.velocity.norm(), 1.3, 1e-9) << "a turn keeps |S|";
  EXPECT_FALSE(predict_collision(self.position - other.position, r.velocity - other.velocity, 0.6).contact);
  EXPECT_TRUE(r.feasible);
}

TEST(ReactiveSolve, OvertakerGoesRoundTheSlowerAgent) {
  const SelfAgent self = walking({0, 0}, {1.6, 0});
  const Disc slower{{1.5, 0.05}, {0.6, 0}, 0.3};  // contact in ~0.9 s
  const LocalResult r = solve(self, {slower});
  EXPECT_FALSE(predict_collision(self.position - slower.position, r.velocity - slower.velocity, 0.6).contact);
  EXPECT_GT(r.velocity.x(), 0.55) << "keeps going forward";
}

TEST(ReactiveSolve, RearCollisionIsAccepted) {
  // The faster agent behind is the one to react (acceptation module).
  const SelfAgent self = walking({0, 0}, {1, 0});
  const LocalResult r = solve(self, {Disc{{-2, 0}, {2, 0}, 0.3}});
  EXPECT_NEAR((r.velocity - Vec2(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(r.feasible);  // contact in 1.4 s, beyond the reaction time
}

TEST(ReactiveSolve, SecurityModuleBrakesInADeadEnd) {
  // A U of walls 2 m wide; the agent walks at its end 0.3 m away: no turn
  // gets out within the reaction time, so it must brake.
  const std::vector<Segment2> walls{{{-1, 1}, {1, 1}}, {{-1, -3}, {-1, 1}}, {{1, -3}, {1, 1}}};
  const SelfAgent self = walking({0, 0.2}, {0, 1.3}, 0.5);
  const LocalResult r = solve(self, {}, walls);
  EXPECT_LT(r.velocity.y(), 1.3);
  for (const Segment2& w : walls)
    EXPECT_GE(predict_wall_contact(self.position, r.velocity, w, self.radius), kReactionTime - 1e-9);
  EXPECT_TRUE(r.feasible);
}

TEST(ReactiveSolve, PersonalSpaceTurnsAwayKeepingTheNorm) {
  // A standing neighbour 0.2 m beside the path: no collision, but inside the
  // personal space, so the direction bends away and |S| stays.
  const SelfAgent self = walking({0, 0}, {1.3, 0});
  const LocalResult r = solve(self, {Disc{{0.5, 0.8}, {0, 0}, 0.3}});
  EXPECT_LT(r.velocity.y(), -0.05);
  EXPECT_NEAR(r.velocity.norm(), 1.3, 1e-9);
  const LocalResult far = solve(self, {Disc{{0.5, 1.5}, {0, 0}, 0.3}});  // outside it
  EXPECT_NEAR((far.velocity - Vec2(1.3, 0)).norm(), 0.0, 1e-12);
}

TEST(ReactiveSolve, StaticNeighbourAheadIsAvoided) {
  const SelfAgent self = walking({0, 0}, {1.3, 0});
  const Disc standing{{2, 0}, {0, 0}, 0.3};
  const LocalResult r = solve(self, {standing});
  EXPECT_FALSE(predict_collision(self.position - standing.position, r.velocity, 0.6).contact);
  EXPECT_GT(r.velocity.norm(), 1.0);
}

// ---- Small simulations: every agent solved against the others each step -----

struct Walker {
  Vec2 position;
  Vec2 velocity = Vec2::Zero();
  Vec2 goal;
  double speed = 1.3;  // preferred [m/s]
  double radius = 0.3;
};

struct SimulationRun {
  double min_gap = kInf;  // smallest surface-to-surface distance between agents [m]
  double min_wall_clearance = kInf;  // smallest (distance to a wall − radius) [m]
  bool crossed_wall = false;
};

Vec2 preferred_velocity(const Walker& w, double dt) {
  const Vec2 to_goal = w.goal - w.position;
  const double distance = to_goal.norm();
  if (distance < 1e-9) return Vec2::Zero();
  return to_goal / distance * std::min(w.speed, distance / dt);
}

bool segments_cross(const Vec2& p, const Vec2& q, const Segment2& s) {
  const double d1 = cross(q - p, s.a - p), d2 = cross(q - p, s.b - p);
  const double d3 = cross(s.b - s.a, p - s.a), d4 = cross(s.b - s.a, q - s.a);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

double distance_to_segment(const Vec2& p, const Segment2& s) {
  const Vec2 ab = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (s.a + ab * t)).norm();
}

SimulationRun simulate(std::vector<Walker>& walkers, const std::vector<Segment2>& walls, int steps) {
  const AvoidanceParams params;  // dt 0.1 s
  SimulationRun run;
  std::vector<Vec2> next(walkers.size());
  for (int step = 0; step < steps; ++step) {
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      std::vector<Disc> others;
      for (std::size_t j = 0; j < walkers.size(); ++j)
        if (j != i) others.push_back({walkers[j].position, walkers[j].velocity, walkers[j].radius});
      std::sort(others.begin(), others.end(), [&](const Disc& a, const Disc& b) {
        return (a.position - walkers[i].position).norm() < (b.position - walkers[i].position).norm();
      });
      SelfAgent self;
      self.position = walkers[i].position;
      self.velocity = walkers[i].velocity;
      self.preferred_velocity = preferred_velocity(walkers[i], params.dt);
      self.radius = walkers[i].radius;
      next[i] = reactive_velocity({self, others, walls}, params).velocity;
    }
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      const Vec2 from = walkers[i].position;
      walkers[i].velocity = next[i];
      walkers[i].position += next[i] * params.dt;
      for (const Segment2& w : walls) {
        run.crossed_wall |= segments_cross(from, walkers[i].position, w);
        run.min_wall_clearance =
            std::min(run.min_wall_clearance, distance_to_segment(walkers[i].position, w) - walkers[i].radius);
      }
    }
    for (std::size_t i = 0; i < walkers.size(); ++i)
      for (std::size_t j = i + 1; j < walkers.size(); ++j)
        run.min_gap = std::min(run.min_gap, (walkers[i].position - walkers[j].position).norm() -
                                                walkers[i].radius - walkers[j].radius);
  }
  return run;
}

void expect_at_goals(const std::vector<Walker>& walkers) {
  for (const Walker& w : walkers) EXPECT_LT((w.position - w.goal).norm(), 0.05) << "at " << w.position.transpose();
}

TEST(ReactiveSimulation, HeadOnPairPassesWithoutOverlap) {
  std::vector<Walker> walkers{{{-5, 0}, {1.3, 0}, {5, 0}}, {{5, 0}, {-1.3, 0}, {-5, 0}}};
  const SimulationRun run = simulate(walkers, {}, 300);
  std::printf("head-on: smallest gap %.4f m\n", run.min_gap);
  EXPECT_GE(run.min_gap, 0.0);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, SlightlyOffsetHeadOnPairPassesWithoutOverlap) {
  std::vector<Walker> walkers{{{-5, 0.05}, {0, 0}, {5, 0.05}}, {{5, 0}, {0, 0}, {-5, 0}}};
  const SimulationRun run = simulate(walkers, {}, 300);
  std::printf("offset head-on: smallest gap %.4f m\n", run.min_gap);
  EXPECT_GE(run.min_gap, 0.0);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, CrossingPairPassesWithoutOverlap) {
  std::vector<Walker> walkers{{{-5, 0}, {0, 0}, {5, 0}}, {{0, -5}, {0, 0}, {0, 5}}};
  const SimulationRun run = simulate(walkers, {}, 300);
  std::printf("crossing: smallest gap %.4f m\n", run.min_gap);
  EXPECT_GE(run.min_gap, 0.0);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, OvertakingPassesWithoutOverlap) {
  std::vector<Walker> walkers{{{-6, 0}, {1.6, 0}, {8, 0}, 1.6}, {{-2, 0}, {0.6, 0}, {4, 0}, 0.6}};
  const SimulationRun run = simulate(walkers, {}, 400);
  std::printf("overtaking: smallest gap %.4f m\n", run.min_gap);
  EXPECT_GE(run.min_gap, 0.0);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, FollowsASlowerAgentInANarrowCorridor) {
  // 1 m wide: no room to overtake, so the faster agent must slow down behind.
  const std::vector<Segment2> walls{{{-10, 0.5}, {30, 0.5}}, {{-10, -0.5}, {30, -0.5}}};
  std::vector<Walker> walkers{{{-4, 0}, {1.5, 0}, {25, 0}, 1.5}, {{-1, 0}, {0.6, 0}, {25, 0}, 0.6}};
  const SimulationRun run = simulate(walkers, walls, 200);
  std::printf("corridor: smallest gap %.4f m, wall clearance %.4f m\n", run.min_gap, run.min_wall_clearance);
  EXPECT_GE(run.min_gap, 0.0);
  EXPECT_FALSE(run.crossed_wall);
  EXPECT_LT(walkers[0].position.x(), walkers[1].position.x()) << "still behind";
  EXPECT_NEAR(walkers[0].velocity.x(), 0.6, 0.15) << "at the leader's speed";
}

TEST(ReactiveSimulation, CircleOfEightSwapsWithTheMeasuredOverlap) {
  // Eight agents cross the centre of a 6 m circle together. Each assumes the
  // others keep their velocity, so in this dense conflict they over-react
  // and chatter, and some overlap remains: measured 0.14 m at most.
  std::vector<Walker> walkers;
  for (int i = 0; i < 8; ++i) {
    const double angle = 2 * 3.141592653589793 * i / 8;
    const Vec2 start{6 * std::cos(angle), 6 * std::sin(angle)};
    walkers.push_back({start, {0, 0}, -start});
  }
  const SimulationRun run = simulate(walkers, {}, 600);
  std::printf("circle of 8: smallest gap %.4f m\n", run.min_gap);
  EXPECT_GE(run.min_gap, -0.2);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, AgentWalkingAtAWallDoesNotCrossIt) {
  // The goal straight behind a 4 m wall. Going round it is the planner's job
  // (the preferred velocity comes from the corridor, §4.2); this local model
  // only has to keep the agent on its side.
  const std::vector<Segment2> walls{{{-2, 0}, {2, 0}}};
  std::vector<Walker> walkers{{{0.1, -3}, {0, 0}, {0, 3}}};
  const SimulationRun run = simulate(walkers, walls, 300);
  std::printf("wall ahead: smallest clearance %.4f m\n", run.min_wall_clearance);
  EXPECT_FALSE(run.crossed_wall);
  EXPECT_GE(run.min_wall_clearance, 0.0);
  EXPECT_LT(walkers[0].position.y(), 0.0);
}

TEST(ReactiveSimulation, AgentSkirtsAWallEndOnItsWayToTheGoal) {
  // The straight line to the goal passes 0.25 m from the wall's end.
  const std::vector<Segment2> walls{{{-2, 0}, {2, 0}}};
  std::vector<Walker> walkers{{{1.5, -3}, {0, 0}, {3, 3}}};
  const SimulationRun run = simulate(walkers, walls, 300);
  std::printf("wall end: smallest clearance %.4f m\n", run.min_wall_clearance);
  EXPECT_FALSE(run.crossed_wall);
  EXPECT_GE(run.min_wall_clearance, 0.0);
  expect_at_goals(walkers);
}

TEST(ReactiveSimulation, AgentPushedIntoALongWallStopsBeforeIt) {
  // A wall wider than any horizon, the goal straight behind it.
  const std::vector<Segment2> walls{{{-50, 0}, {50, 0}}};
  std::vector<Walker> walkers{{{0, -3}, {0, 0}, {0, 3}}};
  const SimulationRun run = simulate(walkers, walls, 200);
  std::printf("long wall: smallest clearance %.4f m\n", run.min_wall_clearance);
  EXPECT_FALSE(run.crossed_wall);
  EXPECT_GE(run.min_wall_clearance, 0.0);
}

// ---- Properties ----------------------------------------------------------------

Vec2 random_in_disc(Rng& rng, double radius) {
  const double angle = rng.uniform(0, 2 * 3.141592653589793), r = radius * std::sqrt(rng.uniform());
  return {r * std::cos(angle), r * std::sin(angle)};
}

TEST(ReactiveProperties, LimitsHoldAndResultsAreFinite) {
  Rng rng(20040901);
  const AvoidanceParams params;
  for (int trial = 0; trial < 3000; ++trial) {
    SelfAgent self;
    self.position = random_in_disc(rng, 10);
    self.max_speed = rng.uniform(0.3, 2.5);
    self.max_acceleration = rng.uniform(0.5, 30);
    self.velocity = random_in_disc(rng, self.max_speed);
    self.preferred_velocity = random_in_disc(rng, 3.0);
    self.radius = rng.uniform(0.1, 0.6);
    std::vector<Disc> neighbours(rng.below(10));
    for (Disc& n : neighbours)
      n = {self.position + random_in_disc(rng, 4), random_in_disc(rng, 2.5), rng.uniform(0.1, 0.6)};
    std::sort(neighbours.begin(), neighbours.end(), [&](const Disc& a, const Disc& b) {
      return (a.position - self.position).norm() < (b.position - self.position).norm();
    });
    std::vector<Segment2> walls(rng.below(4));
    for (Segment2& w : walls) w = {self.position + random_in_disc(rng, 3), self.position + random_in_disc(rng, 3)};
    const LocalResult r = solve(self, neighbours, walls, params);
    ASSERT_TRUE(finite(r.velocity)) << "trial " << trial;
    ASSERT_LE(r.velocity.norm(), self.max_speed + 1e-9) << "trial " << trial;
    ASSERT_LE((r.velocity - self.velocity).norm(), self.max_acceleration * params.dt + 1e-9) << "trial " << trial;
    EXPECT_EQ(r.halvings, 0);
    EXPECT_EQ(r.dropped, 0);
    if (!r.feasible) continue;
    for (const Disc& n : neighbours) {  // feasible: no contact of the bodies within the reaction time
      const CollisionPrediction p =
          predict_collision(self.position - n.position, r.velocity - n.velocity, self.radius + n.radius);
      if (p.contact && p.first_contact >= 0) {
        EXPECT_GE(p.first_contact, kReactionTime - 1e-9) << "trial " << trial;
      }
    }
  }
}

TEST(ReactiveProperties, SameProblemSameAnswer) {
  const SelfAgent self = walking({0, 0}, {1.3, 0});
  const std::vector<Disc> others{{{2, 0.1}, {-1, 0}, 0.3}, {{2, -1}, {0, 1}, 0.3}};
  const Vec2 first = solve(self, others).velocity;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(solve(self, others).velocity, first);
}

// ---- Bad input -------------------------------------------------------------------

TEST(ReactiveBadInput, NonFiniteSelfGivesZero) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    SelfAgent self = walking({0, 0}, {1, 0});
    self.position.x() = bad;
    EXPECT_EQ(solve(self).velocity, Vec2::Zero());
    self = walking({0, 0}, {1, 0});
    self.velocity.y() = bad;
    EXPECT_EQ(solve(self).velocity, Vec2::Zero());
    self = walking({0, 0}, {1, 0});
    self.preferred_velocity.x() = bad;
    EXPECT_EQ(solve(self).velocity, Vec2::Zero());
    self = walking({0, 0}, {1, 0});
    self.radius = bad;
    EXPECT_EQ(solve(self).velocity, Vec2::Zero());
    self = walking({0, 0}, {1, 0});
    self.max_speed = bad;
    EXPECT_EQ(solve(self).velocity, Vec2::Zero());
  }
}

TEST(ReactiveBadInput, NonFiniteNeighboursAndWallsAreSkipped) {
  const SelfAgent self = walking({0, 0}, {1.3, 0});
  const std::vector<Disc> bad{{{kNaN, 0}, {0, 0}, 0.3}, {{1, 0}, {kInf, 0}, 0.3}, {{1, 0}, {0, 0}, kNaN}};
  const std::vector<Segment2> bad_walls{{{kNaN, 0}, {1, 1}}};
  const LocalResult r = solve(self, bad, bad_walls);
  EXPECT_NEAR((r.velocity - Vec2(1.3, 0)).norm(), 0.0, 1e-12) << "as if alone";
  EXPECT_TRUE(r.feasible);
}

TEST(ReactiveBadInput, NeighbourAtTheSamePointGivesAFiniteEscape) {
  for (const Vec2& v : {Vec2(0, 0), Vec2(1.3, 0)}) {
    const SelfAgent self = walking({0, 0}, v);
    const LocalResult r = solve(self, {Disc{{0, 0}, {0, 0}, 0.3}});
    ASSERT_TRUE(finite(r.velocity));
    EXPECT_LE(r.velocity.norm(), self.max_speed + 1e-12);
  }
  SelfAgent self = walking({0, 0}, {1.3, 0});
  const LocalResult moving = solve(self, {Disc{{0, 0}, {-1.3, 0}, 0.3}});
  ASSERT_TRUE(finite(moving.velocity));
}

TEST(ReactiveBadInput, ZeroOrNegativeRadiusIsAPoint) {
  for (const double radius : {0.0, -1.0}) {
    SelfAgent self = walking({0, 0}, {1.3, 0}, radius);
    const LocalResult alone = solve(self);
    EXPECT_NEAR((alone.velocity - Vec2(1.3, 0)).norm(), 0.0, 1e-12);
    const Disc ahead{{2, 0}, {-1.3, 0}, radius};
    const LocalResult r = solve(self, {ahead});
    ASSERT_TRUE(finite(r.velocity));
    // Both points: the reaction still keeps the security distance free.
    EXPECT_FALSE(predict_collision(self.position - ahead.position, r.velocity - ahead.velocity, 0.05).contact);
  }
}

TEST(ReactiveBadInput, DegenerateWallAndZeroTimeStep) {
  SelfAgent self = walking({0, 0}, {1, 0});
  const LocalResult point_wall = solve(self, {}, {Segment2{{0.6, 0}, {0.6, 0}}});
  ASSERT_TRUE(finite(point_wall.velocity));
  EXPECT_GE(predict_wall_contact(self.position, point_wall.velocity, Segment2{{0.6, 0}, {0.6, 0}}, 0.3),
            kReactionTime - 1e-9);
  AvoidanceParams frozen;
  frozen.dt = 0;  // no velocity change allowed
  self.preferred_velocity = {0, 1};
  EXPECT_EQ(solve(self, {}, {}, frozen).velocity, Vec2(1, 0));
  frozen.dt = kNaN;
  EXPECT_TRUE(finite(solve(self, {}, {}, frozen).velocity));
}

}  // namespace
}  // namespace throng::crowd
