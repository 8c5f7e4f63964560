// End-to-end: the validation scenes (scenes/validation/) read, their
// generated models bake into one floor of exactly the stated clear area, and
// a small run of the corner test gets everyone out.
#include "model_files.hpp"
#include "run_program.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

namespace throng::test {
namespace {

const std::filesystem::path kScenesDir = std::filesystem::path(THRONG_SOURCE_DIR) / "scenes/validation";
const std::filesystem::path kGeneratedDir = THRONG_GENERATED_ASSETS;

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }

// One folder per process, its bake cache shared by this process's runs.
const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = scratch_dir("validation_" + std::to_string(getpid()));
  return dir;
}

nlohmann::json read_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  EXPECT_TRUE(in) << dir / "summary.json";
  return in ? nlohmann::json::parse(in) : nlohmann::json();
}

// `throng -q run SCENE` into the scratch folder; the models are found in the
// build's generated assets, where `throng` looks when THRONG_ASSET_PATH is unset.
RunResult run_scene(const std::string& stem, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"-q", "run", (kScenesDir / (stem + ".toml")).string(),
                                   "-o", (work_dir() / stem).string(),
                                   "--cache", (work_dir() / "cache").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return throng(args);
}

TEST(ValidationScenes, EveryOneReadsAndStarts) {
  const std::pair<const char*, int> scenes[] = {
      {"rimea-01-corridor", 1},         {"rimea-06-corner", 20},   {"rimea-07-demographics", 50},
      {"rimea-10-exit-allocation", 24}, {"rimea-11-exit-choice", 1000}, {"rimea-12-bottleneck", 150},
      {"door-flow-080", 150},           {"door-flow-100", 150},    {"door-flow-120", 150},
      {"door-flow-140", 150},           {"door-flow-160", 150}};
  for (const auto& [stem, agents] : scenes) {
    const RunResult r = run_scene(stem, {"--max-steps", "1"});
    EXPECT_EQ(r.exit_code, 0) << stem << ": " << r.err;
    if (r.exit_code != 0) continue;
    EXPECT_EQ(read_summary(work_dir() / stem)["agents_spawned"].get<int>(), agents) << stem;
  }
}

TEST(ValidationScenes, CornerRunGetsEveryoneOut) {
  const RunResult r = run_scene("rimea-06-corner", {"--agents", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_summary(work_dir() / "rimea-06-corner");
  EXPECT_EQ(j["agents_spawned"].get<int>(), 5);
  EXPECT_EQ(j["agents_exited"].get<int>(), 5) << j.dump(2);
  EXPECT_EQ(j["collisions"].get<int>(), 0);
}

// The walkable area of each model, from its stated clear widths: walls that
// stood inside them, or wall tops taken for floor, would change it.
TEST(ValidationScenes, ModelsBakeToTheirClearArea) {
  const auto door_flow = [](double width) { return 8 * 8 + 7.75 * 8 + 0.25 * width; };  // room, area, doorway
  const std::pair<const char*, double> models[] = {
      {"rimea-01-corridor", 42.75 * 2},
      {"rimea-06-corner", 12 * 2 + 2 * 10.75},
      // rooms, doorways, corridor, main exit passage, east doorway, apron
      {"rimea-10-exits", 17 * 4.8 + 15.6 * 4.8 + 12 * 0.9 * 0.2 + 18 + 1.2 * 5.25 + 0.25 + 1.5 * 2.5},
      {"rimea-11-choice", 30 * 20 + 2 * (0.25 + 2.5 * 1.5)},
      {"rimea-12-bottleneck", 2 * 100 + 5 + 0.25 + 1.5 * 2.5},
      {"door-flow-080", door_flow(0.8)},
      {"door-flow-100", door_flow(1.0)},
      {"door-flow-120", door_flow(1.2)},
      {"door-flow-140", door_flow(1.4)},
      {"door-flow-160", door_flow(1.6)}};
  for (const auto& [stem, area] : models) {
    const std::filesystem::path model = kGeneratedDir / (std::string(stem) + ".glb");
    const std::filesystem::path navmesh = work_dir() / (std::string(stem) + ".navmesh");
    const RunResult r = throng({"-q", "bake", model.string(), "-o", navmesh.string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << stem << ": " << r.err;
    const nlohmann::json counts = nlohmann::json::parse(r.out)["counts"];
    EXPECT_EQ(counts["levels"].get<double>(), 1) << stem;
    EXPECT_NEAR(counts["navigable_area_m2"].get<double>(), area, 0.01) << stem;
    EXPECT_TRUE(std::filesystem::exists(navmesh)) << navmesh;
  }
}

}  // namespace
}  // namespace throng::test
