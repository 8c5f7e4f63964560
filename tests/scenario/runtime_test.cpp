// The runtime's pieces that need no program: world geometry helpers, the
// bake cache key, the walkable area, and a small simulation's bookkeeping.
#include "throng/core/rng.hpp"
#include "throng/core/predicates.hpp"
#include "throng/output/run_recorder.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene_runtime.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace throng::scenario {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("throng_runtime_test_" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(ConvexHull, HoldsEveryPointAndIsConvexCounterClockwise) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec2> points;
    const int n = 3 + static_cast<int>(rng.below(60));
    for (int i = 0; i < n; ++i) points.emplace_back(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const Polygon2 hull = convex_hull(points);
    ASSERT_GE(hull.size(), 3u);
    EXPECT_GT(hull.signed_area(), 0);
    EXPECT_TRUE(is_convex(hull));
    for (const Vec2& p : points) EXPECT_TRUE(in_area(hull, p)) << "trial " << trial;
    for (const Vec2& v : hull.vertices)  // vertices are input points
      EXPECT_NE(std::find(points.begin(), points.end(), v), points.end());
  }
  EXPECT_LT(convex_hull({{0, 0}, {1, 1}, {2, 2}}).size(), 3u);  // collinear: no area
}

TEST(DistanceToArea, ZeroInsideEdgeDistanceOutside) {
  const Polygon2 square = box_polygon({Vec2(0, 0), Vec2(2, 2)});
  EXPECT_EQ(distance_to_area(square, {1, 1}), 0);
  EXPECT_EQ(distance_to_area(square, {2, 1}), 0);  // on the boundary
  EXPECT_NEAR(distance_to_area(square, {3, 1}), 1, 1e-12);
  EXPECT_NEAR(distance_to_area(square, {3, 3}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(distance_to_area(square, {1, -0.5}), 0.5, 1e-12);
}

TEST(BakeCacheName, ChangesWithTheModelAndEveryOption) {
  const auto dir = scratch("cache_name");
  const auto a = write(dir, "a.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n");
  const auto b = write(dir, "b.obj", "v 0 0 0\nv 2 0 0\nv 0 0 1\nf 1 2 3\n");
  const BakeConfig base;
  const std::string name = bake_cache_name(a, base);
  EXPECT_EQ(name, bake_cache_name(a, base));
  EXPECT_EQ(name.rfind("a-", 0), 0u);
  EXPECT_NE(bake_cache_name(b, base).substr(2), name.substr(2));
  BakeConfig changed = base;
  changed.params.cell_size = 0.25;
  EXPECT_NE(bake_cache_name(a, changed), name);
  changed = base;
  changed.params.seeds.push_back(Vec3(1, 2, 0));
  EXPECT_NE(bake_cache_name(a, changed), name);
  changed = base;
  changed.import.scale = 0.01;
  EXPECT_NE(bake_cache_name(a, changed), name);
}

// The building's walkable area: outer loops counter-clockwise, holes
// clockwise inside them, and together exactly the cells' area.
TEST(WalkableArea, LoopsOfTheBuildingCoverItsCells) {
  const auto dir = scratch("walkable");
  const auto scene_file = write(dir, "scene.toml", std::string("[scene]\nmodel = \"") + THRONG_SOURCE_DIR +
                                                       "/assets/building.glb\"\n[[goal]]\nname = \"out\"\n"
                                                       "object = \"exit_main\"\n[[spawner]]\nbox = [1, 1, 5, 4]\n"
                                                       "count = 3\n");
  const SceneSpec scene = read_scene(scene_file);
  WorldOptions options;
  options.cache_dir = dir / "cache";
  const auto world = prepare_world(scene, options);
  ASSERT_FALSE(world->open());
  const output::WalkableArea area = output::walkable_area(*world, crowd::AgentState{});
  ASSERT_FALSE(area.outer.empty());
  double total = 0;
  for (std::size_t k = 0; k < area.outer.size(); ++k) {
    EXPECT_GT(area.outer[k].signed_area(), 0);
    total += area.outer[k].area();
    for (const Polygon2& hole : area.holes[k]) {
      EXPECT_LT(hole.signed_area(), 0);
      EXPECT_TRUE(in_area(area.outer[k], hole.vertices[0]));
      total -= hole.area();
    }
  }
  double cells = 0;
  for (const auto& cell : world->navmesh->cells.cells) cells += cell.area;
  EXPECT_NEAR(total, cells, 1e-6 * cells);
  // The goal's target is on the navigable area, inside the exit marker.
  ASSERT_EQ(world->goals.size(), 1u);
  EXPECT_NE(world->goals[0].cell, planning::kNoCell);
  EXPECT_TRUE(in_area(world->goals[0].area, world->goals[0].target));
  // The same world again comes from the cache.
  const auto again = prepare_world(scene, options);
  EXPECT_FALSE(again->baked_now);
  EXPECT_EQ(again->walls.size(), world->walls.size());
}

// An open scene: every step the counts add up, frames list the crowd by id,
// and in the end every agent is out, each once.
TEST(Simulation, CountsAddUpAndEveryAgentFinishes) {
  const auto dir = scratch("open");
  const auto file = write(dir, "open.toml", R"(
[simulation]
dt = 0.1
max_steps = 3000
[[profile]]
name = "p"
radius = 0.3
preferred_speed = 1.2
max_speed = 1.5
[[spawner]]
profile = "p"
grid = { centre = [0, 0], columns = 6, rows = 5, spacing = 1.5 }
rule = { kind = "antipode" }
)");
  const SceneSpec scene = read_scene(file);
  const auto world = prepare_world(scene);
  const std::unique_ptr<runtime::Simulation> simulation = make_simulation(scene, *world);
  runtime::Simulation& sim = *simulation;
  ASSERT_EQ(sim.counts().to_spawn, 30u);
  std::size_t collisions = 0;
  while (!sim.finished()) {
    const runtime::StepReport r = sim.step();
    collisions += r.collisions.pairs;
    const runtime::RunCounts& c = sim.counts();
    ASSERT_EQ(c.spawned, c.exited + c.stuck + c.remaining) << "step " << r.step;
    const runtime::TrajectoryFrame f = sim.frame();
    ASSERT_EQ(f.agents.size(), r.in_crowd);
    for (std::size_t k = 1; k < f.agents.size(); ++k) ASSERT_LT(f.agents[k - 1].id, f.agents[k].id);
  }
  EXPECT_EQ(sim.counts().exited, 30u);
  EXPECT_EQ(collisions, 0u);
  EXPECT_GT(sim.evacuation_time_s(), 0);
  EXPECT_EQ(sim.finished_at_points(), 30u);
  const std::vector<runtime::TrajectoryAgent> table = sim.agent_table();
  ASSERT_EQ(table.size(), 30u);
  for (std::size_t id = 0; id < table.size(); ++id) {
    EXPECT_EQ(table[id].id, id);
    EXPECT_EQ(table[id].fate, runtime::AgentFate::exited);
    EXPECT_LE(table[id].end_step, sim.steps());
  }
  EXPECT_TRUE(sim.stuck_agents().empty());
}

}  // namespace
}  // namespace throng::scenario
