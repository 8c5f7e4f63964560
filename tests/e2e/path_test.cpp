// End-to-end tests of `throng path` on the baked office building.
#include "model_files.hpp"
#include "run_program.hpp"

#include "throng/render/image.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

namespace throng::test {
namespace {

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }

std::filesystem::path baked_building() {
  static const std::filesystem::path out = [] {
    // One folder per process: CTest runs these tests as parallel processes.
    const auto dir = scratch_dir("path_building_" + std::to_string(getpid()));
    const RunResult r = throng({"-q", "bake", std::string(THRONG_SOURCE_DIR) + "/assets/building.glb", "-o",
                                (dir / "building.navmesh").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir / "building.navmesh";
  }();
  return out;
}

TEST(Path, LobbyToTheSouthCorridorAsJson) {
  // From the lobby (west) to the east end of the south corridor.
  const RunResult r = throng({"path", baked_building().string(), "--from", "3,20", "--to", "55,6.5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"found", "length_m", "points", "portals", "expanded_nodes", "time_us"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j["found"].get<bool>());
  const double straight = std::hypot(55 - 3, 20 - 6.5);
  const double length = j["length_m"];
  EXPECT_GE(length, straight - 1e-9);
  EXPECT_LT(length, 1.6 * straight);
  const auto& points = j["points"];
  ASSERT_GE(points.size(), 2u);
  EXPECT_NEAR(points.front()[0].get<double>(), 3, 1e-9);
  EXPECT_NEAR(points.back()[1].get<double>(), 6.5, 1e-9);
  double sum = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    sum += std::hypot(points[i][0].get<double>() - points[i - 1][0].get<double>(),
                      points[i][1].get<double>() - points[i - 1][1].get<double>());
  EXPECT_NEAR(sum, length, 1e-6);
  EXPECT_GT(j["portals"].size(), 0u);
  for (const auto& p : j["portals"]) EXPECT_GE(p["width_m"].get<double>(), 0.5);
}

TEST(Path, FlatAndHierarchicalAgreeAndThePictureIsDrawn) {
  const auto dir = scratch_dir("path_picture_" + std::to_string(getpid()));
  const std::string nav = baked_building().string();
  const RunResult h = throng({"path", nav, "--from", "3,20", "--to", "40,36", "--json"});
  const RunResult f = throng({"path", nav, "--from", "3,20", "--to", "40,36", "--json", "--flat"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_NEAR(nlohmann::json::parse(h.out)["length_m"].get<double>(),
              nlohmann::json::parse(f.out)["length_m"].get<double>(), 1e-6);
  const RunResult p = throng({"-q", "path", nav, "--from", "3,20", "--to", "40,36", "--png", (dir / "p.png").string()});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const render::Image image = render::read_png(dir / "p.png");
  int red = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const auto c = image.at(x, y);
      red += c[0] > 180 && c[1] < 80 && c[2] < 80;
    }
  EXPECT_GT(red, 200) << "the path is drawn in red";
}

TEST(Path, TextOutputListsPortalsAndTheSmoothedPath) {
  const RunResult r = throng({"path", baked_building().string(), "--from", "3,20", "--to", "55,6.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("portals"), std::string::npos);
  EXPECT_NE(r.out.find("smoothed path"), std::string::npos);
}

TEST(PathErrors, PointsOffTheNavigableAreaAndBadUsage) {
  const std::string nav = baked_building().string();
  const RunResult off = throng({"path", nav, "--from", "30,0", "--to", "55,6.5"});
  EXPECT_EQ(off.exit_code, 1) << off.err;
  EXPECT_EQ(off.error_lines(), 1);
  EXPECT_NE(off.err.find("not on the navigable area"), std::string::npos) << off.err;
  const RunResult bad = throng({"path", nav, "--from", "3;20", "--to", "55,6.5"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--from"), std::string::npos) << bad.err;
  const RunResult missing = throng({"path", nav, "--from", "3,20"});
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  const RunResult no_file = throng({"path", "/nonexistent.navmesh", "--from", "3,20", "--to", "55,6.5"});
  EXPECT_EQ(no_file.exit_code, 1) << no_file.err;
}

TEST(Path, WideAgentsFindNoWayThroughOfficeDoors) {
  // An office (north band) behind a door of at most 1.2 m: a 0.7 m radius agent cannot leave it.
  const RunResult r =
      throng({"path", baked_building().string(), "--from", "20,38", "--to", "3,20", "--radius", "0.7", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["found"].get<bool>());
}

}  // namespace
}  // namespace throng::test
