// Scene files: every key into the plain structs, defaults, one InputError
// (file, line, key) per mistake, command-line overrides, relative paths, and
// the open benchmark scenarios expressed as scene files.
#include "throng/scenario/scene.hpp"
#include "throng/core/error.hpp"
#include "throng/core/rng.hpp"
#include "throng/scenario/open_scenarios.hpp"
#include "throng/scenario/scene_overrides.hpp"
#include "throng/scenario/seats_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace throng::scenario {
namespace {

namespace fs = std::filesystem;

// Each test writes its files into a fresh directory of its own.
class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Parameterised tests have '/' in their names: one flat directory each.
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("throng-scene-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const fs::path& relative, const std::string& text) const {
    const fs::path path = dir_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
};

// The 1-based line of the text that carries the "#<" marker.
int marked_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find("#<") != std::string::npos) return n;
  return 0;
}

// The line above the first line that is `line`: a table's header.
int line_before(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n)
    if (l == line) return n - 1;
  return 0;
}

// A small valid open scene that error cases extend.
const std::string kProfile = "[[profile]]\nname = \"default\"\n\n";
const std::string kGoal = "[[goal]]\nname = \"out\"\nbox = [10, 0, 11, 1]\n\n";
const std::string kSpawner = "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 10\n\n";

// ---------------------------------------------------------------- round trip

TEST_F(SceneFile, FullSceneRoundTripsIntoTheStructs) {
  write("assets/building.glb", "not read by read_scene");
  write("scenes/seats.csv", "x,y,z,block,row,seat\n1.5,2.5,0.5,1,1,1\n2.0,2.5,0.5,1,1,2\n3.0,2.5,0.5,1,1,3\n");
  const std::string text = R"(
[scene]
name = "full"
model = "../assets/building.glb"

[bake]
up = "z"
cell_size = 0.25

[simulation]
dt = 0.05
stop = "duration"
duration_s = 120
max_steps = 5000
seed = 42
threads = 2
local_model = "orca"
neighbour_graph = "delaunay"
max_neighbours = 8
neighbour_distance_m = 10
time_horizon_s = 3
wall_time_horizon_s = 0.5
on_exit = "stand"
stuck_after_s = 30

[[profile]]
name = "adult"
radius = { kind = "uniform", min = 0.2, max = 0.3 }
preferred_speed = { kind = "normal", mean = 1.34, sd = 0.26, min = 0.5, max = 2.2 }
max_speed = 2.5
max_acceleration = 3
trajectory_threshold_deg = 10
personal_space_m = 0.3

[[profile]]
name = "elderly"
radius = { kind = "constant", value = 0.3 }
preferred_speed = 0.9

[[goal]]
name = "hall"
kind = "waypoint"
polygon = [[20, 0], [30, 0], [25, 8]]
level = 1

[[goal]]
name = "main"
object = "exit_main"
reconsider_when_congested = true

[[goal]]
name = "side"
box = [58, 5, 60, 7]
z = 0.0

[[spawner]]
name = "offices"
profiles = { adult = 3, elderly = 1 }
box = [0, 0, 10, 4]
density = 1.5
release = { rate = 2.5, from = 10 }
route = ["hall"]
exit = "nearest"
exits = ["main", "side"]
group = 7

[[spawner]]
name = "stand"
profile = "elderly"
seats = "seats.csv"
count = 2
release = { at = 5 }
exit = "side"

[[spawner]]
name = "block"
grid = { centre = [60, 60], columns = 3, rows = 2, spacing = 1.5 }
profile = "adult"
route = ["hall", "main"]

[[spawner]]
name = "ring"
profile = "adult"
circle = { centre = [1, 2], radius = 20 }
count = 50
rule = { kind = "mirror", centre = [0, 0], axis = "y", legs = 4 }

[output]
trajectories = false
every = 5
csv = true
sqlite = true
time_series = false
)";
  const fs::path scene = write("scenes/full.toml", text);
  const SceneSpec s = read_scene(scene);
  EXPECT_EQ(s.file, scene);
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.source.kind, SourceKind::model);
  EXPECT_EQ(s.source.path, (dir_ / "assets/building.glb").lexically_normal());
  EXPECT_EQ(s.bake.import.up, mesh::UpAxis::z);
  EXPECT_EQ(s.bake.params.cell_size, 0.25);

  const SimulationSpec& sim = s.simulation;
  EXPECT_EQ(sim.dt, 0.05);
  EXPECT_EQ(sim.stop, StopCondition::duration);
  EXPECT_EQ(sim.duration_s, 120.0);
  EXPECT_EQ(sim.max_steps, 5000u);
  EXPECT_EQ(sim.seed, 42u);
  EXPECT_EQ(sim.threads, 2);
  EXPECT_EQ(sim.local_model, crowd::LocalModel::orca);
  EXPECT_EQ(sim.neighbour_graph, crowd::NeighbourGraph::delaunay);
  EXPECT_EQ(sim.max_neighbours, 8u);
  EXPECT_EQ(sim.neighbour_distance_m, 10.0);
  EXPECT_EQ(sim.time_horizon_s, 3.0);
  EXPECT_EQ(sim.wall_time_horizon_s, 0.5);
  EXPECT_EQ(sim.on_exit, OnExit::stand);
  EXPECT_EQ(sim.stuck_after_s, 30.0);

  ASSERT_EQ(s.profiles.size(), 2u);
  const ProfileSpec& adult = s.profiles[0];
  EXPECT_EQ(adult.name, "adult");
  EXPECT_EQ(adult.radius, (Distribution{DistributionKind::uniform, 0, 0, 0.2, 0.3}));
  EXPECT_EQ(adult.preferred_speed, (Distribution{DistributionKind::normal, 1.34, 0.26, 0.5, 2.2}));
  EXPECT_EQ(adult.max_speed, constant(2.5));
  EXPECT_EQ(adult.max_acceleration, 3.0);
  EXPECT_EQ(adult.trajectory_threshold_deg, 10.0);
  EXPECT_EQ(adult.personal_space_m, 0.3);
  EXPECT_EQ(s.profiles[1].radius, constant(0.3));
  EXPECT_EQ(s.profiles[1].preferred_speed, constant(0.9));

  ASSERT_EQ(s.goals.size(), 3u);
  EXPECT_EQ(s.goals[0].kind, GoalKind::waypoint);
  ASSERT_TRUE(std::holds_alternative<Polygon2>(s.goals[0].region));
  EXPECT_EQ(std::get<Polygon2>(s.goals[0].region).vertices.size(), 3u);
  EXPECT_EQ(s.goals[0].level, 1);
  EXPECT_FALSE(s.goals[0].z);
  EXPECT_EQ(s.goals[1].kind, GoalKind::exit);
  ASSERT_TRUE(std::holds_alternative<ModelObject>(s.goals[1].region));
  EXPECT_EQ(std::get<ModelObject>(s.goals[1].region).name, "exit_main");
  EXPECT_TRUE(s.goals[1].reconsider_when_congested);
  EXPECT_EQ(std::get<BoxRegion>(s.goals[2].region), (BoxRegion{Vec2(58, 5), Vec2(60, 7)}));
  EXPECT_EQ(s.goals[2].z, 0.0);
  EXPECT_EQ(s.goals[2].line, line_before(text, "name = \"side\""));

  ASSERT_EQ(s.spawners.size(), 4u);
  const SpawnerSpec& offices = s.spawners[0];
  EXPECT_EQ(offices.name, "offices");
  EXPECT_EQ(offices.line, line_before(text, "name = \"offices\""));
  EXPECT_EQ(offices.profiles, (std::vector<ProfileShare>{{"adult", 3}, {"elderly", 1}}));
  EXPECT_EQ(std::get<BoxRegion>(offices.region), (BoxRegion{Vec2(0, 0), Vec2(10, 4)}));
  EXPECT_EQ(offices.count, 60u);  // 1.5 /m² × 40 m²
  EXPECT_EQ(offices.release.kind, ReleaseKind::flow);
  EXPECT_EQ(offices.release.rate_per_s, 2.5);
  EXPECT_EQ(offices.release.time_s, 10.0);
  EXPECT_EQ(offices.goal.route, std::vector<std::string>{"hall"});
  EXPECT_EQ(offices.goal.exit, ExitChoice::nearest);
  EXPECT_EQ(offices.goal.exits, (std::vector<std::string>{"main", "side"}));
  EXPECT_FALSE(offices.goal.rule);
  EXPECT_EQ(offices.group, 7u);

  const SpawnerSpec& stand = s.spawners[1];
  const auto& seats = std::get<SeatsRegion>(stand.region);
  EXPECT_EQ(seats.file, dir_ / "scenes/seats.csv");
  ASSERT_EQ(seats.positions.size(), 3u);
  EXPECT_EQ(seats.positions[0], Vec3(1.5, 2.5, 0.5));
  EXPECT_EQ(stand.count, 2u);
  EXPECT_EQ(stand.release.kind, ReleaseKind::at_time);
  EXPECT_EQ(stand.release.time_s, 5.0);
  EXPECT_EQ(stand.goal.exit, ExitChoice::assigned);
  EXPECT_EQ(stand.goal.assigned_exit, "side");
  EXPECT_EQ(stand.group, 1u);

  const SpawnerSpec& block = s.spawners[2];
  const auto& grid = std::get<GridRegion>(block.region);
  EXPECT_EQ(grid.origin, Vec2(58.5, 59.25));
  EXPECT_EQ(grid.columns, 3u);
  EXPECT_EQ(grid.rows, 2u);
  EXPECT_EQ(block.count, 6u);
  EXPECT_EQ(block.goal.route, (std::vector<std::string>{"hall", "main"}));
  EXPECT_EQ(block.goal.exit, ExitChoice::none);

  const SpawnerSpec& ring = s.spawners[3];
  EXPECT_EQ(std::get<CircleRegion>(ring.region).centre, Vec2(1, 2));
  EXPECT_EQ(std::get<CircleRegion>(ring.region).radius, 20.0);
  EXPECT_EQ(ring.count, 50u);
  ASSERT_TRUE(ring.goal.rule);
  EXPECT_EQ(*ring.goal.rule, (RuleGoal{GoalRule::mirror, Vec2(0, 0), MirrorAxis::y, 4, std::nullopt, 0}));

  EXPECT_EQ(s.agent_count(), 60u + 2 + 6 + 50);
  EXPECT_FALSE(s.output.trajectories);
  EXPECT_EQ(s.output.every, 5u);
  EXPECT_TRUE(s.output.csv);
  EXPECT_TRUE(s.output.sqlite);
  EXPECT_FALSE(s.output.time_series);
}

TEST_F(SceneFile, DefaultsFillEverythingNotWritten) {
  const SceneSpec s = read_scene(write("minimal.toml", kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 3\n"));
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.source.kind, SourceKind::open);
  EXPECT_TRUE(s.source.path.empty());
  EXPECT_EQ(s.bake.params.cell_size, navmesh::BakeParams{}.cell_size);

  const SimulationSpec sim = s.simulation;
  EXPECT_EQ(sim.dt, 0.1);
  EXPECT_EQ(sim.stop, StopCondition::all_exited);
  EXPECT_FALSE(sim.duration_s);
  EXPECT_EQ(sim.max_steps, 0u);
  EXPECT_EQ(sim.seed, 1u);
  EXPECT_EQ(sim.threads, 0);
  EXPECT_EQ(sim.local_model, crowd::LocalModel::clearpath1);
  EXPECT_EQ(sim.neighbour_graph, crowd::NeighbourGraph::delaunay);
  EXPECT_EQ(sim.max_neighbours, 10u);
  EXPECT_EQ(sim.neighbour_distance_m, 15.0);
  EXPECT_EQ(sim.time_horizon_s, 2.0);
  EXPECT_EQ(sim.wall_time_horizon_s, 1.0);
  EXPECT_EQ(sim.on_exit, OnExit::remove);
  EXPECT_EQ(sim.stuck_after_s, 60.0);

  ASSERT_EQ(s.profiles.size(), 1u);
  const ProfileSpec& p = s.profiles[0];
  EXPECT_EQ(p.name, "default");
  EXPECT_EQ(p.radius, constant(0.25));
  EXPECT_EQ(p.preferred_speed, constant(1.34));
  EXPECT_EQ(p.max_speed, constant(2.0));
  EXPECT_EQ(p.max_acceleration, 2.0);
  EXPECT_EQ(p.trajectory_threshold_deg, 5.0);
  EXPECT_EQ(p.personal_space_m, 0.4);

  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_EQ(s.goals[0].kind, GoalKind::exit);
  EXPECT_FALSE(s.goals[0].reconsider_when_congested);
  EXPECT_FALSE(s.goals[0].z);
  EXPECT_FALSE(s.goals[0].level);

  ASSERT_EQ(s.spawners.size(), 1u);
  const SpawnerSpec& sp = s.spawners[0];
  EXPECT_EQ(sp.name, "spawner_1");
  EXPECT_EQ(sp.profiles, (std::vector<ProfileShare>{{"default", 1.0}}));
  EXPECT_EQ(sp.release.kind, ReleaseKind::at_time);
  EXPECT_EQ(sp.release.time_s, 0.0);
  EXPECT_EQ(sp.goal.exit, ExitChoice::nearest);  // with exits in the scene
  EXPECT_TRUE(sp.goal.exits.empty());
  EXPECT_TRUE(sp.goal.route.empty());
  EXPECT_EQ(sp.group, 0u);

  EXPECT_TRUE(s.output.trajectories);
  EXPECT_EQ(s.output.every, 1u);
  EXPECT_FALSE(s.output.csv);
  EXPECT_FALSE(s.output.sqlite);
  EXPECT_TRUE(s.output.time_series);
  EXPECT_TRUE(s.walls.empty());
}

TEST_F(SceneFile, OpenSceneWallsArePolylines) {
  const SceneSpec s = read_scene(write("corner.toml", kProfile + kGoal + kSpawner + R"(
[[wall]]
points = [[0, 0], [12, 0], [12, 12]]

[[wall]]
points = [[0, 2], [10, 2], [10, 12]]

[[wall]]
points = [[20, 20], [21, 20], [21, 21]]
closed = true
)"));
  ASSERT_EQ(s.walls.size(), 7u);
  EXPECT_EQ(s.walls[1].a, Vec2(12, 0));
  EXPECT_EQ(s.walls[1].b, Vec2(12, 12));
  EXPECT_EQ(s.walls[6].a, Vec2(21, 21));
  EXPECT_EQ(s.walls[6].b, Vec2(20, 20));
}

TEST_F(SceneFile, NavmeshSourceAndRelativePaths) {
  write("baked/building.navmesh", "x");
  write("data/seats.csv", "x,y\n1,2\n");
  const fs::path scene =
      write("scenes/nested/navmesh.toml", "[scene]\nnavmesh = \"../../baked/building.navmesh\"\n" + kGoal +
                                              "[[spawner]]\nseats = \"../../data/seats.csv\"\n");
  const SceneSpec s = read_scene(scene);
  EXPECT_EQ(s.source.kind, SourceKind::navmesh);
  EXPECT_EQ(s.source.path, dir_ / "baked/building.navmesh");
  EXPECT_EQ(std::get<SeatsRegion>(s.spawners[0].region).file, dir_ / "data/seats.csv");
  EXPECT_EQ(s.spawners[0].count, 1u);

  // An absolute path stays as written.
  const fs::path absolute = dir_ / "baked/building.navmesh";
  const SceneSpec t =
      read_scene(write("elsewhere/abs.toml", "[scene]\nnavmesh = \"" + absolute.string() + "\"\n" + kGoal +
                                                 "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 1\n"));
  EXPECT_EQ(t.source.path, absolute);
}

// --------------------------------------------------------------- the errors

struct ErrorCase {
  const char* what;
  std::string text;  // the bad line carries "#<"
  std::string key;   // the message must name it
};

// Shown by CTest and gtest beside the test name instead of a byte dump.
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.what; }

class SceneErrors : public SceneFile, public ::testing::WithParamInterface<ErrorCase> {};

TEST_P(SceneErrors, OneInputErrorNamingFileLineAndKey) {
  const ErrorCase& c = GetParam();
  write("assets/model.glb", "x");
  const fs::path scene = write("scenes/bad.toml", c.text);
  try {
    read_scene(scene);
    ADD_FAILURE() << c.what << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), scene) << e.what();
    EXPECT_EQ(e.line(), marked_line(c.text)) << c.what << ": " << e.what();
    EXPECT_NE(e.message().find(c.key), std::string::npos) << c.what << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
  }
}

const std::string kModel = "[scene]\nmodel = \"../assets/model.glb\"\n\n";

// clang-format off
const ErrorCase kErrorCases[] = {
  {"syntax error", kProfile + "[simulation]\ndt = = 1 #<\n", ""},
  {"unknown table", kProfile + kGoal + kSpawner + "[simulaton] #<\ndt = 0.1\n", "simulaton: unknown key"},
  {"unknown key, simulation", "[simulation]\ndtt = 0.1 #<\n" + kGoal + kSpawner, "simulation.dtt: unknown key"},
  {"unknown key, scene", "[scene]\nmodle = \"x.glb\" #<\n" + kGoal + kSpawner, "scene.modle"},
  {"unknown key, profile", "[[profile]]\nname = \"adult\"\nradiuss = 0.3 #<\n" + kGoal + kSpawner, "profile.radiuss"},
  {"unknown key, distribution",
   "[[profile]]\nname = \"adult\"\nradius = { kind = \"uniform\", min = 0.2, maxx = 0.3 } #<\n" + kGoal + kSpawner,
   "profile.radius.maxx"},
  {"unknown key, goal", kProfile + "[[goal]]\nname = \"out\"\nbox = [10, 0, 11, 1]\nexit = true #<\n" + kSpawner,
   "goal.exit: unknown key"},
  {"unknown key, spawner", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncuont = 3 #<\n",
   "spawner.cuont"},
  {"unknown key, release", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) + "release = { att = 3 } #<\n",
   "spawner.release.att"},
  {"unknown key, grid", kProfile + kGoal + "[[spawner]]\ngrid = { origin = [0, 0], rows = 2, cols = 2, spacing = 1 } #<\n",
   "spawner.grid.cols"},
  {"unknown key, output", kProfile + kGoal + kSpawner + "[output]\nvideo = true #<\n", "output.video"},
  {"unknown key, wall", kProfile + kGoal + kSpawner + "[[wall]]\npoints = [[0, 0], [1, 0]]\nthickness = 0.2 #<\n",
   "wall.thickness"},
  {"unknown key, bake", kModel + kProfile + kGoal + kSpawner + "[bake]\ncell_sise = 0.2 #<\n", "bake.cell_sise"},
  {"a table where an array of tables belongs", "[profile] #<\nname = \"adult\"\n" + kGoal + kSpawner,
   "profile: expected [[profile]]"},
  {"wrong type, number", "[simulation]\ndt = \"fast\" #<\n" + kGoal + kSpawner, "simulation.dt: expected a number"},
  {"wrong type, integer", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 2.5 #<\n",
   "spawner.count: expected an integer"},
  {"wrong type, bool", kProfile + kGoal + kSpawner + "[output]\ncsv = 1 #<\n", "output.csv: expected true or false"},
  {"wrong type, string", kGoal + kSpawner + "[simulation]\nlocal_model = 3 #<\n", "simulation.local_model"},
  {"wrong type, distribution", "[[profile]]\nname = \"a\"\nradius = \"big\" #<\n" + kGoal + kSpawner,
   "profile.radius: expected a number or a distribution"},
  {"wrong type, box", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5] #<\ncount = 1\n", "spawner.box"},
  {"unknown local model", kGoal + kSpawner + "[simulation]\nlocal_model = \"rvo\" #<\n", "simulation.local_model"},
  {"unknown neighbour graph", kGoal + kSpawner + "[simulation]\nneighbour_graph = \"grid\" #<\n",
   "simulation.neighbour_graph"},
  {"unknown stop", kGoal + kSpawner + "[simulation]\nstop = \"never\" #<\n", "simulation.stop"},
  {"dt zero", kGoal + kSpawner + "[simulation]\ndt = 0 #<\n", "simulation.dt: must be > 0"},
  {"dt negative", kGoal + kSpawner + "[simulation]\ndt = -0.1 #<\n", "simulation.dt: must be > 0"},
  {"duration without duration_s", kGoal + kSpawner + "[simulation] #<\nstop = \"duration\"\n",
   "simulation.duration_s: required"},
  {"negative threads", kGoal + kSpawner + "[simulation]\nthreads = -1 #<\n", "simulation.threads: must be >= 0"},
  {"negative seed", kGoal + kSpawner + "[simulation]\nseed = -5 #<\n", "simulation.seed"},
  {"every zero", kGoal + kSpawner + "[output]\nevery = 0 #<\n", "output.every"},
  {"negative count", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = -3 #<\n", "spawner.count: must be >= 1"},
  {"zero count", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 0 #<\n", "spawner.count: must be >= 1"},
  {"zero density", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ndensity = 0 #<\n", "spawner.density: must be > 0"},
  {"negative density", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ndensity = -1 #<\n", "spawner.density"},
  {"count and density", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 3 #<\ndensity = 1\n",
   "spawner.count: give count or density"},
  {"zero radius", "[[profile]]\nname = \"a\"\nradius = 0 #<\n" + kGoal + kSpawner, "profile.radius: must be > 0"},
  {"negative radius", "[[profile]]\nname = \"a\"\nradius = -0.25 #<\n" + kGoal + kSpawner, "profile.radius"},
  {"normal radius without min",
   "[[profile]]\nname = \"a\"\nradius = { kind = \"normal\", mean = 0.25, sd = 0.02 } #<\n" + kGoal + kSpawner,
   "profile.radius.min: required > 0"},
  {"zero preferred speed", "[[profile]]\nname = \"a\"\npreferred_speed = 0 #<\n" + kGoal + kSpawner,
   "profile.preferred_speed: must be > 0"},
  {"negative max speed", "[[profile]]\nname = \"a\"\nmax_speed = -2 #<\n" + kGoal + kSpawner, "profile.max_speed"},
  {"max speed below preferred", "[[profile]]\nname = \"a\"\npreferred_speed = 1.5\nmax_speed = 1.0 #<\n" + kGoal + kSpawner,
   "profile.max_speed: every draw"},
  {"zero acceleration", "[[profile]]\nname = \"a\"\nmax_acceleration = 0 #<\n" + kGoal + kSpawner,
   "profile.max_acceleration"},
  {"negative personal space", "[[profile]]\nname = \"a\"\npersonal_space_m = -1 #<\n" + kGoal + kSpawner,
   "profile.personal_space_m"},
  {"threshold too large", "[[profile]]\nname = \"a\"\ntrajectory_threshold_deg = 180 #<\n" + kGoal + kSpawner,
   "profile.trajectory_threshold_deg"},
  {"sd negative",
   "[[profile]]\nname = \"a\"\npreferred_speed = { kind = \"normal\", mean = 1.3, sd = -0.2, min = 0.5 } #<\n" + kGoal +
       kSpawner,
   "profile.preferred_speed.sd: must be >= 0"},
  {"normal min > max",
   "[[profile]]\nname = \"a\"\npreferred_speed = { kind = \"normal\", mean = 1.3, sd = 0.2, min = 2, max = 1 } #<\n" +
       kGoal + kSpawner,
   "profile.preferred_speed.min: must be <= max"},
  {"uniform min > max", "[[profile]]\nname = \"a\"\nradius = { kind = \"uniform\", min = 0.3, max = 0.2 } #<\n" + kGoal +
                            kSpawner,
   "profile.radius.min: must be <= max"},
  {"unknown distribution kind", "[[profile]]\nname = \"a\"\nradius = { kind = \"lognormal\", mean = 1 } #<\n" + kGoal +
                                    kSpawner,
   "profile.radius.kind"},
  {"polygon of two vertices", kProfile + kGoal + "[[spawner]]\npolygon = [[0, 0], [1, 1]] #<\ncount = 1\n",
   "spawner.polygon: a polygon needs at least 3 vertices"},
  {"self-intersecting polygon", kProfile + kGoal + "[[spawner]]\npolygon = [[0, 0], [4, 4], [4, 0], [0, 4]] #<\ncount = 1\n",
   "spawner.polygon: edges 1 and 3 cross"},
  {"folded polygon", kProfile + kGoal + "[[spawner]]\npolygon = [[0, 0], [4, 0], [2, 0], [2, 3]] #<\ncount = 1\n",
   "spawner.polygon: edges 1 and 2 overlap"},
  {"self-intersecting goal polygon",
   kProfile + "[[goal]]\nname = \"out\"\npolygon = [[10, 0], [14, 4], [14, 0], [10, 4]] #<\n" + kSpawner,
   "goal.polygon"},
  {"box with x0 > x1", kProfile + kGoal + "[[spawner]]\nbox = [5, 0, 0, 5] #<\ncount = 1\n",
   "spawner.box: needs x0 < x1"},
  {"two regions", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\npolygon = [[0, 0], [1, 0], [0, 1]] #<\ncount = 1\n",
   "spawner.polygon: give one region"},
  {"no region", kProfile + kGoal + "[[spawner]] #<\ncount = 3\n", "spawner: a region is required"},
  {"unknown profile", kProfile + kGoal + "[[spawner]]\nprofile = \"kid\" #<\nbox = [0, 0, 5, 5]\ncount = 1\n",
   "spawner.profile: unknown profile \"kid\""},
  {"unknown profile in a mix",
   kProfile + kGoal + "[[spawner]]\nprofiles = { default = 1, kid = 2 } #<\nbox = [0, 0, 5, 5]\ncount = 1\n",
   "spawner.profiles.kid: unknown profile"},
  {"zero weight", kProfile + kGoal + "[[spawner]]\nprofiles = { default = 0 } #<\nbox = [0, 0, 5, 5]\ncount = 1\n",
   "spawner.profiles.default: must be > 0"},
  {"no default profile", "[[profile]]\nname = \"adult\"\n" + kGoal + "[[spawner]] #<\nbox = [0, 0, 5, 5]\ncount = 1\n",
   "spawner.profile: required"},
  {"unknown goal in a route", kProfile + kGoal + kSpawner + "[[spawner]]\nbox = [0, 0, 1, 1]\n"
                                                             "count = 1\nroute = [\"hall\"] #<\n",
   "spawner.route: unknown goal \"hall\""},
  {"unknown exit", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 1\nexit = \"back\" #<\n",
   "spawner.exit: unknown goal \"back\""},
  {"a waypoint as exit",
   kProfile + kGoal + "[[goal]]\nname = \"hall\"\nkind = \"waypoint\"\nbox = [3, 3, 4, 4]\n" +
       "[[spawner]]\nbox = [0, 0, 1, 1]\ncount = 1\nexit = \"hall\" #<\n",
   "spawner.exit: goal \"hall\" is a waypoint"},
  {"an exit mid-route",
   kProfile + kGoal + "[[goal]]\nname = \"hall\"\nkind = \"waypoint\"\nbox = [3, 3, 4, 4]\n" +
       "[[spawner]]\nbox = [0, 0, 1, 1]\ncount = 1\nroute = [\"out\", \"hall\"] #<\n",
   "spawner.route: exit \"out\" can only be the route's last goal"},
  {"no goal at all", kProfile + "[[spawner]] #<\nbox = [0, 0, 5, 5]\ncount = 1\n",
   "spawner: no goal"},
  {"rule and route", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 1\n"
                                        "route = [\"out\"] #<\nrule = { kind = \"antipode\" }\n",
   "spawner.route: give rule"},
  {"axis for an antipode", kProfile + "[[spawner]]\nbox = [0, 0, 5, 5]\ncount = 1\n"
                                      "rule = { kind = \"antipode\", axis = \"x\" } #<\n",
   "spawner.rule.axis"},
  {"duplicate profile", kProfile + "[[profile]]\nname = \"default\" #<\n" + kGoal + kSpawner,
   "profile.name: duplicate name \"default\""},
  {"duplicate goal", kProfile + kGoal + "[[goal]]\nname = \"out\" #<\nbox = [0, 0, 1, 1]\n" + kSpawner,
   "goal.name: duplicate name \"out\""},
  {"duplicate spawner", kProfile + kGoal + "[[spawner]]\nname = \"a\"\nbox = [0, 0, 1, 1]\ncount = 1\n"
                                           "[[spawner]]\nname = \"a\" #<\nbox = [0, 0, 1, 1]\ncount = 1\n",
   "spawner.name: duplicate name \"a\""},
  {"reserved goal name", kProfile + "[[goal]]\nname = \"nearest\" #<\nbox = [0, 0, 1, 1]\n" + kSpawner, "goal.name"},
  // 10 × 10 m at radius 0.25 m holds at most 508 (see PackingCapacityIsTheHexagonalBound).
  {"too many agents in a box", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 10, 10]\ncount = 509 #<\n",
   "spawner.count: 509 agents do not fit in the box"},
  {"too dense", kProfile + kGoal + "[[spawner]]\nbox = [0, 0, 10, 10]\ndensity = 6 #<\n",
   "spawner.density: 600 agents do not fit"},
  {"too many agents in a polygon",
   "[[profile]]\nname = \"big\"\nradius = 1\n" + kGoal +
       "[[spawner]]\nprofile = \"big\"\npolygon = [[0, 0], [4, 0], [0, 4]]\ncount = 8 #<\n",
   "spawner.count: 8 agents do not fit in the polygon"},
  {"a mix is checked at its smallest radius",
   "[[profile]]\nname = \"big\"\nradius = 1\n[[profile]]\nname = \"small\"\nradius = 0.5\n" + kGoal +
       "[[spawner]]\nprofiles = { big = 1, small = 1 }\nbox = [0, 0, 4, 4]\ncount = 29 #<\n",
   "at radius 0.5 m"},
  {"grid spacing below two radii", kProfile + kGoal + "[[spawner]]\n"
                                                       "grid = { origin = [0, 0], columns = 3, rows = 3, spacing = 0.4 } #<\n",
   "spawner.grid: spacing 0.4 m is less than two radii"},
  {"more than the grid", kProfile + kGoal + "[[spawner]]\ncount = 10 #<\n"
                                             "grid = { origin = [0, 0], columns = 3, rows = 3, spacing = 1 }\n",
   "spawner.count: 10 agents but the grid has only 9"},
  {"grid without origin", kProfile + kGoal + "[[spawner]]\ngrid = { columns = 3, rows = 3, spacing = 1 } #<\n",
   "spawner.grid.origin"},
  {"circle too crowded", kProfile + kGoal + "[[spawner]]\ncircle = { radius = 1 }\ncount = 20 #<\n",
   "spawner.count: 20 agents on a circle"},
  {"circle without count", kProfile + kGoal + "[[spawner]] #<\ncircle = { radius = 10 }\n",
   "spawner.count: required for a circle"},
  {"density on a grid", kProfile + kGoal + "[[spawner]]\ngrid = { origin = [0, 0], columns = 3, rows = 3, spacing = 1 }\n"
                                            "density = 2 #<\n",
   "spawner.density: only box and polygon"},
  {"z and level", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) + "z = 3\nlevel = 1 #<\n",
   "spawner.level: give z or level"},
  {"negative level", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) + "level = -1 #<\n", "spawner.level"},
  {"release at and rate", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) +
                              "release = { at = 1, rate = 2 } #<\n",
   "spawner.release.at: give at"},
  {"zero release rate", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) + "release = { rate = 0 } #<\n",
   "spawner.release.rate: must be > 0"},
  {"negative release time", kProfile + kGoal + kSpawner.substr(0, kSpawner.size() - 1) + "release = { at = -1 } #<\n",
   "spawner.release.at: must be >= 0"},
  {"missing model", "[scene]\nmodel = \"../assets/missing.glb\" #<\n" + kGoal + kSpawner,
   "scene.model: no such file"},
  {"missing navmesh", "[scene]\nnavmesh = \"city.navmesh\" #<\n" + kGoal + kSpawner, "scene.navmesh: no such file"},
  {"model and navmesh", "[scene]\nmodel = \"../assets/model.glb\"\nnavmesh = \"../assets/model.glb\" #<\n" + kGoal + kSpawner,
   "scene.navmesh: give model or navmesh"},
  {"missing seats file", kProfile + kGoal + "[[spawner]]\nseats = \"seats.csv\" #<\n",
   "spawner.seats: no such file"},
  {"object in an open scene", kProfile + "[[goal]]\nname = \"out\"\nobject = \"exit_main\" #<\n" + kSpawner,
   "goal.object: an open scene has no model objects"},
  {"walls with a model", kModel + kProfile + kGoal + kSpawner + "[[wall]] #<\npoints = [[0, 0], [1, 0]]\n",
   "wall: walls belong to open scenes"},
  {"wall of one point", kProfile + kGoal + kSpawner + "[[wall]]\npoints = [[0, 0]] #<\n", "wall.points"},
  {"goal without region", kProfile + "[[goal]] #<\nname = \"out\"\n" + kSpawner, "goal: give exactly one region"},
  {"goal without name", kProfile + "[[goal]] #<\nbox = [0, 0, 1, 1]\n" + kSpawner, "goal.name: required"},
  {"non-finite number", "[simulation]\ndt = inf #<\n" + kGoal + kSpawner, "simulation.dt: must be finite"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Scene, SceneErrors, ::testing::ValuesIn(kErrorCases),
                         [](const ::testing::TestParamInfo<ErrorCase>& param) {
                           std::string name;
                           for (const char c : std::string(param.param.what))
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

TEST_F(SceneFile, NoSpawnerAndNoFileAreErrors) {
  const fs::path empty = write("empty.toml", kProfile + kGoal);
  EXPECT_THROW(read_scene(empty), InputError);
  try {
    read_scene(dir_ / "absent.toml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ / "absent.toml");
    EXPECT_NE(e.message().find("no such file"), std::string::npos);
  }
}

TEST_F(SceneFile, SeatsFileErrorsNameTheSeatsFileAndLine) {
  write("seats.csv", "x,y,z\n1,2,0\n3,oops,0\n");
  const fs::path scene = write("s.toml", kGoal + "[[spawner]]\nseats = \"seats.csv\"\n");
  try {
    read_scene(scene);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ / "seats.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(e.message().find("y: not a number"), std::string::npos) << e.what();
  }
  write("noy.csv", "x,z\n1,0\n");
  EXPECT_THROW(read_seats(dir_ / "noy.csv"), InputError);
  write("short.csv", "x,y,z\n1,2\n");
  EXPECT_THROW(read_seats(dir_ / "short.csv"), InputError);
  write("empty.csv", "");
  EXPECT_THROW(read_seats(dir_ / "empty.csv"), InputError);
  write("crlf.csv", "block,x,y\r\n4,1.5,-2\r\n\r\n");
  const std::vector<Vec3> seats = read_seats(dir_ / "crlf.csv");
  ASSERT_EQ(seats.size(), 1u);
  EXPECT_EQ(seats[0], Vec3(1.5, -2, 0));
}

TEST_F(SceneFile, StadiumSeatsFileWhenGenerated) {
  const fs::path seats = fs::path(THRONG_GENERATED_ASSETS) / "stadium_seats.csv";
  if (!fs::exists(seats)) GTEST_SKIP() << seats << " is generated by the throng-assets target";
  const std::vector<Vec3> positions = read_seats(seats);
  EXPECT_GT(positions.size(), 20'000u);
}

// ---------------------------------------------------------------- overrides

SceneOverrides agents(std::size_t n) {
  SceneOverrides o;
  o.agents = n;
  return o;
}

SceneOverrides threads(int n) {
  SceneOverrides o;
  o.threads = n;
  return o;
}

TEST_F(SceneFile, OverridesReplaceTheFilesValues) {
  SceneSpec s = read_scene(write("o.toml", kGoal + "[[spawner]]\nbox = [0, 0, 20, 20]\ncount = 300\n"
                                                   "[[spawner]]\nbox = [0, 0, 20, 20]\ncount = 300\n"
                                                   "[[spawner]]\nbox = [0, 0, 20, 20]\ncount = 400\n"));
  apply_overrides(s, {});
  EXPECT_EQ(s.agent_count(), 1000u);
  SceneOverrides all;
  all.threads = 2;
  all.seed = 9;
  all.local_model = crowd::LocalModel::reactive;
  all.max_steps = 77;
  apply_overrides(s, all);
  EXPECT_EQ(s.simulation.threads, 2);
  EXPECT_EQ(s.simulation.seed, 9u);
  EXPECT_EQ(s.simulation.local_model, crowd::LocalModel::reactive);
  EXPECT_EQ(s.simulation.max_steps, 77u);

  apply_overrides(s, agents(100));
  EXPECT_EQ(s.spawners[0].count, 30u);
  EXPECT_EQ(s.spawners[1].count, 30u);
  EXPECT_EQ(s.spawners[2].count, 40u);
  // Largest remainders get the rounding: 3.3, 3.3, 4.4 -> 3, 3, 5 (ties in file order).
  apply_overrides(s, agents(11));
  EXPECT_EQ(s.agent_count(), 11u);
  EXPECT_EQ(s.spawners[0].count, 3u);
  EXPECT_EQ(s.spawners[1].count, 3u);
  EXPECT_EQ(s.spawners[2].count, 5u);
  apply_overrides(s, agents(2));
  EXPECT_EQ(s.agent_count(), 2u);
}

TEST_F(SceneFile, OverrideErrors) {
  const std::string text = kGoal +
                           "[[spawner]]\nbox = [0, 0, 200, 200]\ncount = 100\n"
                           "[[spawner]] #<\nname = \"tight\"\nbox = [0, 0, 2, 2]\ncount = 10\n";
  const fs::path file = write("o.toml", text);
  SceneSpec s = read_scene(file);
  EXPECT_THROW(apply_overrides(s, threads(-1)), InputError);
  EXPECT_THROW(apply_overrides(s, agents(0)), InputError);
  try {
    apply_overrides(s, agents(11000));  // "tight" would get 1,000 on 4 m²
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), marked_line(text));
    EXPECT_NE(e.message().find("--agents 11000: spawner \"tight\""), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.agent_count(), 110u) << "a failed override changes nothing";
}

TEST_F(SceneFile, GridAndSeatCountsCannotScalePastTheirPlaces) {
  write("seats.csv", "x,y\n0,0\n1,0\n2,0\n3,0\n");
  SceneSpec s = read_scene(write("g.toml", kGoal + "[[spawner]]\nseats = \"seats.csv\"\ncount = 2\n"));
  apply_overrides(s, agents(4));
  EXPECT_EQ(s.agent_count(), 4u);
  EXPECT_THROW(apply_overrides(s, agents(5)), InputError);
}

// ------------------------------------------------------- the open scenarios

// The scene file's layout and rules give the same agents and goals as the
// generator in libs/crowd (positions to rounding).
void expect_same_scenario(const SceneSpec& scene, const OpenScenario& expected) {
  std::vector<Vec2> positions;
  std::vector<std::vector<Vec2>> goals;
  for (const SpawnerSpec& s : scene.spawners) {
    std::vector<Vec2> starts;
    if (const auto* grid = std::get_if<GridRegion>(&s.region)) starts = grid_positions(*grid);
    if (const auto* circle = std::get_if<CircleRegion>(&s.region)) starts = circle_positions(*circle, s.count);
    ASSERT_EQ(starts.size(), s.count);
    ASSERT_TRUE(s.goal.rule);
    const ProfileSpec& profile = *scene.find_profile(s.profiles.at(0).profile);
    const crowd::AgentParams agent = open_agent(Vec2::Zero(), profile.preferred_speed.mean);
    EXPECT_EQ(profile.radius, constant(agent.radius));
    EXPECT_EQ(profile.max_speed, constant(agent.max_speed));
    EXPECT_EQ(profile.max_acceleration, agent.max_acceleration);
    for (const Vec2& p : starts) {
      positions.push_back(p);
      goals.push_back(rule_waypoints(*s.goal.rule, p));
    }
  }
  EXPECT_EQ(scene.simulation.dt, expected.dt);
  ASSERT_EQ(positions.size(), expected.agents.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    EXPECT_LT((positions[i] - expected.agents[i].position).norm(), 1e-9) << "agent " << i;
    ASSERT_EQ(goals[i].size(), expected.goals[i].size());
    for (std::size_t k = 0; k < goals[i].size(); ++k) EXPECT_LT((goals[i][k] - expected.goals[i][k]).norm(), 1e-9);
  }
}

TEST_F(SceneFile, Circle1kAsASceneFile) {
  const SceneSpec s = read_scene(write("circle-1k.toml", R"(
[[profile]]
name = "benchmark"
radius = 0.5
preferred_speed = 2.0
max_speed = 2.0
max_acceleration = 40.0

[[spawner]]
profile = "benchmark"
circle = { centre = [0, 0], radius = 200 }
count = 1000
rule = { kind = "antipode", centre = [0, 0] }
)"));
  expect_same_scenario(s, make_open_scenario("circle-1k"));
}

TEST_F(SceneFile, FourStreamsAndDenseAsSceneFiles) {
  std::string streams =
      "[[profile]]\nname = \"b\"\nradius = 0.5\npreferred_speed = 1.5\nmax_speed = 1.5\n"
      "max_acceleration = 30\n";
  for (const char* centre : {"[60, 60]", "[-60, 60]", "[-60, -60]", "[60, -60]"})
    streams += std::string("[[spawner]]\nprofile = \"b\"\ngrid = { centre = ") + centre +
               ", columns = 25, rows = 20, spacing = 1.5 }\nrule = { kind = \"antipode\" }\n";
  expect_same_scenario(read_scene(write("four-streams.toml", streams)), make_open_scenario("four-streams"));

  const std::string dense =
      "[[profile]]\nname = \"b\"\nradius = 0.5\npreferred_speed = 1.5\nmax_speed = 1.5\n"
      "max_acceleration = 30\n[[spawner]]\nprofile = \"b\"\n"
      "grid = { centre = [0, 0], columns = 100, rows = 100, spacing = 1.2 }\n"
      "rule = { kind = \"antipode\" }\n";
  expect_same_scenario(read_scene(write("dense-10k.toml", dense)), make_open_scenario("dense-10k"));
}

TEST_F(SceneFile, BackAndForthAsASceneFile) {
  // Left column at x = −20 centred on y = 0; the right one half a spacing up.
  const std::string text = R"(
[[profile]]
name = "b"
radius = 0.5
preferred_speed = 1.5
max_speed = 1.5
max_acceleration = 30

[[spawner]]
profile = "b"
grid = { centre = [-20, 0], columns = 1, rows = 40, spacing = 1.2 }
rule = { kind = "mirror", axis = "x", legs = 4 }

[[spawner]]
profile = "b"
grid = { centre = [20, 0.6], columns = 1, rows = 40, spacing = 1.2 }
rule = { kind = "mirror", axis = "x", legs = 4 }
)";
  expect_same_scenario(read_scene(write("back-and-forth-80.toml", text)),
                       make_open_scenario("back-and-forth-80"));
}

// ------------------------------------------------------ the documented scenes

// The complete examples in docs/scene-format.md read without error.
TEST_F(SceneFile, DocumentedExamplesRead) {
  std::ifstream doc(fs::path(THRONG_SOURCE_DIR) / "docs/scene-format.md");
  ASSERT_TRUE(doc) << "docs/scene-format.md";
  std::string line, name, body;
  std::vector<std::pair<std::string, std::string>> examples;
  bool in_block = false;
  while (std::getline(doc, line)) {
    const std::string marker = "<!-- example: ";
    if (line.rfind(marker, 0) == 0) name = line.substr(marker.size(), line.find(" -->") - marker.size());
    if (!name.empty() && line == "```toml") {
      in_block = true;
      body.clear();
    } else if (in_block && line == "```") {
      examples.emplace_back(name, body);
      in_block = false;
      name.clear();
    } else if (in_block) {
      body += line + "\n";
    }
  }
  ASSERT_EQ(examples.size(), 2u);
  write("assets/building.glb", "the scene reader does not open the model");
  for (const auto& [file, text] : examples) {
    SCOPED_TRACE(file);
    const SceneSpec s = read_scene(write("scenes/" + file, text));
    if (file == "evacuation.toml") {
      EXPECT_EQ(s.source.kind, SourceKind::model);
      EXPECT_EQ(s.source.path, dir_ / "assets/building.glb");
      EXPECT_EQ(s.agent_count(), 1000u);
      EXPECT_EQ(s.goals.size(), 2u);
    } else {
      EXPECT_EQ(file, "circle-1k.toml");
      expect_same_scenario(s, make_open_scenario("circle-1k"));
    }
  }
}

// ----------------------------------------------------------- the helpers

TEST(SceneRegions, PackingCapacityIsTheHexagonalBound) {
  // (100 + 40·0.25 + π·0.25²) / (2√3·0.25²) = 508.98
  EXPECT_EQ(packing_capacity(100, 40, 0.25), 508u);
  // Hexagonal packing of a large area approaches 1 / (2√3 r²).
  const double n = static_cast<double>(packing_capacity(1e6, 4e3, 0.5));
  EXPECT_NEAR(n / (1e6 / (2 * std::sqrt(3.0) * 0.25)), 1.0, 0.0025);  // + P·r/A = 0.2 %
}

TEST(SceneRegions, PolygonProblems) {
  EXPECT_EQ(polygon_problem(Polygon2{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}), "");
  EXPECT_EQ(polygon_problem(Polygon2{{{0, 0}, {0, 1}, {1, 1}, {1, 0}}}), "");          // clockwise is fine
  EXPECT_EQ(polygon_problem(Polygon2{{{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}}), "");  // concave
  EXPECT_NE(polygon_problem(Polygon2{{{0, 0}, {1, 0}}}), "");
  EXPECT_NE(polygon_problem(Polygon2{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}}).find("repeats"), std::string::npos);
  EXPECT_NE(polygon_problem(Polygon2{{{0, 0}, {1, 0}, {2, 0}}}), "");
  EXPECT_NE(polygon_problem(Polygon2{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}).find("cross"), std::string::npos);
  // Touching itself at a vertex is not simple either.
  EXPECT_NE(polygon_problem(Polygon2{{{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {2, 2}}}), "");
}

TEST(SceneRegions, RulesAndLayouts) {
  const RuleGoal antipode{GoalRule::antipode, Vec2(1, 1), MirrorAxis::x, 1, std::nullopt, 0};
  EXPECT_EQ(rule_waypoints(antipode, Vec2(3, 0)), std::vector<Vec2>{Vec2(-1, 2)});
  const RuleGoal mirror{GoalRule::mirror, Vec2(0, 0), MirrorAxis::y, 3, std::nullopt, 0};
  EXPECT_EQ(rule_waypoints(mirror, Vec2(2, 5)), (std::vector<Vec2>{Vec2(2, -5), Vec2(2, 5), Vec2(2, -5)}));
  const std::vector<Vec2> grid = grid_positions(GridRegion{Vec2(1, 2), 2, 3, 0.5});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[1], Vec2(1.5, 2));
  EXPECT_EQ(grid[2], Vec2(1, 2.5));
  const std::vector<Vec2> ring = circle_positions(CircleRegion{Vec2(0, 0), 2}, 4);
  EXPECT_LT((ring[1] - Vec2(0, 2)).norm(), 1e-12);
}

TEST(SceneDistribution, SamplesStayInTheirBounds) {
  Rng rng(7);
  const Distribution normal{DistributionKind::normal, 1.34, 0.26, 0.5, 2.2};
  const Distribution uniform{DistributionKind::uniform, 0, 0, 0.2, 0.3};
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const double v = sample(normal, rng);
    ASSERT_GE(v, 0.5);
    ASSERT_LE(v, 2.2);
    sum += v;
    const double u = sample(uniform, rng);
    ASSERT_GE(u, 0.2);
    ASSERT_LT(u, 0.3);
  }
  EXPECT_NEAR(sum / 10000, 1.34, 0.01);
  EXPECT_EQ(sample(constant(0.25), rng), 0.25);
  EXPECT_EQ(normal.lowest(), 0.5);
  EXPECT_EQ(constant(3).highest(), 3.0);
  Rng a(3, 5), b(3, 5);
  EXPECT_EQ(sample(normal, a), sample(normal, b));
}

}  // namespace
}  // namespace throng::scenario
