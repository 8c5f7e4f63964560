// The runtime on open scenarios with RVO2's benchmark rule (what
// `throng bench avoid` runs): arrival, waypoints, the seeded perturbation,
// collision counts and determinism over thread counts.
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/open_scenarios.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

namespace throng::runtime {
namespace {

using scenario::OpenScenario;

constexpr crowd::LocalModel kModels[] = {crowd::LocalModel::clearpath1, crowd::LocalModel::clearpath2,
                                         crowd::LocalModel::orca, crowd::LocalModel::reactive};

Parameters benchmark(crowd::LocalModel model = crowd::LocalModel::clearpath1,
                     crowd::NeighbourGraph graph = crowd::NeighbourGraph::delaunay, std::uint64_t seed = 1) {
  Parameters p;
  p.local_model = model;
  p.neighbour_graph = graph;
  p.seed = seed;
  p.density_speed = false;
  p.keep_right = false;
  p.preferred_velocity = PreferredVelocityRule::benchmark;
  return p;
}

// A scenario with its world, stepped by the runtime.
struct OpenRun {
  OpenScenario scenario;
  World world;
  Simulation simulation;
  OpenRun(OpenScenario s, const Parameters& p, SimulationOptions o = {})
      : scenario(std::move(s)),
        world(scenario::open_world(scenario)),
        simulation(scenario::open_runtime_spec(scenario, p), world, o) {}
  bool all_arrived() const { return simulation.counts().exited == scenario.agents.size(); }
  Vec2 position(std::size_t slot) const { return {simulation.agents().px[slot], simulation.agents().py[slot]}; }
};

OpenScenario one_agent(const Vec2& start, std::vector<Vec2> goals, double speed) {
  OpenScenario s;
  s.name = "one";
  s.agents.push_back(scenario::open_agent(start, speed));
  s.goals.push_back(std::move(goals));
  s.step_cap = 1000;
  return s;
}

// Steps the benchmark rule needs in free flow, straight at the goal.
std::size_t free_flow_steps(double distance, double speed, double radius, double dt) {
  std::size_t steps = 0;
  while (distance > radius) {
    distance -= std::min(speed, distance) * dt;
    ++steps;
  }
  return steps;
}

TEST(OpenSimulation, LoneAgentReachesItsGoalAtPreferredSpeed) {
  for (crowd::LocalModel model : kModels) {
    OpenRun run(one_agent({0, 0}, {{30, 40}}, 1.5), benchmark(model));
    Simulation& sim = run.simulation;
    const std::size_t expected = free_flow_steps(50.0, 1.5, 0.5, 0.1);
    while (!run.all_arrived() && sim.steps() < 2 * expected) {
      const StepReport report = sim.step();
      EXPECT_EQ(report.step, sim.steps());
      if (sim.steps() > 5 && sim.steps() < expected - 30) {
        EXPECT_NEAR(std::hypot(sim.agents().vx[0], sim.agents().vy[0]), 1.5, 1e-3) << to_string(model);
      }
    }
    EXPECT_TRUE(run.all_arrived()) << to_string(model);
    EXPECT_NEAR(static_cast<double>(sim.steps()), static_cast<double>(expected), 1.0) << to_string(model);
    EXPECT_NEAR(sim.time_s(), 0.1 * static_cast<double>(sim.steps()), 1e-12);
  }
}

TEST(OpenSimulation, WaypointsInOrderThenSettleOnTheGoal) {
  const std::vector<Vec2> waypoints = {{5, 0}, {5, 5}, {0, 5}};
  OpenRun run(one_agent({0, 0}, waypoints, 1.0), benchmark());
  Simulation& sim = run.simulation;
  // The waypoint being walked to is the nearest one not yet passed: track
  // when the agent comes within its radius of each, in order.
  std::size_t next = 0;
  std::vector<std::uint64_t> reached_at(waypoints.size(), 0);
  while (!run.all_arrived() && sim.steps() < 500) {
    sim.step();
    if (next < waypoints.size() && (run.position(0) - waypoints[next]).norm() <= 0.5 + 1e-9) reached_at[next++] = sim.steps();
  }
  ASSERT_TRUE(run.all_arrived());
  EXPECT_EQ(next, waypoints.size());
  EXPECT_LT(reached_at[0], reached_at[1]);
  EXPECT_LT(reached_at[1], reached_at[2]);
  EXPECT_EQ(sim.finished_at_points(), 1u);
  for (int k = 0; k < 50; ++k) sim.step();
  EXPECT_EQ(sim.counts().exited, 1u);
  EXPECT_EQ(sim.agents().size(), 1u);  // standing at its goal
  EXPECT_LT((run.position(0) - waypoints.back()).norm(), 1e-6);
  EXPECT_LT(Vec2(sim.agents().vx[0], sim.agents().vy[0]).norm(), 1e-6);
}

TEST(OpenSimulation, PerturbationIsSmallAndSeeded) {
  const OpenScenario s = one_agent({0, 0}, {{100, 0}}, 1.5);
  OpenRun a(s, benchmark()), b(s, benchmark()), c(s, benchmark(crowd::LocalModel::clearpath1,
                                                               crowd::NeighbourGraph::delaunay, 2));
  for (int k = 0; k < 20; ++k) {
    const Vec2 p = a.position(0);
    a.simulation.step(), b.simulation.step(), c.simulation.step();
    const Vec2 nominal = (Vec2(100, 0) - p).normalized() * 1.5;
    const Vec2 pref(a.simulation.agents().pref_vx[0], a.simulation.agents().pref_vy[0]);
    EXPECT_LE((pref - nominal).norm(), 1e-4 + 1e-12);
    EXPECT_NE(pref, nominal);
  }
  EXPECT_EQ(a.position(0).y(), b.position(0).y());
  EXPECT_NE(a.position(0).y(), c.position(0).y());
}

TEST(OpenSimulation, CountsCollisionsWhenAsked) {
  OpenScenario s;
  s.name = "overlap";
  s.agents = {scenario::open_agent({0, 0}, 1.0), scenario::open_agent({0.2, 0}, 1.0),
              scenario::open_agent({10, 10}, 1.0)};
  s.goals = {{{0, 0}}, {{0.2, 0}}, {{10, 10}}};  // all start on their goals
  OpenRun counted(s, benchmark());
  const StepReport report = counted.simulation.step();
  EXPECT_EQ(counted.simulation.counts().exited, 3u);
  EXPECT_EQ(report.collisions.pairs, 1u);  // 0.8 m overlap: one step cannot undo it
  EXPECT_GE(report.times.neighbours_s, 0.0);
  EXPECT_GE(report.times.avoidance_s, 0.0);
  EXPECT_GE(report.times.integration_s, 0.0);
  OpenRun uncounted(s, benchmark(), {.count_collisions = false});
  EXPECT_EQ(uncounted.simulation.step().collisions.pairs, 0u);
}

TEST(OpenSimulation, RejectsAnAgentWithoutGoals) {
  OpenScenario s = one_agent({0, 0}, {}, 1.0);
  EXPECT_THROW(scenario::open_runtime_spec(s, benchmark()), std::invalid_argument);
}

TEST(OpenSimulation, SmallCircleArrivesWithinTheCap) {
  for (crowd::NeighbourGraph graph : {crowd::NeighbourGraph::kdtree, crowd::NeighbourGraph::delaunay}) {
    OpenRun run(scenario::make_circle(24, 12.0, 1.5), benchmark(crowd::LocalModel::clearpath1, graph));
    while (!run.all_arrived() && run.simulation.steps() < run.scenario.step_cap) run.simulation.step();
    EXPECT_TRUE(run.all_arrived()) << to_string(graph) << ": " << run.simulation.counts().exited << " of 24";
  }
}

std::vector<double> run_positions(const OpenScenario& s, const Parameters& p, int threads, int steps,
                                  SimulationOptions o = {}) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  OpenRun run(s, p, o);
  for (int k = 0; k < steps; ++k) run.simulation.step();
  std::vector<double> out;
  for (std::size_t i = 0; i < run.simulation.agents().size(); ++i) {
    out.push_back(run.position(i).x());
    out.push_back(run.position(i).y());
  }
  return out;
}

TEST(OpenSimulation, SameTrajectoriesWithOneOrTwoThreads) {
  const OpenScenario s = scenario::make_open_scenario("back-and-forth-40");
  for (crowd::NeighbourGraph graph :
       {crowd::NeighbourGraph::kdtree, crowd::NeighbourGraph::delaunay, crowd::NeighbourGraph::delaunay2})
    for (crowd::LocalModel model : kModels)
      EXPECT_EQ(run_positions(s, benchmark(model, graph), 1, 150), run_positions(s, benchmark(model, graph), 2, 150))
          << to_string(graph) << " " << to_string(model);
  const OpenScenario grid = scenario::make_dense_grid(40, 40);
  EXPECT_EQ(run_positions(grid, benchmark(), 1, 30), run_positions(grid, benchmark(), 2, 30));
}

// P-ClearPath's AVX2 kernel and the scalar path step Dense-10K identically.
TEST(OpenSimulation, Dense10kStepsIdenticallyWithAndWithoutSimd) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 on this CPU";
  const OpenScenario s = scenario::make_open_scenario("dense-10k");
  EXPECT_EQ(run_positions(s, benchmark(), 2, 4, {.count_collisions = false, .simd = true}),
            run_positions(s, benchmark(), 1, 4, {.count_collisions = false, .simd = false}));
}

}  // namespace
}  // namespace throng::runtime
