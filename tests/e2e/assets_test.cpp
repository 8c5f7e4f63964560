// End-to-end: `throng inspect` on every scene model and on the external
// Recast demo meshes, loaded in place through assimp.
#include "model_files.hpp"
#include "run_program.hpp"

#include "throng/render/image.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <set>

namespace throng::test {
namespace {

const std::filesystem::path kSourceDir = THRONG_SOURCE_DIR;
const std::filesystem::path kGeneratedDir = THRONG_GENERATED_ASSETS;
const std::filesystem::path kExternalDir = THRONG_EXTERNAL_ASSETS;

nlohmann::json inspect_json(const std::filesystem::path& model, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"inspect", model.string(), "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_program(THRONG_EXE, args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  return nlohmann::json::parse(r.out);
}

// The picture is not blank: many distinct colours, and not all background.
void expect_real_picture(const std::filesystem::path& png) {
  const render::Image image = render::read_png(png);
  ASSERT_GT(image.width, 100);
  std::set<std::uint32_t> colours;
  std::size_t non_background = 0;
  const render::Rgba background = image.at(0, 0);
  for (int y = 0; y < image.height; y += 2)
    for (int x = 0; x < image.width; x += 2) {
      const render::Rgba c = image.at(x, y);
      colours.insert(c[0] << 16 | c[1] << 8 | c[2]);
      non_background += c != background;
    }
  EXPECT_GT(colours.size(), 20u) << png;
  EXPECT_GT(non_background, static_cast<std::size_t>(image.width * image.height / 4 / 10)) << png;
}

std::vector<std::string> exit_names(const nlohmann::json& j) {
  std::vector<std::string> names;
  for (const auto& e : j["exits"]) names.push_back(e["name"]);
  return names;
}

TEST(Assets, BuildingIsAnOfficeFloorWithTwoExits) {
  const auto j = inspect_json(kSourceDir / "assets/building.glb");
  ASSERT_FALSE(j.empty());
  const double sx = j["size_m"][0], sy = j["size_m"][1], sz = j["size_m"][2];
  EXPECT_NEAR(sx, 60, 6);
  EXPECT_NEAR(sy, 40, 5);
  EXPECT_NEAR(sz, 3.2, 0.5);  // 3 m walls on a floor slab
  const auto exits = exit_names(j);
  EXPECT_EQ(std::set<std::string>(exits.begin(), exits.end()), (std::set<std::string>{"exit_main", "exit_side"}));
  for (const auto& e : j["exits"]) {
    const double width = std::max(e["size"][0].get<double>(), e["size"][1].get<double>());
    EXPECT_NEAR(width, e["name"] == "exit_main" ? 1.8 : 1.2, 0.25) << e.dump();
  }
  EXPECT_GT(j["objects"].get<int>(), 40);
}

TEST(Assets, CommittedBuildingMatchesItsGenerator) {
  // assets/building.glb is committed: it must be exactly what the generator
  // makes from seed 1, or a change to the generator was not re-run.
  const auto dir = scratch_dir("building_regen");
  const RunResult r = run_program(THRONG_ASSETGEN_EXE, {"building", "--seed", "1", "-o", (dir / "b.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_bytes(dir / "b.glb"), read_bytes(kSourceDir / "assets/building.glb"));
}

TEST(Assets, GeneratorsAreDeterministicAndSeedDependent) {
  const auto dir = scratch_dir("assetgen_seeds");
  auto make = [&](const char* model, const char* seed, const char* name) {
    const RunResult r = run_program(THRONG_ASSETGEN_EXE, {model, "--seed", seed, "-o", (dir / name).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_bytes(dir / name);
  };
  EXPECT_EQ(make("building", "7", "a.glb"), make("building", "7", "b.glb"));
  EXPECT_NE(make("building", "7", "c.glb"), make("building", "8", "d.glb"));
}

TEST(Assets, StadiumHasSeatsGatesAndObstacles) {
  const auto j = inspect_json(kGeneratedDir / "stadium.glb");
  ASSERT_FALSE(j.empty());
  EXPECT_NEAR(j["size_m"][0].get<double>(), 200, 25);
  EXPECT_NEAR(j["size_m"][1].get<double>(), 160, 25);
  EXPECT_GE(j["exits"].size(), 16u);
  EXPECT_GE(j["objects"].get<int>(), 1200);
  EXPECT_LE(j["objects"].get<int>(), 1800);
  const std::string seats = read_bytes(kGeneratedDir / "stadium_seats.csv");
  const auto lines = std::count(seats.begin(), seats.end(), '\n') - 1;  // minus the header
  EXPECT_GE(lines, 23000);
  EXPECT_LE(lines, 27000);
}

TEST(Assets, CityHasAboutTwentySixHundredBuildings) {
  const auto j = inspect_json(kGeneratedDir / "city.glb");
  ASSERT_FALSE(j.empty());
  EXPECT_NEAR(j["size_m"][0].get<double>(), 1300, 20);
  EXPECT_NEAR(j["size_m"][1].get<double>(), 1300, 20);
  const double height = j["size_m"][2];
  EXPECT_GE(height, 40);
  EXPECT_LE(height, 61);
  const int objects = j["objects"];
  EXPECT_GE(objects, 2400 + 1);  // buildings plus the ground
  EXPECT_LE(objects, 2800 + 1);
}

TEST(Assets, PicturesOfEverySceneModel) {
  const auto dir = scratch_dir("asset_pictures");
  for (const auto& model : {kSourceDir / "assets/building.glb", kGeneratedDir / "stadium.glb", kGeneratedDir / "city.glb"}) {
    const auto png = dir / (model.stem().string() + ".png");
    const RunResult r = run_program(THRONG_EXE, {"-q", "inspect", model.string(), "--png", png.string(), "--size", "800"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_real_picture(png);
  }
}

struct ExternalMesh {
  const char* file;
  std::size_t triangles;
  double min_x, max_x;  // the mesh's x extent in its .obj (Y up; x is unchanged by the conversion)
};

TEST(Assets, ExternalRecastMeshesLoadInPlace) {
  const ExternalMesh meshes[] = {{"nav_test.obj", 1612, -28.9, 62.5},
                                 {"dungeon.obj", 10133, -25.0, 49.3},
                                 {"undulating.obj", 5202, 4999.1, 5098.0}};
  const auto dir = scratch_dir("external_pictures");
  for (const auto& m : meshes) {
    SCOPED_TRACE(m.file);
    const auto path = kExternalDir / m.file;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const auto j = inspect_json(path, {"--png", (dir / (std::string(m.file) + ".png")).string(), "--size", "600"});
    ASSERT_FALSE(j.empty());
    EXPECT_EQ(j["triangles"].get<std::size_t>(), m.triangles);
    EXPECT_NEAR(j["bbox"]["min"][0].get<double>(), m.min_x, 0.1);
    EXPECT_NEAR(j["bbox"]["max"][0].get<double>(), m.max_x, 0.1);
    EXPECT_GT(j["up_facing_area_m2"].get<double>(), 1000);  // real walkable floors, Z up after conversion
    expect_real_picture(dir / (std::string(m.file) + ".png"));
  }
}

}  // namespace
}  // namespace throng::test
