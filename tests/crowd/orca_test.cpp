#include "throng/crowd/orca.hpp"

#include "throng/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace throng::crowd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Slack for "touching is not overlapping" [m].
constexpr double kContactSlack = 1e-6;

// --- Independent geometry (does not use the solver's construction) --------

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
  const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

double segment_segment_distance(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  if (segments_cross(p, q, a, b)) return 0;
  return std::min({point_segment_distance(p, a, b), point_segment_distance(q, a, b), point_segment_distance(a, p, q),
                   point_segment_distance(b, p, q)});
}

// Closest distance of two discs' centres over [0, horizon] with constant velocities.
double closest_approach(const Vec2& relative_position, const Vec2& relative_velocity, double horizon) {
  const double speed_sq = relative_velocity.squaredNorm();
  const double t = speed_sq > 0 ? std::clamp(relative_position.dot(relative_velocity) / speed_sq, 0.0, horizon) : 0.0;
  return (relative_position - t * relative_velocity).norm();
}

// --- Problems and a tiny simulator ------------------------------------------

SelfAgent agent_at(Vec2 position, Vec2 velocity, Vec2 preferred) {
  SelfAgent a;
  a.position = position;
  a.velocity = velocity;
  a.preferred_velocity = preferred;
  return a;
}

LocalResult solve(const SelfAgent& self, const std::vector<Disc>& neighbours, const std::vector<Segment2>& walls = {},
                  const AvoidanceParams& params = {}) {
  LocalProblem problem;
  problem.self = self;
  problem.neighbours = neighbours;
  problem.walls = walls;
  return orca_velocity(problem, params);
}

struct Walker {
  Vec2 position;
  Vec2 goal;
  double preferred_speed = 1.3;
  double radius = 0.5;
  Vec2 velocity = Vec2::Zero();
};

struct SimulationRecord {
  double min_agent_gap = kInf;  // smallest |pi − pj| − ri − rj seen
  double min_wall_gap = kInf;   // smallest distance to a wall minus the radius
  int infeasible_steps = 0;
};

Vec2 toward_goal(const Walker& w, double dt) {
  const Vec2 to_goal = w.goal - w.position;
  const double distance = to_goal.norm();
  if (distance < 1e-12) return Vec2::Zero();
  return to_goal / distance * std::min(w.preferred_speed, distance / dt);
}

// Every walker solved against all others (nearest first) from the same
// state, then p += v·dt.
SimulationRecord simulate(std::vector<Walker>& walkers, const std::vector<Segment2>& walls, int steps,
                          const AvoidanceParams& params = {}) {
  SimulationRecord run;
  std::vector<Vec2> next(walkers.size());
  for (int step = 0; step < steps; ++step) {
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      std::vector<std::size_t> order;
      for (std::size_t j = 0; j < walkers.size(); ++j)
        if (j != i) order.push_back(j);
      std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return (walkers[x].position - walkers[i].position).squaredNorm() <
               (walkers[y].position - walkers[i].position).squaredNorm();
      });
      std::vector<Disc> discs;
      for (std::size_t j : order) discs.push_back({walkers[j].position, walkers[j].velocity, walkers[j].radius});
      SelfAgent self = agent_at(walkers[i].position, walkers[i].velocity, toward_goal(walkers[i], params.dt));
      self.radius = walkers[i].radius;
      const LocalResult result = solve(self, discs, walls, params);
      if (!result.feasible) ++run.infeasible_steps;
      next[i] = result.velocity;
    }
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      walkers[i].velocity = next[i];
      walkers[i].position += next[i] * params.dt;
    }
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      for (std::size_t j = i + 1; j < walkers.size(); ++j)
        run.min_agent_gap = std::min(run.min_agent_gap, (walkers[i].position - walkers[j].position).norm() -
                                                            walkers[i].radius - walkers[j].radius);
      for (const Segment2& wall : walls)
        run.min_wall_gap =
            std::min(run.min_wall_gap, point_segment_distance(walkers[i].position, wall.a, wall.b) - walkers[i].radius);
    }
  }
  return run;
}

// --- Basic behaviour ----------------------------------------------------------

TEST(Orca, NoNeighboursKeepsPreferredVelocityClampedToMaxSpeed) {
  const LocalResult slow = solve(agent_at({0, 0}, {0, 0}, {1, 0.5}), {});
  EXPECT_TRUE(slow.feasible);
  EXPECT_DOUBLE_EQ(slow.velocity.x(), 1);
  EXPECT_DOUBLE_EQ(slow.velocity.y(), 0.5);
  const LocalResult fast = solve(agent_at({0, 0}, {0, 0}, {3, 4}), {});  // max_speed 2
  EXPECT_NEAR(fast.velocity.x(), 1.2, 1e-12);
  EXPECT_NEAR(fast.velocity.y(), 1.6, 1e-12);
  EXPECT_EQ(fast.halvings, 0);
  EXPECT_EQ(fast.dropped, 0);
}

TEST(Orca, KeepsPreferredVelocityWhenNothingIsInTheWay) {
  // A neighbour behind, walking away; a wall far to the side, parallel.
  const std::vector<Disc> behind{{{-2, 0}, {-1, 0}, 0.5}};
  const std::vector<Segment2> side{{{-5, 3}, {5, 3}}};
  const LocalResult r = solve(agent_at({0, 0}, {1, 0}, {1.3, 0}), behind, side);
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.velocity.x(), 1.3, 1e-12);
  EXPECT_NEAR(r.velocity.y(), 0, 1e-12);
}

TEST(Orca, DispatchAndRepeatAreIdentical) {
  const std::vector<Disc> discs{{{1.5, 0.2}, {-1, 0}, 0.5}, {{0, 2}, {0, -1}, 0.4}};
  LocalProblem problem;
  problem.self = agent_at({0, 0}, {1, 0}, {1.3, 0});
  problem.neighbours = discs;
  const LocalResult a = orca_velocity(problem, {});
  const LocalResult b = solve_local(LocalModel::orca, problem, {});
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_NE(a.velocity, problem.self.preferred_velocity);  // it did avoid
}

// --- Scenarios ----------------------------------------------------------------

// Exactly collinear encounters make ORCA (as RVO2) only slow down: the
// nearest point of the velocity obstacle is on its cut-off. The scenarios
// therefore start a few centimetres off the line, as any real crowd does.
TEST(Orca, ExactlyCollinearHeadOnOnlySlowsDown) {
  std::vector<Walker> w{{{-5, 0}, {5, 0}}, {{5, 0}, {-5, 0}}};
  const SimulationRecord run = simulate(w, {}, 300);
  EXPECT_GE(run.min_agent_gap, -kContactSlack);
  EXPECT_EQ(w[0].position.y(), 0);
  EXPECT_LT(w[0].position.x(), -0.5 + 1e-3);
  EXPECT_NEAR(w[0].position.x(), -w[1].position.x(), 1e-12);  // symmetric to the bit
}

TEST(Orca, HeadOnAgentsPassWithoutOverlapAndReachGoals) {
  std::vector<Walker> w{{{-5, -0.02}, {5, -0.02}}, {{5, 0.02}, {-5, 0.02}}};
  const SimulationRecord run = simulate(w, {}, 300);
  EXPECT_GE(run.min_agent_gap, -kContactSlack);
  EXPECT_EQ(run.infeasible_steps, 0);
  EXPECT_LT((w[0].position - w[0].goal).norm(), 0.05);
  EXPECT_LT((w[1].position - w[1].goal).norm(), 0.05);
}

TEST(Orca, CrossingAtRightAngles) {
  std::vector<Walker> w{{{-5, 0}, {5, 0}}, {{0.05, -5}, {0.05, 5}}};
  const SimulationRecord run = simulate(w, {}, 300);
  EXPECT_GE(run.min_agent_gap, -kContactSlack);
  EXPECT_LT(run.min_agent_gap, 0.5);  // they did meet
  EXPECT_LT((w[0].position - w[0].goal).norm(), 0.05);
  EXPECT_LT((w[1].position - w[1].goal).norm(), 0.05);
}

TEST(Orca, OvertakesASlowerAgent) {
  std::vector<Walker> w{{{-4, 0}, {8, 0}, 1.5}, {{-2, 0.05}, {30, 0.05}, 0.5}};
  const SimulationRecord run = simulate(w, {}, 150);
  EXPECT_GE(run.min_agent_gap, -kContactSlack);
  EXPECT_LT((w[0].position - w[0].goal).norm(), 0.05);
  EXPECT_GT(w[0].position.x(), w[1].position.x() + 1);  // ahead now
}

TEST(Orca, SqueezedBetweenWallAndAgentStaysOutOfTheWall) {
  // A walks 5 cm from a wall; B comes the other way, overlapping A's lane.
  const std::vector<Segment2> walls{{{-10, 0}, {10, 0}}};
  std::vector<Walker> w{{{-5, 0.55}, {5, 0.55}}, {{5, 1.3}, {-5, 1.3}}};
  const SimulationRecord run = simulate(w, walls, 300);
  EXPECT_GE(run.min_wall_gap, -kContactSlack);
  EXPECT_GE(run.min_agent_gap, -kContactSlack);
  EXPECT_LT((w[0].position - w[0].goal).norm(), 0.05);
  EXPECT_LT((w[1].position - w[1].goal).norm(), 0.05);
}

TEST(Orca, WalkingStraightAtAWallStopsWithoutPenetrating) {
  const std::vector<Segment2> walls{{{-3, 2}, {3, 2}}};
  std::vector<Walker> w{{{0, 0}, {0, 5}}};
  const SimulationRecord run = simulate(w, walls, 100);
  EXPECT_GE(run.min_wall_gap, -kContactSlack);
  EXPECT_LT(run.min_wall_gap, 0.05);  // it did come close
  EXPECT_NEAR(w[0].position.x(), 0, 1e-9);
  EXPECT_LT(w[0].velocity.norm(), 0.01);  // stopped
}

TEST(Orca, WalkingObliquelyAtAWallSlidesAlongIt) {
  const std::vector<Segment2> walls{{{-3, 2}, {10, 2}}};
  std::vector<Walker> w{{{0, 0}, {8, 5}}};
  const SimulationRecord run = simulate(w, walls, 100);
  EXPECT_GE(run.min_wall_gap, -kContactSlack);
  EXPECT_GT(w[0].position.x(), 5);  // slid along the wall towards the goal's side
  EXPECT_LT(w[0].position.y(), 1.5 + kContactSlack);
}

TEST(Orca, WalksAroundTheEndOfAWall) {
  // The straight path clips the end of a short wall; the other runs into a post.
  const std::vector<Segment2> walls{{{-1, 2}, {1, 2}}, {{3, -1.05}, {3, -1.05}}};
  std::vector<Walker> w{{{0, 0}, {2.5, 4}}, {{1, -1}, {6, -1}}};
  const SimulationRecord run = simulate(w, walls, 300);
  EXPECT_GE(run.min_wall_gap, -kContactSlack);
  EXPECT_LT((w[0].position - w[0].goal).norm(), 0.05);
  EXPECT_LT((w[1].position - w[1].goal).norm(), 0.05);
}

TEST(Orca, OverlappingAgentsSeparateWithinOneStep) {
  std::vector<Walker> w{{{-0.4, 0}, {-0.4, 0}}, {{0.4, 0}, {0.4, 0}}};  // 0.2 m overlap, both standing
  simulate(w, {}, 1);
  EXPECT_GE((w[0].position - w[1].position).norm(), 1 - 1e-9);
}

TEST(Orca, InfeasibleCrowdFallsBackAndKeepsTheWallHard) {
  const std::vector<Segment2> walls{{{-5, -1}, {5, -1}}};
  std::vector<Disc> ring;
  for (int k = 0; k < 8; ++k) {
    const double angle = std::numbers::pi * (0.1 + 0.8 * k / 7.0);  // the upper half
    const Vec2 dir(std::cos(angle), std::sin(angle));
    ring.push_back({1.05 * dir, -2 * dir, 0.5});
  }
  const SelfAgent self = agent_at({0, 0}, {0, 0}, {0, 0});
  const LocalResult r = solve(self, ring, walls);
  EXPECT_FALSE(r.feasible);
  ASSERT_TRUE(r.velocity.allFinite());
  EXPECT_LE(r.velocity.norm(), self.max_speed + 1e-9);
  const AvoidanceParams params;
  EXPECT_GE(segment_segment_distance(self.position, self.position + params.wall_time_horizon * r.velocity, walls[0].a,
                                     walls[0].b),
            self.radius - kContactSlack);
}

// --- Property tests -----------------------------------------------------------

struct RandomCase {
  SelfAgent self;
  std::vector<Disc> neighbours;
  std::vector<Segment2> walls;
};

Vec2 random_vector(Rng& rng, double max_length) {
  const double angle = rng.uniform(0, 2 * std::numbers::pi);
  return rng.uniform(0, max_length) * Vec2(std::cos(angle), std::sin(angle));
}

RandomCase random_case(Rng& rng, int max_walls) {
  RandomCase c;
  c.self = agent_at(random_vector(rng, 1), random_vector(rng, 1.5), random_vector(rng, 2.2));
  c.self.radius = rng.uniform(0.2, 0.6);
  c.self.max_speed = rng.uniform(1, 2.5);
  const int count = 1 + static_cast<int>(rng.below(8));
  for (int k = 0; k < count; ++k) {
    Disc d;
    d.radius = rng.uniform(0.2, 0.6);
    const double angle = rng.uniform(0, 2 * std::numbers::pi);
    const double distance = rng.uniform(c.self.radius + d.radius + 0.02, 5);
    d.position = c.self.position + distance * Vec2(std::cos(angle), std::sin(angle));
    d.velocity = random_vector(rng, 1.5);
    c.neighbours.push_back(d);
  }
  std::sort(c.neighbours.begin(), c.neighbours.end(), [&](const Disc& x, const Disc& y) {
    return (x.position - c.self.position).norm() < (y.position - c.self.position).norm();
  });
  const int walls = max_walls > 0 ? static_cast<int>(rng.below(static_cast<std::uint64_t>(max_walls) + 1)) : 0;
  while (static_cast<int>(c.walls.size()) < walls) {
    const Segment2 s{c.self.position + random_vector(rng, 4), c.self.position + random_vector(rng, 4)};
    if (point_segment_distance(c.self.position, s.a, s.b) > c.self.radius + 0.02) c.walls.push_back(s);
  }
  return c;
}

// With A's change counted twice (B keeps its velocity), the pair must not
// touch within the horizon; walls (non-reciprocal) must not be reached with
// v itself within the wall horizon.
void expect_collision_free(const RandomCase& c, const Vec2& v, const AvoidanceParams& params) {
  for (const Disc& b : c.neighbours) {
    const Vec2 doubled_relative = 2 * v - c.self.velocity - b.velocity;
    EXPECT_GE(closest_approach(b.position - c.self.position, doubled_relative, params.time_horizon),
              c.self.radius + b.radius - kContactSlack);
  }
  for (const Segment2& w : c.walls)
    EXPECT_GE(segment_segment_distance(c.self.position, c.self.position + params.wall_time_horizon * v, w.a, w.b),
              c.self.radius - kContactSlack);
}

TEST(OrcaProperty, FeasibleResultsAvoidEveryNeighbourAndWall) {
  Rng rng(20240611, 1);
  const AvoidanceParams params;
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomCase c = random_case(rng, 3);
    const LocalResult r = solve(c.self, c.neighbours, c.walls, params);
    ASSERT_TRUE(r.velocity.allFinite());
    EXPECT_LE(r.velocity.norm(), c.self.max_speed + 1e-9);
    if (!r.feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    SCOPED_TRACE(trial);
    expect_collision_free(c, r.velocity, params);
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 0);  // the 3D program was exercised too
}

TEST(OrcaProperty, WallsAloneAreAlwaysRespected) {
  // Walls only, the agent outside every capsule: standing still is always
  // admissible, so the program must be feasible and collision-free.
  Rng rng(7, 2);
  const AvoidanceParams params;
  for (int trial = 0; trial < 2000; ++trial) {
    RandomCase c = random_case(rng, 4);
    c.neighbours.clear();
    const LocalResult r = solve(c.self, c.neighbours, c.walls, params);
    SCOPED_TRACE(trial);
    ASSERT_TRUE(r.feasible);
    EXPECT_LE(r.velocity.norm(), c.self.max_speed + 1e-9);
    expect_collision_free(c, r.velocity, params);
  }
}

TEST(OrcaProperty, SafePreferredVelocityIsKept) {
  // Walls only, current velocity = preferred: when that velocity reaches no
  // wall within the horizon (checked independently), no half-plane may cut it.
  Rng rng(99, 3);
  const AvoidanceParams params;
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    RandomCase c = random_case(rng, 3);
    c.neighbours.clear();
    c.self.velocity = c.self.preferred_velocity;
    if (c.self.preferred_velocity.norm() > c.self.max_speed) continue;
    bool safe = true;
    for (const Segment2& w : c.walls)
      safe = safe &&
             segment_segment_distance(c.self.position, c.self.position + params.wall_time_horizon * c.self.velocity,
                                      w.a, w.b) > c.self.radius + 1e-6;
    if (!safe) continue;
    ++checked;
    const LocalResult r = solve(c.self, c.neighbours, c.walls, params);
    EXPECT_NEAR((r.velocity - c.self.preferred_velocity).norm(), 0, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(checked, 500);
}

// --- Bad input ----------------------------------------------------------------

TEST(OrcaRobustness, NonFiniteSelfGivesZero) {
  const std::vector<Disc> one{{{2, 0}, {0, 0}, 0.5}};
  for (int field = 0; field < 6; ++field) {
    SelfAgent self = agent_at({0, 0}, {1, 0}, {1, 0});
    const double bad = field % 2 ? kInf : kNaN;
    switch (field) {
      case 0:
        self.position.x() = bad;
        break;
      case 1:
        self.velocity.y() = bad;
        break;
      case 2:
        self.preferred_velocity.x() = bad;
        break;
      case 3:
        self.radius = bad;
        break;
      case 4:
        self.max_speed = bad;
        break;
      default:
        self.max_speed = -bad;
        break;
    }
    const LocalResult r = solve(self, one);
    EXPECT_EQ(r.velocity, Vec2::Zero()) << "field " << field;
  }
}

TEST(OrcaRobustness, NonFiniteNeighboursAndWallsAreSkipped) {
  const SelfAgent self = agent_at({0, 0}, {1, 0}, {1.3, 0});
  const std::vector<Disc> good{{{1.5, 0.3}, {-1, 0}, 0.5}};
  const std::vector<Segment2> wall{{{-3, 1}, {3, 1}}};
  const LocalResult reference = solve(self, good, wall);
  std::vector<Disc> with_bad{{{kNaN, 0}, {0, 0}, 0.5}, good[0], {{1, 0}, {kInf, 0}, 0.5}, {{1, 1}, {0, 0}, kNaN}};
  std::vector<Segment2> walls_bad{{{kNaN, 0}, {1, 0}}, wall[0], {{0, 0}, {0, -kInf}}};
  const LocalResult r = solve(self, with_bad, walls_bad);
  EXPECT_EQ(r.velocity, reference.velocity);
  EXPECT_EQ(r.feasible, reference.feasible);
  EXPECT_NE(reference.velocity, self.preferred_velocity);  // the good ones matter
}

TEST(OrcaRobustness, CoincidentNeighbourGivesDeterministicEscape) {
  const std::vector<Disc> same{{{0, 0}, {0, 0}, 0.5}};
  const SelfAgent self = agent_at({0, 0}, {0, 0}, {0, 0});
  const LocalResult a = solve(self, same);
  const LocalResult b = solve(self, same);
  ASSERT_TRUE(a.velocity.allFinite());
  EXPECT_GT(a.velocity.norm(), 0.1);
  EXPECT_LE(a.velocity.norm(), self.max_speed + 1e-9);
  EXPECT_EQ(a.velocity, b.velocity);
  // Two agents told apart only by a tiny velocity difference leave in
  // opposite directions.
  const SelfAgent first = agent_at({1, 1}, {0, 0}, {0, 0});
  const SelfAgent second = agent_at({1, 1}, {0, 1e-13}, {0, 0});
  const Vec2 v1 = solve(first, {{second.position, second.velocity, 0.5}}).velocity;
  const Vec2 v2 = solve(second, {{first.position, first.velocity, 0.5}}).velocity;
  EXPECT_LT(v1.dot(v2), 0);
}

TEST(OrcaRobustness, ZeroAndNegativeRadiiStayFinite) {
  const std::vector<Disc> discs{
      {{0, 0}, {0, 0}, 0}, {{1, 0}, {-1, 0}, -1}, {{0, 1}, {0, -1}, 0}, {{2, 2}, {0, 0}, -0.5}};
  const std::vector<Segment2> walls{{{0, 0}, {0, 0}}, {{-1, 0.5}, {1, 0.5}}};
  for (double radius : {0.0, -1.0, 0.5}) {
    SelfAgent self = agent_at({0, 0}, {1, 0}, {1, 1});
    self.radius = radius;
    const LocalResult r = solve(self, discs, walls);
    EXPECT_TRUE(r.velocity.allFinite()) << radius;
    EXPECT_LE(r.velocity.norm(), self.max_speed + 1e-9);
  }
}

TEST(OrcaRobustness, NegativeOrZeroMaxSpeedStandsStill) {
  SelfAgent self = agent_at({0, 0}, {1, 0}, {1, 0});
  for (double max_speed : {0.0, -1.0}) {
    self.max_speed = max_speed;
    const LocalResult r = solve(self, {{{1.2, 0}, {-1, 0}, 0.5}});
    EXPECT_EQ(r.velocity, Vec2::Zero());
  }
}

TEST(OrcaRobustness, AgentOnAWallLineLeavesIt) {
  const std::vector<Segment2> wall{{{-1, 0}, {1, 0}}};
  const LocalResult r = solve(agent_at({0, 0}, {0, 0}, {1, 0}), {}, wall);
  ASSERT_TRUE(r.velocity.allFinite());
  EXPECT_FALSE(r.feasible);  // leaving 0.5 m within one step needs 5 m/s
  EXPECT_GT(r.velocity.y(), 1.9);
}

TEST(OrcaRobustness, ParallelConstraintsAreHandled) {
  const AvoidanceParams params;
  // A corridor: the two walls give antiparallel lines; the preferred velocity
  // heads into the upper wall.
  RandomCase corridor;
  corridor.self = agent_at({0, 0}, {1.3, 1}, {1.3, 1});
  corridor.walls = {{{-10, 1}, {10, 1}}, {{-10, -1}, {10, -1}}};
  const LocalResult r = solve(corridor.self, {}, corridor.walls);
  EXPECT_TRUE(r.feasible);
  EXPECT_GT(r.velocity.x(), 1);
  expect_collision_free(corridor, r.velocity, params);

  // A duplicated neighbour gives identical lines: same answer as one.
  const Disc ahead{{1.6, 0.1}, {-1, 0}, 0.5};
  const SelfAgent self = agent_at({0, 0}, {1, 0}, {1.3, 0});
  const LocalResult once = solve(self, {ahead});
  const LocalResult twice = solve(self, {ahead, ahead});
  EXPECT_TRUE(twice.feasible);
  EXPECT_NEAR((once.velocity - twice.velocity).norm(), 0, 1e-12);

  // A corridor narrower than the agent: the walls alone conflict.
  const std::vector<Segment2> narrow{{{-10, 0.4}, {10, 0.4}}, {{-10, -0.4}, {10, -0.4}}};
  const LocalResult squeezed = solve(agent_at({0, 0}, {1, 0}, {1, 0}), {ahead}, narrow);
  EXPECT_FALSE(squeezed.feasible);
  ASSERT_TRUE(squeezed.velocity.allFinite());
  EXPECT_NEAR(squeezed.velocity.y(), 0, 1e-9);
}

}  // namespace
}  // namespace throng::crowd
