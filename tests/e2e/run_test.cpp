// End-to-end tests of `throng run`: the building evacuation with a few
// agents, determinism across thread counts, the optional trajectory
// outputs, an open scene, and bad input as one error line.
#include "model_files.hpp"
#include "expect_error.hpp"
#include "run_program.hpp"

#include "throng/output/trajectory_file.hpp"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

namespace throng::test {
namespace {

using output::AgentFate;
using output::TrajectoryReader;

const std::string kSource = THRONG_SOURCE_DIR;
const std::string kEvacuation = kSource + "/scenes/evacuation.toml";
const std::string kBuilding = kSource + "/assets/building.glb";
constexpr std::size_t kAgents = 40;

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }


// One folder per process (CTest runs the tests as parallel processes); the
// bake cache inside it is shared by the runs of this process, so the building
// is baked at most once per process and never into the user's cache.
const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = scratch_dir("run_" + std::to_string(getpid()));
  return dir;
}
std::string cache_dir() { return (work_dir() / "cache").string(); }

// `throng -q run SCENE -o DIR --cache CACHE EXTRA...`
RunResult run_scene(const std::string& scene, const std::filesystem::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"-q", "run", scene, "-o", dir.string(), "--cache", cache_dir()};
  args.insert(args.end(), extra.begin(), extra.end());
  return throng(args);
}

// The building evacuation with kAgents agents into work_dir()/NAME.
std::filesystem::path evacuation_run(const std::string& name, std::vector<std::string> extra = {}) {
  const std::filesystem::path dir = work_dir() / name;
  extra.insert(extra.begin(), {"--agents", std::to_string(kAgents)});
  const RunResult r = run_scene(kEvacuation, dir, extra);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "-q prints nothing on success: " << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  return dir;
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::filesystem::path& path) {
  std::istringstream s(read_all(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

nlohmann::json read_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  EXPECT_TRUE(in) << dir / "summary.json";
  return nlohmann::json::parse(in);
}

// The number a single-valued query returns.
long long sqlite_count(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(db);
  long long value = -1;
  if (statement && sqlite3_step(statement) == SQLITE_ROW) value = sqlite3_column_int64(statement, 0);
  sqlite3_finalize(statement);
  return value;
}

bool by_x(const std::pair<const std::uint32_t, float>& a, const std::pair<const std::uint32_t, float>& b) {
  return a.second < b.second;
}

// A scene on the building model, written into the scratch dir with an
// absolute model path; `spawner` is the [[spawner]] table's body.
std::filesystem::path building_scene(const std::string& file, const std::string& spawner) {
  const std::filesystem::path path = work_dir() / file;
  write_text(path, "[scene]\nname = \"" + path.stem().string() + "\"\nmodel = \"" + kBuilding +
                       "\"\n\n[bake]\nup = \"y\"\nagent_radius = 0.25\n\n"
                       "[[goal]]\nname = \"main\"\nobject = \"exit_main\"\n\n"
                       "[[spawner]]\n" + spawner);
  return path;
}

TEST(Run, BuildingEvacuationWithFewAgents) {
  const std::filesystem::path dir = evacuation_run("evacuation");
  const nlohmann::json j = read_summary(dir);
  for (const char* key : {"agents_spawned", "agents_exited", "agents_stuck", "agents_remaining", "steps", "sim_time_s",
                          "wall_time_s", "steps_per_s", "evacuation_time_s", "collisions", "wall_penetrations",
                          "min_clearance_m", "mean_speed_mps", "exits", "scene", "seed"})
    EXPECT_TRUE(j.contains(key)) << key;

  const auto spawned = j["agents_spawned"].get<std::size_t>();
  const auto exited = j["agents_exited"].get<std::size_t>();
  EXPECT_EQ(spawned, kAgents);
  EXPECT_EQ(exited + j["agents_stuck"].get<std::size_t>() + j["agents_remaining"].get<std::size_t>(), spawned);
  EXPECT_EQ(exited, kAgents) << j.dump(2);
  EXPECT_EQ(j["scene"], "evacuation");
  EXPECT_EQ(j["seed"], 1);
  // ClearPath-1, the scene's model, is collision-free.
  EXPECT_EQ(j["collisions"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["wall_penetrations"].get<std::size_t>(), 0u);

  const auto steps = j["steps"].get<std::uint64_t>();
  const double sim_time = j["sim_time_s"].get<double>();
  EXPECT_GT(steps, 0u);
  EXPECT_NEAR(sim_time, 0.1 * static_cast<double>(steps), 1e-6);
  ASSERT_TRUE(j["evacuation_time_s"].is_number()) << j["evacuation_time_s"];
  EXPECT_GT(j["evacuation_time_s"].get<double>(), 0);
  EXPECT_LE(j["evacuation_time_s"].get<double>(), sim_time + 1e-9);
  ASSERT_TRUE(j["min_clearance_m"].is_number()) << j["min_clearance_m"];
  EXPECT_GE(j["min_clearance_m"].get<double>(), 0);
  EXPECT_GT(j["mean_speed_mps"].get<double>(), 0.2);
  EXPECT_LT(j["mean_speed_mps"].get<double>(), 2.5);
  EXPECT_GE(j["wall_time_s"].get<double>(), 0);
  EXPECT_GE(j["steps_per_s"].get<double>(), 0);

  const nlohmann::json& exits = j["exits"];
  ASSERT_TRUE(exits.is_object()) << exits;
  EXPECT_EQ(exits.size(), 2u) << exits;
  ASSERT_TRUE(exits.contains("main")) << exits;
  ASSERT_TRUE(exits.contains("side")) << exits;
  EXPECT_EQ(exits["main"].get<std::size_t>() + exits["side"].get<std::size_t>(), exited);

  // Time series: headers, then one row a simulated second ending with everyone out.
  const std::vector<std::string> over_time = lines_of(dir / "agents_over_time.csv");
  ASSERT_GE(over_time.size(), 3u);
  EXPECT_EQ(over_time.front(), "time_s,spawned,exited,stuck,remaining");
  const std::string last = over_time.back();
  EXPECT_TRUE(last.ends_with(",40,40,0,0")) << last;
  const std::vector<std::string> flow = lines_of(dir / "exit_flow.csv");
  ASSERT_GE(flow.size(), 3u);
  EXPECT_EQ(flow.front(), "time_s,main,side");
  EXPECT_EQ(flow.size(), over_time.size());

  // trajectories.bin: a frame per step (the scene keeps every step) plus the start.
  const TrajectoryReader reader(dir / "trajectories.bin");
  EXPECT_EQ(reader.header().scene, "evacuation");
  EXPECT_EQ(reader.header().seed, 1u);
  const std::uint32_t every = reader.header().every;
  EXPECT_EQ(every, 1u);
  EXPECT_EQ(reader.frame_count(), steps / every + 1);
  const output::TrajectoryFrame first = reader.frame(0);
  EXPECT_EQ(first.step, 0u);
  EXPECT_EQ(first.agents.size(), kAgents);
  for (const output::TrajectorySample& a : first.agents) {  // inside the building's plan
    EXPECT_GT(a.x, 0.f);
    EXPECT_LT(a.x, 60.f);
    EXPECT_GT(a.y, 0.f);
    EXPECT_LT(a.y, 40.f);
  }
  const output::TrajectoryFrame final = reader.frame(reader.frame_count() - 1);
  EXPECT_EQ(final.step, steps);
  EXPECT_TRUE(final.agents.empty()) << final.agents.size() << " agents left in the last frame";

  const output::TrajectoryFooter& footer = reader.footer();
  ASSERT_EQ(footer.agents.size(), kAgents);
  const std::vector<std::string>& names = footer.exit_names;
  EXPECT_EQ(names, (std::vector<std::string>{"main", "side"}));
  std::size_t by_main = 0, by_side = 0;
  for (const output::TrajectoryAgent& a : footer.agents) {
    EXPECT_EQ(a.fate, AgentFate::exited) << "agent " << a.id;
    ASSERT_GE(a.exit, 0) << "agent " << a.id;
    ASSERT_LT(static_cast<std::size_t>(a.exit), names.size()) << "agent " << a.id;
    EXPECT_LE(a.end_step, steps);
    (names[static_cast<std::size_t>(a.exit)] == "main" ? by_main : by_side) += 1;
  }
  EXPECT_EQ(by_main, exits["main"].get<std::size_t>());
  EXPECT_EQ(by_side, exits["side"].get<std::size_t>());
}

TEST(Run, ThreadCountDoesNotChangeTheTrajectories) {
  // The few-agent run to the end, and a larger crowd (200 agents, capped at
  // 300 steps) whose steps are split across the worker threads.
  for (const std::string agents : {"40", "200"}) {
    SCOPED_TRACE(agents + " agents");
    std::vector<std::string> extra = {"--agents", agents};
    if (agents == "200") extra.insert(extra.end(), {"--max-steps", "300"});
    std::vector<std::string> one_args = extra, two_args = extra;
    one_args.insert(one_args.end(), {"--threads", "1"});
    two_args.insert(two_args.end(), {"--threads", "2"});
    const std::filesystem::path one = work_dir() / ("threads1-" + agents);
    const std::filesystem::path two = work_dir() / ("threads2-" + agents);
    const RunResult r1 = run_scene(kEvacuation, one, one_args);
    const RunResult r2 = run_scene(kEvacuation, two, two_args);
    ASSERT_EQ(r1.exit_code, 0) << r1.err;
    ASSERT_EQ(r2.exit_code, 0) << r2.err;
    const std::string a = read_all(one / "trajectories.bin");
    const std::string b = read_all(two / "trajectories.bin");
    ASSERT_GT(a.size(), 1000u);
    EXPECT_EQ(a.size(), b.size());
    EXPECT_TRUE(a == b) << "trajectories.bin differs between --threads 1 and --threads 2";
    EXPECT_EQ(read_all(one / "agents_over_time.csv"), read_all(two / "agents_over_time.csv"));
    EXPECT_EQ(read_summary(one)["steps"], read_summary(two)["steps"]);
  }
}

TEST(Run, SummaryReportsTheThreadCount) {
  const std::filesystem::path one = evacuation_run("threads-summary1", {"--threads", "1", "--no-trajectories"});
  const std::filesystem::path two = evacuation_run("threads-summary2", {"--threads", "2", "--no-trajectories"});
  EXPECT_EQ(read_summary(one)["threads"], 1);
  EXPECT_EQ(read_summary(two)["threads"], 2);
  EXPECT_FALSE(std::filesystem::exists(one / "trajectories.bin")) << "--no-trajectories";
}

TEST(Run, CsvAndSqliteTrajectories) {
  const std::filesystem::path dir = evacuation_run("exports", {"--csv", "--sqlite", "--every", "10"});
  const nlohmann::json j = read_summary(dir);
  const auto steps = j["steps"].get<long long>();

  const std::vector<std::string> csv = lines_of(dir / "trajectories.csv");
  ASSERT_GT(csv.size(), 2u);
  EXPECT_EQ(csv.front(), "frame,time,id,x,y,z,vx,vy");
  EXPECT_EQ(std::count(csv[1].begin(), csv[1].end(), ','), 7) << csv[1];
  EXPECT_TRUE(csv[1].starts_with("0,")) << csv[1];

  const std::filesystem::path db_path = dir / "trajectories.sqlite";
  ASSERT_TRUE(std::filesystem::exists(db_path));
  EXPECT_GT(std::filesystem::file_size(db_path), 0u);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_path.string().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  // The same samples as the CSV, the same frames as trajectories.bin.
  EXPECT_EQ(sqlite_count(db, "SELECT COUNT(*) FROM trajectory_data"), static_cast<long long>(csv.size() - 1));
  EXPECT_EQ(sqlite_count(db, "SELECT COUNT(DISTINCT id) FROM trajectory_data"), static_cast<long long>(kAgents));
  EXPECT_EQ(sqlite_count(db, "SELECT COUNT(*) FROM frame_data"), steps / 10 + 1);
  EXPECT_EQ(sqlite_count(db, "SELECT COUNT(*) FROM geometry"), 1);
  EXPECT_EQ(sqlite_count(db, "SELECT value FROM metadata WHERE key = 'version'"), 3);
  sqlite3_close(db);

  const TrajectoryReader reader(dir / "trajectories.bin");
  EXPECT_EQ(reader.header().every, 10u);
  EXPECT_EQ(reader.frame_count(), static_cast<std::uint64_t>(steps / 10 + 1));
}

TEST(Run, OpenSceneRunsToCompletion) {
  const std::filesystem::path scene = work_dir() / "open-line.toml";
  write_text(scene, R"(# Four agents in a row swap sides across the centre.
[scene]
name = "open-line"

[simulation]
dt = 0.1
max_steps = 3000
local_model = "clearpath1"

[[profile]]
name = "walker"
radius = 0.25
preferred_speed = 1.3
max_speed = 1.5

[[spawner]]
profile = "walker"
grid = { centre = [0, 0], columns = 4, rows = 1, spacing = 2 }
rule = { kind = "mirror", axis = "x" }

[output]
every = 5
)");
  const std::filesystem::path dir = work_dir() / "open-line";
  const RunResult r = run_scene(scene.string(), dir);
  ASSERT_EQ(r.signal, 0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_summary(dir);
  EXPECT_EQ(j["scene"], "open-line");
  EXPECT_EQ(j["agents_spawned"], 4);
  EXPECT_EQ(j["agents_exited"], 4) << j.dump(2);
  EXPECT_EQ(j["agents_stuck"], 0);
  EXPECT_EQ(j["agents_remaining"], 0);
  EXPECT_EQ(j["collisions"], 0);
  const auto steps = j["steps"].get<std::uint64_t>();
  EXPECT_LT(steps, 3000u) << "the run ended with the crowd, not with the step cap";
  // Walking 2 to 6 m at 1.3 m/s takes a few seconds.
  ASSERT_TRUE(j["evacuation_time_s"].is_number()) << j["evacuation_time_s"];
  EXPECT_GT(j["evacuation_time_s"].get<double>(), 1.5);
  EXPECT_LT(j["evacuation_time_s"].get<double>(), 60);

  const TrajectoryReader reader(dir / "trajectories.bin");
  EXPECT_EQ(reader.frame_count(), steps / 5 + 1);
  const output::TrajectoryFrame first = reader.frame(0);
  ASSERT_EQ(first.agents.size(), 4u);
  // Every agent ends on the mirror side of where it started.
  ASSERT_EQ(reader.footer().agents.size(), 4u);
  for (const output::TrajectoryAgent& a : reader.footer().agents) EXPECT_EQ(a.fate, AgentFate::exited) << a.id;
  std::map<std::uint32_t, float> start_x, last_x;
  for (const auto& a : first.agents) start_x[a.id] = a.x;
  ASSERT_EQ(start_x.size(), 4u);
  EXPECT_NEAR(std::min_element(start_x.begin(), start_x.end(), by_x)->second, -3, 1e-4);
  EXPECT_NEAR(std::max_element(start_x.begin(), start_x.end(), by_x)->second, 3, 1e-4);
  for (std::uint64_t f = 0; f < reader.frame_count(); ++f)
    for (const auto& a : reader.frame(f).agents) last_x[a.id] = a.x;
  for (const auto& [id, x] : start_x) {
    ASSERT_TRUE(last_x.contains(id)) << id;
    EXPECT_NEAR(last_x[id], -x, 1.0) << "agent " << id << " started at x = " << x;
  }
}

TEST(Run, BadInputIsOneErrorLine) {
  const std::filesystem::path out = work_dir() / "bad";
  const std::string missing = (work_dir() / "no-such-scene.toml").string();
  expect_one_error(run_scene(missing, out), 1, missing);

  expect_one_error(run_scene(kEvacuation, out, {"--model", "frobnicate"}), 2, "frobnicate");
  expect_one_error(run_scene(kEvacuation, out, {"--agents", "0"}), 2, "--agents");

  const std::filesystem::path unknown = work_dir() / "unknown-key.toml";
  write_text(unknown, "[scene]\nname = \"unknown\"\n\n[simulation]\ndt = 0.1\nfrobnicate = 3\n\n"
                      "[[spawner]]\ngrid = { centre = [0, 0], columns = 2, rows = 1, spacing = 2 }\n"
                      "rule = { kind = \"mirror\", axis = \"x\" }\n");
  {
    const RunResult r = run_scene(unknown.string(), out);
    expect_one_error(r, 1, "frobnicate");
    EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("unknown-key.toml"), std::string::npos) << r.err;
  }

  const std::filesystem::path outside =
      building_scene("outside.toml", "name = \"car_park\"\nbox = [200, 200, 210, 210]\ncount = 10\n");
  {
    const RunResult r = run_scene(outside.string(), out);
    expect_one_error(r, 1, "spawner");
    EXPECT_NE(r.err.find("car_park"), std::string::npos) << r.err;
  }

  expect_one_error(run_scene(kEvacuation, "/proc/forbidden/x", {"--agents", "4"}), 1, "/proc/forbidden/x");
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json")) << "no failed run writes a summary";
}

}  // namespace
}  // namespace throng::test
