#include "clearpath_detail.hpp"
#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/clearpath.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace throng::crowd {
namespace {

using clearpath::PieceOptions;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

SelfAgent agent_at(Vec2 p, Vec2 v, Vec2 pref, double r = 0.5, double vmax = 2.0) {
  return {p, v, pref, r, vmax, 50.0};
}

LocalResult solve(const SelfAgent& self, const std::vector<Disc>& others, const std::vector<Segment2>& walls = {},
                  bool cp1 = true, AvoidanceParams params = {}) {
  return clearpath_velocity({self, others, walls}, params, cp1);
}

// --- A tiny simulation: every agent sees every other, nearest first. ------

struct Walker {
  Vec2 p, v, goal;
  double r = 0.5, speed = 1.5;
};

struct RunResult {
  int collisions = 0;      // pair-steps closer than r_i + r_j − 1e-4
  int wall_hits = 0;       // agent-steps closer than r − 1e-4 to a wall
  bool all_arrived = false;
  int steps = 0;
};

double distance_to_segment(const Vec2& p, const Segment2& s) {
  const Vec2 d = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (s.a + t * d - p).norm();
}

// The full parallel path: solve_velocities over all agents (with
// ClearPath-1's clearance pass), every other agent a neighbour.
RunResult simulate(const std::vector<Walker>& walkers, const std::vector<Segment2>& walls, bool cp1,
                   int max_steps = 2000) {
  AvoidanceParams params;
  AgentState agents;
  for (const Walker& w : walkers) {
    AgentParams a;
    a.position = w.p;
    a.radius = w.r;
    a.preferred_speed = w.speed;
    a.max_speed = 2.0;
    a.max_acceleration = 50.0;
    agents.add(a);
  }
  const WallIndex wall_index(walls);
  RunResult run;
  NeighbourLists lists;
  std::vector<Vec2> next;
  for (run.steps = 0; run.steps < max_steps; ++run.steps) {
    bool arrived = true;
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      const Vec2 to_goal = walkers[i].goal - Vec2(agents.px[i], agents.py[i]);
      const double dist = to_goal.norm();
      if (dist > walkers[i].r) arrived = false;
      const Vec2 pref = dist > 1e-9 ? Vec2(to_goal * std::min(1.0, walkers[i].speed / dist)) : Vec2::Zero();
      agents.pref_vx[i] = pref.x();
      agents.pref_vy[i] = pref.y();
    }
    if (arrived) {
      run.all_arrived = true;
      break;
    }
    nearest_neighbours(agents, {walkers.size(), 1e9}, lists);
    solve_velocities(cp1 ? LocalModel::clearpath1 : LocalModel::clearpath2, agents, lists, &wall_index, params, next);
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      agents.vx[i] = next[i].x();
      agents.vy[i] = next[i].y();
      agents.px[i] += next[i].x() * params.dt;
      agents.py[i] += next[i].y() * params.dt;
    }
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      const Vec2 pi(agents.px[i], agents.py[i]);
      for (std::size_t j = i + 1; j < walkers.size(); ++j)
        if ((pi - Vec2(agents.px[j], agents.py[j])).norm() < walkers[i].r + walkers[j].r - 1e-4) ++run.collisions;
      for (const Segment2& s : walls)
        if (distance_to_segment(pi, s) < walkers[i].r - 1e-4) ++run.wall_hits;
    }
  }
  return run;
}

// --- Independent checks of a solution ------------------------------------

// Earliest t >= 0 at which |p − t·w| < R (p relative position, w relative
// velocity), +inf if never; 0 if already closer. Grazing (a double root at
// exactly R, which is what a velocity on a cone side does) is no contact.
double contact_time(const Vec2& p, const Vec2& w, double R_exact) {
  const double R = R_exact - 1e-7;
  const double c = p.squaredNorm() - R * R;
  if (c <= 0) return 0;
  const double a = w.squaredNorm(), b = p.dot(w);
  if (a == 0 || b <= 0) return std::numeric_limits<double>::infinity();
  const double disc = b * b - a * c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  return (b - std::sqrt(disc)) / a;
}

// Distance between the segments [p0, p1] and [q0, q1] (sampled finely:
// independent of the solver's algebra).
double path_to_wall(const Vec2& p0, const Vec2& p1, const Segment2& wall) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 2000; ++k) best = std::min(best, distance_to_segment(p0 + (p1 - p0) * (k / 2000.0), wall));
  return best;
}

// --- Hand-computed constraint geometry ------------------------------------

TEST(ClearPathPieces, TruncatedConeOfAStandingPairMatchesHandComputation) {
  // A at 0, B at (4, 0), radii 0.5, both standing, ΔT = 2: R = 1, half
  // angle asin(1/4), truncation at (d − R)/(2ΔT) = 0.75 m/s along x.
  const SelfAgent a = agent_at({0, 0}, {0, 0}, {0, 0});
  const Disc b{{4, 0}, {0, 0}, 0.5};
  PieceOptions options;
  options.consistent_side = false;
  const auto cone = clearpath::agent_piece(a, b, options);
  ASSERT_EQ(cone.count, 3);
  EXPECT_TRUE(cone.contains({1.0, 0.0}));
  EXPECT_FALSE(cone.contains({0.74, 0.0}));                        // before the truncation line
  EXPECT_TRUE(cone.contains({0.76, 0.0}));
  const double alpha = std::asin(0.25);
  EXPECT_TRUE(cone.contains(Vec2(std::cos(alpha - 0.01), std::sin(alpha - 0.01)) * 1.5));
  EXPECT_FALSE(cone.contains(Vec2(std::cos(alpha + 0.01), std::sin(alpha + 0.01)) * 1.5));
  EXPECT_FALSE(cone.contains({-1.0, 0.0}));
}

TEST(ClearPathPieces, ConsistentSideForbidsTheWrongHalfBeyondTheTruncation) {
  const SelfAgent a = agent_at({0, 0}, {1, 0.2}, {1, 0});  // moving to the left of B
  const Disc b{{4, 0}, {0, 0}, 0.5};
  PieceOptions options;
  const auto piece = clearpath::agent_piece(a, b, options);
  ASSERT_EQ(piece.count, 2);
  // apex (0.5, 0.1); relative velocity left of p_AB: pass left.
  EXPECT_TRUE(piece.contains(Vec2(0.5, 0.1) + Vec2(1.5, -0.5)));   // right of the cone, beyond T: forbidden
  EXPECT_FALSE(piece.contains(Vec2(0.5, 0.1) + Vec2(1.5, 0.6)));   // left of the cone: allowed
  EXPECT_FALSE(piece.contains(Vec2(0.5, 0.1) + Vec2(0.3, -0.5)));  // before T: allowed on either side
}

TEST(ClearPathPieces, BothAgentsOfAPairChooseTheSameSide) {
  Rng rng(11, 0);
  for (int trial = 0; trial < 1000; ++trial) {
    const SelfAgent a = agent_at({rng.uniform(-5, 5), rng.uniform(-5, 5)}, {rng.uniform(-2, 2), rng.uniform(-2, 2)}, Vec2::Zero());
    const SelfAgent b = agent_at({rng.uniform(-5, 5), rng.uniform(-5, 5)}, {rng.uniform(-2, 2), rng.uniform(-2, 2)}, Vec2::Zero());
    if ((a.position - b.position).norm() <= 1.0) continue;
    const auto pa = clearpath::agent_piece(a, {b.position, b.velocity, b.radius}, {});
    const auto pb = clearpath::agent_piece(b, {a.position, a.velocity, a.radius}, {});
    // Mirror images: w allowed for A iff −w (about the shared apex) is allowed for B.
    const Vec2 apex = (a.velocity + b.velocity) / 2;
    for (int k = 0; k < 20; ++k) {
      const Vec2 w(rng.uniform(-3, 3), rng.uniform(-3, 3));
      EXPECT_EQ(pa.contains(apex + w, 0), pb.contains(apex - w, 0));
    }
  }
}

TEST(ClearPathPieces, WallConeCoversTheCapsuleSeenFromTheAgent) {
  const SelfAgent a = agent_at({0, 0}, {0, 0}, {0, 0});
  const Segment2 wall{{2, -1}, {2, 1}};
  PieceOptions options;
  options.wall_time_horizon = 1.0;
  const auto piece = clearpath::wall_piece(a, wall, options);
  ASSERT_EQ(piece.count, 3);
  EXPECT_TRUE(piece.contains({1.6, 0}));    // reaches x = 1.5 within 1 s
  EXPECT_FALSE(piece.contains({1.4, 0}));   // does not
  EXPECT_TRUE(piece.contains({2.0, 1.2}));  // towards the end disc
  EXPECT_FALSE(piece.contains({2.0, 2.0}));
  EXPECT_FALSE(piece.contains({-2.0, 0}));
}

TEST(ClearPathLimits, ClampStaysInTheLensAndKeepsReachableTargets) {
  clearpath::VelocityLimits limits{2.0, {1.5, 0}, 0.5, true};
  EXPECT_EQ(clearpath::clamp_to_limits({1.6, 0.1}, limits), Vec2(1.6, 0.1));
  Rng rng(5, 0);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 t(rng.uniform(-4, 4), rng.uniform(-4, 4));
    const Vec2 v = clearpath::clamp_to_limits(t, limits);
    EXPECT_LE(v.norm(), 2.0 + 1e-9);
    EXPECT_LE((v - limits.current).norm(), 0.5 + 1e-9);
    // No lens point on a fine grid is closer to the target.
    for (double x = 1.0; x <= 2.0; x += 0.05)
      for (double y = -0.5; y <= 0.5; y += 0.05) {
        const Vec2 q(x, y);
        if (q.norm() <= 2.0 && (q - limits.current).norm() <= 0.5) {
          EXPECT_GE((q - t).norm(), (v - t).norm() - 1e-9);
        }
      }
  }
}

// --- The solver ------------------------------------------------------------

TEST(ClearPath, KeepsThePreferredVelocityWhenNothingIsInTheWay) {
  const auto r = solve(agent_at({0, 0}, {1, 0}, {1.2, 0}), {{{0, 5}, {0, 0}, 0.5}});
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.velocity, Vec2(1.2, 0));
}

TEST(ClearPath, ClampsToMaxSpeedWithoutNeighbours) {
  const auto r = solve(agent_at({0, 0}, {1.9, 0}, {5, 0}), {});
  EXPECT_NEAR(r.velocity.norm(), 2.0, 1e-12);
}

TEST(ClearPath, HeadOnDeviatesToOneSideAndTheAnswerLiesOnTheBoundary) {
  const SelfAgent a = agent_at({0, 0}, {1.5, 0}, {1.5, 0});
  const std::vector<Disc> b{{{3, 0}, {-1.5, 0}, 0.5}};
  for (bool cp1 : {true, false}) {
    const auto r = solve(a, b, {}, cp1);
    ASSERT_TRUE(r.feasible);
    EXPECT_GT(std::abs(r.velocity.y()), 0.1);
    // Reciprocal check: with B mirroring the change, no contact within ΔT.
    const Vec2 apex = (a.velocity + b[0].velocity) / 2;
    EXPECT_GE(contact_time(b[0].position - a.position, 2 * (r.velocity - apex), 1.0), 2.0 - 1e-6);
    // Closest: a slightly smaller deviation would collide.
    const Vec2 closer = r.velocity + (a.preferred_velocity - r.velocity) * 0.01;
    EXPECT_LT(contact_time(b[0].position - a.position, 2 * (closer - apex), 1.0 + AvoidanceParams{}.clearpath_margin), 2.0);
  }
}

TEST(ClearPath, SolutionsAreOutsideEveryNeighboursTruncatedObstacle) {
  Rng rng(2024, 0);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const SelfAgent self = agent_at({0, 0}, {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)},
                                    {rng.uniform(-2, 2), rng.uniform(-2, 2)}, rng.uniform(0.2, 0.6), 2.0);
    std::vector<Disc> others;
    const int n = static_cast<int>(rng.below(12));
    for (int k = 0; k < n; ++k) {
      Disc d{{rng.uniform(-6, 6), rng.uniform(-6, 6)}, {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)},
             rng.uniform(0.2, 0.6)};
      if ((d.position - self.position).norm() > self.radius + d.radius + 0.05) others.push_back(d);
    }
    std::sort(others.begin(), others.end(), [](const Disc& a, const Disc& b) { return a.position.norm() < b.position.norm(); });
    std::vector<Segment2> walls;
    if (rng.below(2) == 0) {
      const Vec2 c(rng.uniform(-4, 4), rng.uniform(-4, 4));
      const Vec2 e(rng.uniform(-3, 3), rng.uniform(-3, 3));
      const Segment2 w{c - e, c + e};
      if (distance_to_segment(self.position, w) > self.radius + 0.05) walls.push_back(w);
    }
    for (bool cp1 : {true, false}) {
      AvoidanceParams params;
      const auto r = solve(self, others, walls, cp1, params);
      ASSERT_TRUE(r.velocity.allFinite());
      EXPECT_LE(r.velocity.norm(), self.max_speed + 1e-9);
      if (!r.feasible) continue;
      ++checked;
      const double horizon = params.time_horizon / std::pow(2.0, r.halvings);
      for (const Disc& d : others) {
        const Vec2 apex = (self.velocity + d.velocity) / 2;
        const Vec2 p = d.position - self.position;
        const Vec2 w = r.velocity - apex;
        EXPECT_GE(contact_time(p, 2 * w, self.radius + d.radius), horizon * (1 - 1e-6))
            << "trial " << trial << (cp1 ? " cp1" : " cp2");
        if (cp1 && w.dot(p.normalized()) > (p.norm() - self.radius - d.radius) / (2 * horizon) + 1e-6) {
          // Type II: beyond the truncation, on the side of the current relative velocity.
          const double side = (self.velocity - d.velocity).dot(perp(p.normalized()));
          const double angle = std::atan2(cross(p, w), p.dot(w));
          const double alpha = std::asin((self.radius + d.radius) / p.norm());
          if (side > clearpath::kSideTie)
            EXPECT_GE(angle, alpha - 1e-7) << "trial " << trial;
          else
            EXPECT_LE(angle, -alpha + 1e-7) << "trial " << trial;
        }
      }
      const double wall_horizon = params.wall_time_horizon / std::pow(2.0, r.halvings);
      for (const Segment2& w : walls)
        EXPECT_GE(path_to_wall(self.position, self.position + r.velocity * wall_horizon, w), self.radius - 1e-3)
            << "trial " << trial;
    }
  }
  EXPECT_GT(checked, 4000);
}

TEST(ClearPath, HalvesTheIntervalOnlyWhenTheFullOneIsInfeasible) {
  // Crowded random neighbourhoods: whenever the solver halved ΔT, the
  // constraints at the longer intervals had no reachable allowed velocity,
  // and the answer is allowed at the interval it reports.
  Rng rng(99, 0);
  int halved = 0;
  for (int trial = 0; trial < 3000 && halved < 20; ++trial) {
    const SelfAgent self{{0, 0}, {rng.uniform(-1, 1), rng.uniform(-1, 1)}, {1.2, 0}, 0.5, 1.5, 50.0};
    std::vector<Disc> others;
    for (int k = 0; k < 8; ++k) {
      const double a = rng.uniform(0, 2 * std::numbers::pi), d = rng.uniform(1.05, 2.0);
      others.push_back({{d * std::cos(a), d * std::sin(a)}, {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)}, 0.5});
    }
    std::sort(others.begin(), others.end(), [](const Disc& a, const Disc& b) { return a.position.norm() < b.position.norm(); });
    AvoidanceParams params;
    const auto r = solve(self, others, {}, true, params);
    if (r.halvings == 0 || r.dropped > 0) continue;
    ++halved;
    const clearpath::VelocityLimits limits{1.5, self.velocity, 50.0 * params.dt, true};
    for (int h = 0; h <= r.halvings; ++h) {
      PieceOptions options;
      options.margin = params.clearpath_margin;
      options.time_horizon = params.time_horizon / std::pow(2.0, h);
      options.wall_time_horizon = params.wall_time_horizon / std::pow(2.0, h);
      std::vector<clearpath::Piece> pieces;
      for (const Disc& d : others) pieces.push_back(clearpath::agent_piece(self, d, options));
      const auto v = clearpath::closest_allowed(pieces, limits, self.preferred_velocity);
      if (h < r.halvings) {
        EXPECT_FALSE(v.has_value()) << "trial " << trial << " halving " << h;
      } else {
        ASSERT_TRUE(v.has_value());
        // The answer (the closest point, or a sidestep when blocked) is allowed.
        for (const auto& piece : pieces) EXPECT_FALSE(piece.contains(r.velocity, -1e-9)) << "trial " << trial;
      }
    }
    EXPECT_GE(params.time_horizon / std::pow(2.0, r.halvings), params.dt);  // never shorter than the step
  }
  EXPECT_GE(halved, 5);
}

TEST(ClearPath, HeadOnPairPassesWithoutCollisionAndArrives) {
  for (bool cp1 : {true, false}) {
    const auto run = simulate({{{-5, 0}, {0, 0}, {5, 0}}, {{5, 0}, {0, 0}, {-5, 0}}}, {}, cp1);
    EXPECT_EQ(run.collisions, 0);
    EXPECT_TRUE(run.all_arrived);
    EXPECT_LT(run.steps, 120);  // free flow: 10 m at 1.5 m/s ≈ 67 steps
  }
}

TEST(ClearPath, CrossingAtRightAnglesIsCollisionFree) {
  const auto run = simulate({{{-6, 0}, {0, 0}, {6, 0}}, {{0, -6}, {0, 0}, {0, 6}}, {{6, 0.2}, {0, 0}, {-6, 0.2}}}, {}, true);
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.all_arrived);
}

TEST(ClearPath, OvertakingASlowerAgent) {
  Walker slow{{-3, 0}, {0.5, 0}, {12, 0}};
  slow.speed = 0.5;
  Walker fast{{-6, 0.05}, {1.5, 0}, {20, 0.05}};
  const auto run = simulate({slow, fast}, {}, true, 4000);
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.all_arrived);
}

TEST(ClearPath, SqueezedBetweenAWallAndAnotherAgent) {
  // A corridor 2.2 m wide: two agents of radius 0.5 pass each other with
  // 0.1 m to spare each side.
  const std::vector<Segment2> walls{{{-10, 1.1}, {10, 1.1}}, {{-10, -1.1}, {10, -1.1}}};
  for (bool cp1 : {true, false}) {
    const auto run = simulate({{{-6, 0.3}, {0, 0}, {6, 0.3}}, {{6, -0.3}, {0, 0}, {-6, -0.3}}}, walls, cp1, 3000);
    EXPECT_EQ(run.collisions, 0);
    EXPECT_EQ(run.wall_hits, 0);
    EXPECT_TRUE(run.all_arrived);
  }
}

TEST(ClearPath, WalkingIntoAWallStopsShortOfIt) {
  const std::vector<Segment2> walls{{{2, -5}, {2, 5}}};
  const auto run = simulate({{{0, 0}, {0, 0}, {6, 0}}}, walls, true, 200);
  EXPECT_EQ(run.wall_hits, 0);
  EXPECT_FALSE(run.all_arrived);
}

TEST(ClearPath, CircleOfTwentyIsCollisionFree) {
  std::vector<Walker> walkers;
  for (int k = 0; k < 20; ++k) {
    const double a = 2 * std::numbers::pi * k / 20;
    const Vec2 p(8 * std::cos(a), 8 * std::sin(a));
    walkers.push_back({p, {0, 0}, -p});
  }
  const auto run = simulate(walkers, {}, true, 3000);
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.all_arrived);
}

// --- Bad input ---------------------------------------------------------------

TEST(ClearPathInput, NonFiniteSelfGivesZero) {
  auto r = solve(agent_at({kNan, 0}, {0, 0}, {1, 0}), {{{1, 0}, {0, 0}, 0.5}});
  EXPECT_EQ(r.velocity, Vec2::Zero());
  EXPECT_FALSE(r.feasible);
  r = solve(agent_at({0, 0}, {0, std::numeric_limits<double>::infinity()}, {1, 0}), {});
  EXPECT_TRUE(r.velocity.allFinite());
}

TEST(ClearPathInput, NonFiniteNeighboursAndWallsAreIgnored) {
  const auto r = solve(agent_at({0, 0}, {1, 0}, {1, 0}), {{{kNan, 0}, {0, 0}, 0.5}, {{2, 0}, {kNan, 0}, 0.5}},
                       {{{kNan, 0}, {1, 1}}});
  EXPECT_EQ(r.velocity, Vec2(1, 0));
}

TEST(ClearPathInput, NonFinitePreferredVelocityIsTreatedAsStanding) {
  const auto r = solve(agent_at({0, 0}, {0, 0}, {kNan, 1}), {});
  EXPECT_EQ(r.velocity, Vec2::Zero());
}

TEST(ClearPathInput, CoincidentAgentsSeparate) {
  for (bool cp1 : {true, false}) {
    const auto a = solve(agent_at({1, 1}, {0.5, 0}, {1, 0}), {{{1, 1}, {-0.5, 0}, 0.5}}, {}, cp1);
    const auto b = solve(agent_at({1, 1}, {-0.5, 0}, {-1, 0}), {{{1, 1}, {0.5, 0}, 0.5}}, {}, cp1);
    ASSERT_TRUE(a.velocity.allFinite() && b.velocity.allFinite());
    EXPECT_GT((a.velocity - b.velocity).norm(), 1.0);  // moving apart fast enough to leave in a step or two
  }
  const auto still = solve(agent_at({0, 0}, {0, 0}, {0, 0}), {{{0, 0}, {0, 0}, 0.5}});
  EXPECT_TRUE(still.velocity.allFinite());
}

TEST(ClearPathInput, ZeroAndNegativeRadiiStayFinite) {
  for (double r : {0.0, -1.0}) {
    const auto res = solve(agent_at({0, 0}, {1, 0}, {1, 0}, r), {{{1, 0}, {-1, 0}, r}, {{0, 0}, {0, 0}, r}});
    EXPECT_TRUE(res.velocity.allFinite());
  }
}

TEST(ClearPathInput, NeighbourAtExactlyTheContactDistance) {
  // Touching, or within rounding of it, on either side: no closing speed
  // beyond the reciprocal apex ((1 + 0)/2 along x), and continuous across.
  for (bool cp1 : {true, false})
    for (double gap : {0.0, 1e-15, 1e-12, 1e-9, -1e-15, -1e-12}) {
      AvoidanceParams exact;
      exact.clearpath_margin = 0;  // contact at exactly r_A + r_B
      const auto r = solve(agent_at({0, 0}, {1, 0}, {1, 0}), {{{1.0 + gap, 0}, {0, 0}, 0.5}}, {}, cp1, exact);
      ASSERT_TRUE(r.velocity.allFinite());
      EXPECT_TRUE(r.feasible);
      EXPECT_LE(r.velocity.x(), 0.5 + 1e-6) << gap;
      // ClearPath-2 stands still once it counts as overlapping (gap <= 0).
      if (cp1 || gap > 0) {
        EXPECT_GE(r.velocity.x(), 0.5 - 1e-6) << gap;
      }
    }
}

TEST(ClearPathInput, DuplicateNeighboursAndCollinearWalls) {
  const Disc d{{2, 0.1}, {0, 0}, 0.5};
  const auto r = solve(agent_at({0, 0}, {1, 0}, {1.5, 0}), {d, d, d},
                       {{{-5, 1}, {0, 1}}, {{0, 1}, {5, 1}}, {{-5, 1}, {5, 1}}});
  ASSERT_TRUE(r.velocity.allFinite());
  EXPECT_TRUE(r.feasible);
  const auto one = solve(agent_at({0, 0}, {1, 0}, {1.5, 0}), {d}, {{{-5, 1}, {5, 1}}});
  EXPECT_NEAR((r.velocity - one.velocity).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace throng::crowd
