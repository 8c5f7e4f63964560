#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/collisions.hpp"
#include "throng/crowd/open_scenarios.hpp"
#include "throng/crowd/open_world.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

namespace throng::crowd {
namespace {

constexpr LocalModel kModels[] = {LocalModel::clearpath1, LocalModel::clearpath2, LocalModel::orca,
                                  LocalModel::reactive};

// ---- Scenarios ----------------------------------------------------------

void expect_benchmark_agents(const OpenScenario& s) {
  ASSERT_EQ(s.goals.size(), s.agents.size());
  EXPECT_DOUBLE_EQ(s.dt, 0.1);
  EXPECT_GT(s.free_flow_time_s, 0);
  EXPECT_GE(s.step_cap, static_cast<std::size_t>(3 * s.free_flow_time_s / s.dt));
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.agents[i].radius, 0.5);
    EXPECT_DOUBLE_EQ(s.agents[i].max_speed, s.agents[i].preferred_speed);
    EXPECT_FALSE(s.goals[i].empty());
  }
}

double nearest_spacing(const OpenScenario& s, std::size_t i) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < s.agents.size(); ++j)
    if (j != i) best = std::min(best, (s.agents[j].position - s.agents[i].position).norm());
  return best;
}

TEST(OpenScenarios, CircleAgentsOnTheCircleWithAntipodalGoals) {
  const OpenScenario s = make_open_scenario("circle-1k");
  EXPECT_EQ(s.name, "circle-1k");
  ASSERT_EQ(s.agents.size(), 1000u);
  expect_benchmark_agents(s);
  Vec2 centroid = Vec2::Zero();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const Vec2& p = s.agents[i].position;
    EXPECT_NEAR(p.norm(), 200.0, 1e-9);
    ASSERT_EQ(s.goals[i].size(), 1u);
    EXPECT_NEAR((s.goals[i][0] + p).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.agents[i].preferred_speed, 2.0);
    centroid += p;
  }
  EXPECT_NEAR(centroid.norm(), 0.0, 1e-8);
  const double chord = 2 * 200.0 * std::sin(std::numbers::pi / 1000);
  EXPECT_NEAR(nearest_spacing(s, 0), chord, 1e-9);
  EXPECT_NEAR(nearest_spacing(s, 517), chord, 1e-9);
  EXPECT_NEAR(s.free_flow_time_s, 200.0, 1e-9);  // 400 m at 2 m/s
}

TEST(OpenScenarios, FourStreamsBlocks) {
  const OpenScenario s = make_open_scenario("four-streams");
  ASSERT_EQ(s.agents.size(), 2000u);
  expect_benchmark_agents(s);
  std::map<std::uint32_t, std::vector<Vec2>> blocks;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    blocks[s.agents[i].group].push_back(s.agents[i].position);
    EXPECT_DOUBLE_EQ(s.agents[i].preferred_speed, 1.5);
    ASSERT_EQ(s.goals[i].size(), 1u);
    EXPECT_EQ(s.goals[i][0], -s.agents[i].position);
  }
  ASSERT_EQ(blocks.size(), 4u);
  std::set<std::pair<int, int>> quadrants;
  for (const auto& [group, points] : blocks) {
    ASSERT_EQ(points.size(), 500u);
    Vec2 centre = Vec2::Zero();
    std::set<double> xs, ys;
    for (const Vec2& p : points) {
      centre += p;
      xs.insert(p.x());
      ys.insert(p.y());
    }
    centre /= 500.0;
    EXPECT_NEAR(std::abs(centre.x()), 60.0, 1e-9);
    EXPECT_NEAR(std::abs(centre.y()), 60.0, 1e-9);
    quadrants.insert({centre.x() > 0, centre.y() > 0});
    EXPECT_EQ(xs.size(), 25u);
    EXPECT_EQ(ys.size(), 20u);
    EXPECT_NEAR(*xs.rbegin() - *xs.begin(), 24 * 1.5, 1e-9);
    EXPECT_NEAR(*ys.rbegin() - *ys.begin(), 19 * 1.5, 1e-9);
  }
  EXPECT_EQ(quadrants.size(), 4u);
  EXPECT_NEAR(nearest_spacing(s, 0), 1.5, 1e-9);
}

TEST(OpenScenarios, DenseGridSpacing) {
  const OpenScenario s = make_open_scenario("dense-10k");
  ASSERT_EQ(s.agents.size(), 10000u);
  expect_benchmark_agents(s);
  Aabb2 box;
  Vec2 centroid = Vec2::Zero();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    box.add(s.agents[i].position);
    centroid += s.agents[i].position;
    EXPECT_EQ(s.goals[i][0], -s.agents[i].position);
  }
  EXPECT_NEAR(centroid.norm() / 1e4, 0.0, 1e-9);
  EXPECT_NEAR(box.max.x(), 59.4, 1e-9);
  EXPECT_NEAR(box.min.y(), -59.4, 1e-9);
  for (std::size_t i : {0u, 1u, 101u, 5050u, 9999u}) EXPECT_NEAR(nearest_spacing(s, i), 1.2, 1e-9);

  const OpenScenario big = make_open_scenario("dense-100k");
  ASSERT_EQ(big.agents.size(), 100000u);
  Aabb2 big_box;
  for (const AgentParams& a : big.agents) big_box.add(a.position);
  EXPECT_NEAR(big_box.max.x(), 399 * 0.6, 1e-9);  // 400 columns along x
  EXPECT_NEAR(big_box.max.y(), 249 * 0.6, 1e-9);  // 250 rows along y
  EXPECT_NEAR(big_box.min.x(), -399 * 0.6, 1e-9);
}

TEST(OpenScenarios, BackAndForthColumnsInterleaveAndWalkTwice) {
  for (std::size_t n : {10u, 37u, 80u, 100u}) {
    const OpenScenario s = make_open_scenario("back-and-forth-" + std::to_string(n));
    ASSERT_EQ(s.agents.size(), n);
    expect_benchmark_agents(s);
    std::vector<double> left_y, right_y;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p = s.agents[i].position;
      ASSERT_EQ(s.goals[i].size(), 4u);
      EXPECT_EQ(s.goals[i][0], Vec2(-p.x(), p.y()));
      EXPECT_EQ(s.goals[i][1], p);
      EXPECT_EQ(s.goals[i][2], Vec2(-p.x(), p.y()));
      EXPECT_EQ(s.goals[i][3], p);  // the last is the final goal: back home
      EXPECT_DOUBLE_EQ(std::abs(p.x()), 20.0);
      (p.x() < 0 ? left_y : right_y).push_back(p.y());
    }
    EXPECT_EQ(left_y.size(), n - n / 2);
    EXPECT_EQ(right_y.size(), n / 2);
    std::sort(left_y.begin(), left_y.end());
    for (std::size_t k = 1; k < left_y.size(); ++k) EXPECT_NEAR(left_y[k] - left_y[k - 1], 1.2, 1e-9);
    // Every right-hand agent faces the middle of a gap of the left column.
    for (double y : right_y) {
      const auto above = std::upper_bound(left_y.begin(), left_y.end(), y);
      ASSERT_NE(above, left_y.begin());
      if (above != left_y.end()) {
        EXPECT_NEAR(*above - y, 0.6, 1e-9);
      }
      EXPECT_NEAR(y - *std::prev(above), 0.6, 1e-9);
    }
    EXPECT_NEAR(s.free_flow_time_s, 4 * 40.0 / 1.5, 1e-9);
  }
}

TEST(OpenScenarios, EveryListedNameBuilds) {
  ASSERT_EQ(open_scenario_names().size(), 5u);
  for (std::string_view name : open_scenario_names()) {
    const OpenScenario s = make_open_scenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.agents.empty());
    EXPECT_TRUE(s.walls.empty());
  }
}

TEST(OpenScenarios, UnknownNameListsTheKnownOnes) {
  for (const char* bad : {"circle", "back-and-forth-9", "back-and-forth-101", "back-and-forth-", "back-and-forth-2x",
                          "dense-1k", ""}) {
    try {
      make_open_scenario(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      for (std::string_view name : open_scenario_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
  EXPECT_THROW(make_back_and_forth(8), std::invalid_argument);
}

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

// ---- The stepper --------------------------------------------------------

OpenScenario one_agent(const Vec2& start, std::vector<Vec2> goals, double speed) {
  OpenScenario s;
  s.name = "one";
  s.agents.push_back(open_agent(start, speed));
  s.goals.push_back(std::move(goals));
  s.step_cap = 1000;
  return s;
}

// Steps the preferred-velocity rule needs in free flow, straight at the goal.
std::size_t free_flow_steps(double distance, double speed, double radius, double dt) {
  std::size_t steps = 0;
  while (distance > radius) {
    distance -= std::min(speed, distance) * dt;
    ++steps;
  }
  return steps;
}

TEST(OpenWorld, LoneAgentReachesItsGoalAtPreferredSpeed) {
  for (LocalModel model : kModels) {
    OpenWorldOptions options;
    options.model = model;
    OpenWorld world(one_agent({0, 0}, {{30, 40}}, 1.5), options);
    const std::size_t expected = free_flow_steps(50.0, 1.5, 0.5, 0.1);
    while (!world.all_arrived() && world.steps() < 2 * expected) {
      const StepReport report = world.step();
      EXPECT_EQ(report.step, world.steps());
      if (world.steps() > 5 && world.steps() < expected - 30) {
        EXPECT_NEAR(std::hypot(world.agents().vx[0], world.agents().vy[0]), 1.5, 1e-3) << to_string(model);
      }
    }
    EXPECT_TRUE(world.all_arrived()) << to_string(model);
    EXPECT_NEAR(static_cast<double>(world.steps()), static_cast<double>(expected), 1.0) << to_string(model);
    EXPECT_NEAR(world.time_s(), 0.1 * static_cast<double>(world.steps()), 1e-12);
  }
}

TEST(OpenWorld, WaypointsInOrderThenStop) {
  const std::vector<Vec2> waypoints = {{5, 0}, {5, 5}, {0, 5}};
  OpenWorld world(one_agent({0, 0}, waypoints, 1.0), {});
  std::vector<std::size_t> reached_at(waypoints.size(), 0);
  std::size_t last_index = 0;
  while (!world.all_arrived() && world.steps() < 500) {
    world.step();
    const std::size_t index = world.waypoint_index()[0];
    ASSERT_GE(index, last_index);
    ASSERT_LE(index, last_index + 1);  // the waypoints are 5 m apart: one at a time
    if (index > last_index) {
      const Vec2 p(world.agents().px[0], world.agents().py[0]);
      EXPECT_LE((p - waypoints[last_index]).norm(), 0.5);
      reached_at[last_index] = world.steps();
    }
    last_index = index;
  }
  ASSERT_TRUE(world.all_arrived());
  EXPECT_EQ(world.arrived(), 1u);
  EXPECT_LT(reached_at[0], reached_at[1]);
  EXPECT_LT(reached_at[1], reached_at[2]);
  // Arrived agents settle on the goal point and stay there.
  for (int k = 0; k < 50; ++k) {
    const StepReport report = world.step();
    EXPECT_EQ(report.arrived, 1u);
  }
  const Vec2 goal = world.scenario().goals[0].back();
  EXPECT_LT((Vec2(world.agents().px[0], world.agents().py[0]) - goal).norm(), 1e-6);
  EXPECT_LT(Vec2(world.agents().vx[0], world.agents().vy[0]).norm(), 1e-6);
}

TEST(OpenWorld, PerturbationIsSmallAndSeeded) {
  const OpenScenario s = one_agent({0, 0}, {{100, 0}}, 1.5);
  OpenWorldOptions a, b, c;
  c.seed = 2;
  OpenWorld wa(s, a), wb(s, b), wc(s, c);
  for (int k = 0; k < 20; ++k) {
    const Vec2 p(wa.agents().px[0], wa.agents().py[0]);
    wa.step(), wb.step(), wc.step();
    const Vec2 nominal = (Vec2(100, 0) - p).normalized() * 1.5;
    const Vec2 pref(wa.agents().pref_vx[0], wa.agents().pref_vy[0]);
    EXPECT_LE((pref - nominal).norm(), 1e-4 + 1e-12);
    EXPECT_NE(pref, nominal);
  }
  EXPECT_EQ(wa.agents().py[0], wb.agents().py[0]);
  EXPECT_NE(wa.agents().py[0], wc.agents().py[0]);
}

TEST(OpenWorld, CountsCollisionsWhenAsked) {
  OpenScenario s;
  s.name = "overlap";
  s.agents = {open_agent({0, 0}, 1.0), open_agent({0.2, 0}, 1.0), open_agent({10, 10}, 1.0)};
  s.goals = {{{0, 0}}, {{0.2, 0}}, {{10, 10}}};  // all start on their goals
  OpenWorld counted(s, {});
  EXPECT_EQ(counted.arrived(), 3u);
  const StepReport report = counted.step();
  EXPECT_EQ(report.arrived, 3u);
  EXPECT_EQ(report.collisions.pairs, 1u);  // 0.8 m overlap: one step cannot undo it
  EXPECT_GE(report.neighbours_s, 0.0);
  EXPECT_GE(report.avoidance_s, 0.0);
  EXPECT_GE(report.integration_s, 0.0);

  OpenWorldOptions quiet;
  quiet.count_collisions = false;
  OpenWorld uncounted(s, quiet);
  EXPECT_EQ(uncounted.step().collisions.pairs, 0u);
}

TEST(OpenWorld, RejectsMismatchedGoals) {
  OpenScenario s = one_agent({0, 0}, {{1, 0}}, 1.0);
  s.goals.push_back({{2, 0}});
  EXPECT_THROW(OpenWorld(s, {}), std::invalid_argument);
  s.goals = {{}};
  EXPECT_THROW(OpenWorld(s, {}), std::invalid_argument);
  s = one_agent({0, 0}, {{1, 0}}, 1.0);
  s.dt = 0;
  EXPECT_THROW(OpenWorld(s, {}), std::invalid_argument);
}

TEST(OpenWorld, SmallCircleArrivesWithinTheCap) {
  for (NeighbourGraph graph : {NeighbourGraph::kdtree, NeighbourGraph::delaunay}) {
    OpenWorldOptions options;
    options.graph = graph;
    OpenWorld world(make_circle(24, 12.0, 1.5), options);
    while (!world.all_arrived() && world.steps() < world.scenario().step_cap) world.step();
    EXPECT_TRUE(world.all_arrived()) << to_string(graph) << ": " << world.arrived() << " of 24";
  }
}

std::vector<double> run_positions(const OpenScenario& s, const OpenWorldOptions& options, int threads, int steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  OpenWorld world(s, options);
  for (int k = 0; k < steps; ++k) world.step();
  std::vector<double> out;
  for (std::size_t i = 0; i < world.agents().size(); ++i) {
    out.push_back(world.agents().px[i]);
    out.push_back(world.agents().py[i]);
  }
  return out;
}

TEST(OpenWorld, SameTrajectoriesWithOneOrTwoThreads) {
  const OpenScenario s = make_open_scenario("back-and-forth-40");
  for (NeighbourGraph graph : {NeighbourGraph::kdtree, NeighbourGraph::delaunay, NeighbourGraph::delaunay2})
    for (LocalModel model : kModels) {
      OpenWorldOptions options;
      options.graph = graph;
      options.model = model;
      EXPECT_EQ(run_positions(s, options, 1, 150), run_positions(s, options, 2, 150))
          << to_string(graph) << " " << to_string(model);
    }
  OpenWorldOptions options;
  EXPECT_EQ(run_positions(make_dense_grid(40, 40), options, 1, 30), run_positions(make_dense_grid(40, 40), options, 2, 30));
}

}  // namespace
}  // namespace throng::crowd
