// End-to-end tests of `throng bake` and `throng inspect FILE.navmesh`.
#include "model_files.hpp"
#include "run_program.hpp"

#include "throng/render/image.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <set>
#include <sstream>

namespace throng::test {
namespace {

const std::filesystem::path kSourceDir = THRONG_SOURCE_DIR;
const std::filesystem::path kExternalDir = THRONG_EXTERNAL_ASSETS;

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }

void expect_one_error(const RunResult& r, int code, const std::string& fragment) {
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.error_lines(), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

nlohmann::json inspect_json(const std::filesystem::path& navmesh) {
  const RunResult r = throng({"inspect", navmesh.string(), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

// OBJ text of a floor [0,w]x[0,d] at height 0 (Z up: written with --up z)
// and axis-aligned boxes given as x0 y0 x1 y1 height.
std::string floor_with_boxes(double w, double d, const std::vector<std::array<double, 5>>& boxes, double offset = 0) {
  std::ostringstream s;
  s.precision(17);
  int v = 0;
  auto quad = [&](std::array<double, 3> a, std::array<double, 3> b, std::array<double, 3> c, std::array<double, 3> e) {
    for (const auto& p : {a, b, c, e}) s << "v " << p[0] + offset << ' ' << p[1] + offset << ' ' << p[2] << "\n";
    s << "f " << v + 1 << ' ' << v + 2 << ' ' << v + 3 << ' ' << v + 4 << "\n";
    v += 4;
  };
  s << "o floor\n";
  quad({0, 0, 0}, {w, 0, 0}, {w, d, 0}, {0, d, 0});
  int n = 0;
  for (const auto& [x0, y0, x1, y1, h] : boxes) {
    s << "o box_" << n++ << "\n";
    quad({x0, y0, h}, {x1, y0, h}, {x1, y1, h}, {x0, y1, h});
    quad({x0, y0, 0}, {x1, y0, 0}, {x1, y0, h}, {x0, y0, h});
    quad({x1, y0, 0}, {x1, y1, 0}, {x1, y1, h}, {x1, y0, h});
    quad({x1, y1, 0}, {x0, y1, 0}, {x0, y1, h}, {x1, y1, h});
    quad({x0, y1, 0}, {x0, y0, 0}, {x0, y0, h}, {x0, y1, h});
  }
  return s.str();
}

TEST(Bake, BuildingBakesToANavmeshWithEveryStage) {
  const auto dir = scratch_dir("bake_building");
  const auto out = dir / "building.navmesh";
  const RunResult r = throng({"bake", (kSourceDir / "assets/building.glb").string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"slice", "cells", "portals", "tree depth", "dead ends", "crossroads"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  const auto j = inspect_json(out);
  ASSERT_FALSE(j.empty());
  for (const char* key : {"cells", "portals", "constrained_segments", "free_segments", "navigable_area_m2", "levels",
                          "tree_depth", "bbox"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["levels"].get<int>(), 1);
  EXPECT_GT(j["cells"].get<int>(), 50);
  EXPECT_GT(j["portals"].get<int>(), 50);
  EXPECT_GT(j["tree_depth"].get<int>(), 2);
  // The office floor is 60 x 40 m less walls and furniture: well over half of it is free.
  const double area = j["navigable_area_m2"];
  EXPECT_GT(area, 1500);
  EXPECT_LT(area, 2400);
  for (const char* stage : {"cdt", "bottlenecks", "cells", "tree", "roadmap"}) {
    const auto png = dir / (std::string(stage) + ".png");
    const RunResult p = throng({"-q", "inspect", out.string(), "--stage", stage, "--png", png.string(), "--size", "600"});
    ASSERT_EQ(p.exit_code, 0) << stage << ": " << p.err;
    const render::Image image = render::read_png(png);
    std::set<std::uint32_t> colours;
    for (int y = 0; y < image.height; y += 3)
      for (int x = 0; x < image.width; x += 3) {
        const auto c = image.at(x, y);
        colours.insert(c[0] << 16 | c[1] << 8 | c[2]);
      }
    EXPECT_GT(colours.size(), 5u) << stage;
  }
}

TEST(Bake, SameModelAndOptionsGiveTheSameBytes) {
  const auto dir = scratch_dir("bake_determinism");
  const std::string model = (kSourceDir / "assets/building.glb").string();
  ASSERT_EQ(throng({"-q", "bake", model, "-o", (dir / "a.navmesh").string()}).exit_code, 0);
  ASSERT_EQ(throng({"-q", "bake", model, "-o", (dir / "b.navmesh").string()}).exit_code, 0);
  EXPECT_EQ(read_bytes(dir / "a.navmesh"), read_bytes(dir / "b.navmesh"));
}

TEST(Bake, ExternalMeshesBake) {
  const auto dir = scratch_dir("bake_external");
  for (const char* name : {"nav_test.obj", "dungeon.obj", "undulating.obj"}) {
    SCOPED_TRACE(name);
    const auto out = dir / (std::string(name) + ".navmesh");
    const RunResult r = throng({"-q", "bake", (kExternalDir / name).string(), "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = inspect_json(out);
    EXPECT_GT(j["cells"].get<int>(), 10);
    EXPECT_GT(j["navigable_area_m2"].get<double>(), 500);
  }
}

TEST(Bake, ConfigFileAndCommandLineOptions) {
  const auto dir = scratch_dir("bake_config");
  write_text(dir / "room.obj", floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}}}));
  write_text(dir / "bake.toml", "[bake]\nup = \"z\"\ncell_size = 0.25\nkey_points = 2\n");
  const RunResult r = throng({"-q", "bake", (dir / "room.obj").string(), "--config", (dir / "bake.toml").string(),
                              "-o", (dir / "room.navmesh").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = inspect_json(dir / "room.navmesh");
  EXPECT_NEAR(j["navigable_area_m2"].get<double>(), 200 - 4, 1e-6);  // exact: floor minus the box
  EXPECT_EQ(j["counts"]["key_points"].get<double>(), 2 * j["portals"].get<double>());
  write_text(dir / "bad.toml", "[bake]\nup = \"z\"\ncell_sise = 0.25\n");
  expect_one_error(throng({"bake", (dir / "room.obj").string(), "--config", (dir / "bad.toml").string()}), 1,
                   "bad.toml:3: bake.cell_sise: unknown key");
  write_text(dir / "neg.toml", "[bake]\ncell_size = -1\n");
  expect_one_error(throng({"bake", (dir / "room.obj").string(), "--config", (dir / "neg.toml").string()}), 1,
                   "cell_size");
  expect_one_error(throng({"bake", (dir / "room.obj").string(), "--seed", "1,x"}), 2, "--seed");
}

TEST(BakeErrors, ModelWithNoFloor) {
  const auto dir = scratch_dir("bake_no_floor");
  write_text(dir / "wall.obj", "v 0 0 0\nv 5 0 0\nv 5 0 3\nv 0 0 3\nf 1 2 3 4\n");
  expect_one_error(throng({"bake", (dir / "wall.obj").string(), "--up", "z", "-o", (dir / "x.navmesh").string()}), 1,
                   "wall.obj");
}

TEST(BakeErrors, SeedInsideAnObstacle) {
  const auto dir = scratch_dir("bake_seed");
  write_text(dir / "room.obj", floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}}}));
  expect_one_error(throng({"bake", (dir / "room.obj").string(), "--up", "z", "--seed", "9,5,0", "-o",
                           (dir / "x.navmesh").string()}),
                   1, "obstacle");
  // A seed in the open bakes.
  EXPECT_EQ(throng({"-q", "bake", (dir / "room.obj").string(), "--up", "z", "--seed", "2,2,0", "-o",
                    (dir / "y.navmesh").string()})
                .exit_code,
            0);
}

TEST(BakeErrors, DegenerateModelFailsClearly) {
  const auto dir = scratch_dir("bake_degenerate");
  write_text(dir / "flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\n");
  const RunResult r = throng({"bake", (dir / "flat.obj").string(), "-o", (dir / "x.navmesh").string()});
  expect_one_error(r, 1, "flat.obj");
}

TEST(BakeErrors, DuplicateGeometryBakesLikeTheOriginal) {
  const auto dir = scratch_dir("bake_duplicate");
  const std::string once = floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}}});
  write_text(dir / "once.obj", once);
  write_text(dir / "twice.obj", floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}, {8, 4, 10, 6, 1.0}}}));
  for (const char* name : {"once", "twice"})
    ASSERT_EQ(throng({"-q", "bake", (dir / (std::string(name) + ".obj")).string(), "--up", "z", "-o",
                      (dir / (std::string(name) + ".navmesh")).string()})
                  .exit_code,
              0)
        << name;
  const auto a = inspect_json(dir / "once.navmesh"), b = inspect_json(dir / "twice.navmesh");
  EXPECT_EQ(a["cells"], b["cells"]);
  EXPECT_NEAR(a["navigable_area_m2"].get<double>(), b["navigable_area_m2"].get<double>(), 1e-9);
}

TEST(BakeErrors, HugeCoordinatesFailClearly) {
  const auto dir = scratch_dir("bake_huge");
  write_text(dir / "far.obj", floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}}}, 1e7));
  expect_one_error(throng({"bake", (dir / "far.obj").string(), "--up", "z", "-o", (dir / "x.navmesh").string()}), 1,
                   "far.obj");
}

TEST(BakeErrors, BrokenNavmeshFilesAreOneErrorLine) {
  const auto dir = scratch_dir("bake_broken_file");
  write_text(dir / "room.obj", floor_with_boxes(20, 10, {{{8, 4, 10, 6, 1.0}}}));
  ASSERT_EQ(throng({"-q", "bake", (dir / "room.obj").string(), "--up", "z", "-o", (dir / "ok.navmesh").string()})
                .exit_code,
            0);
  const std::string bytes = read_bytes(dir / "ok.navmesh");
  write_bytes(dir / "cut.navmesh", bytes.substr(0, bytes.size() / 2));
  expect_one_error(throng({"inspect", (dir / "cut.navmesh").string()}), 1, "truncated");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 1);
  write_bytes(dir / "flip.navmesh", flipped);
  expect_one_error(throng({"inspect", (dir / "flip.navmesh").string()}), 1, "checksum");
  write_bytes(dir / "foreign.navmesh", "hello, I am not a navmesh at all");
  expect_one_error(throng({"inspect", (dir / "foreign.navmesh").string()}), 1, "not a Throng .navmesh file");
  expect_one_error(throng({"inspect", (dir / "ok.navmesh").string(), "--stage", "walls"}), 2, "--stage");
}

}  // namespace
}  // namespace throng::test
