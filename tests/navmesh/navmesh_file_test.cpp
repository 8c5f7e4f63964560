#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/navmesh/navmesh_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

namespace throng::navmesh {
namespace {

// Two unit-square cells side by side, one portal between them, a tree with
// one abstract root, a roadmap with one key point.
NavMesh small_navmesh() {
  NavMesh n;
  n.params.key_points = 1;
  n.params.seeds = {Vec3(0.5, 0.5, 0)};
  n.source_hash = 0x1234abcdULL;
  n.source_name = "two_cells.obj";
  n.counts = {{"cells", 2}, {"portals", 1}};
  LevelStages level;
  level.height = 0;
  level.navigable_area_m2 = 2;
  level.obstacles = {{{0, 0}, {2, 0}}, {{2, 0}, {2, 1}}};
  Triangulation t;
  t.vertices = {{0, 0}, {1, 0}, {1, 1}};
  t.vertex_generated = {0, 0, 1};
  t.triangles = {{0, 1, 2}};
  t.neighbours = {{-1, -1, -1}};
  t.constrained = {{1, 0, 1}};
  t.navigable = {1};
  level.cdt = t;
  level.refined = t;
  n.levels = {level};
  n.cells.vertices = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
  n.cells.level_heights = {0};
  n.cells.cells = {{{0, 1, 4, 5}, {-1, 0, -1, -1}, 0, 1.0}, {{1, 2, 3, 4}, {-1, -1, -1, 0}, 0, 1.0}};
  n.cells.portals = {{1, 4, {0, 1}, 1.0}};
  n.tree.leaf_count = 2;
  n.tree.nodes = {{{}, 2, 0, {0}}, {{}, 2, 0, {0}}, {{0, 1}, AbstractNode::kNone, 1, {}}};
  n.tree.root = 2;
  n.tree.depth = 1;
  n.roadmap.keys_per_portal = 1;
  n.roadmap.key_points = {{{1, 0.5}, 0}};
  n.roadmap.node_first_path = {0, 0, 0, 0};
  n.roadmap.node_has_paths = {1, 1, 1};
  return n;
}

std::filesystem::path temp_file(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void put_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

void expect_error(const std::filesystem::path& path, const std::string& why) {
  try {
    read_navmesh(path);
    FAIL() << "reading should fail: " << why;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(NavmeshFile, RoundTripKeepsEverythingAndIsByteStable) {
  const auto a = temp_file("throng_rt_a.navmesh"), b = temp_file("throng_rt_b.navmesh");
  write_navmesh(small_navmesh(), a);
  EXPECT_TRUE(is_navmesh_file(a));
  const NavMesh back = read_navmesh(a);
  EXPECT_EQ(back.source_hash, 0x1234abcdULL);
  EXPECT_EQ(back.source_name, "two_cells.obj");
  EXPECT_EQ(back.counts.at("portals"), 1);
  ASSERT_EQ(back.cells.cells.size(), 2u);
  EXPECT_EQ(back.cells.cells[1].vertices, (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(back.cells.portals[0].cells[1], 1u);
  EXPECT_EQ(back.tree.root, 2u);
  EXPECT_EQ(back.tree.nodes[2].children, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(back.levels[0].refined.vertex_generated[2], 1);
  EXPECT_EQ(back.roadmap.key_points[0].position, Vec2(1, 0.5));
  EXPECT_EQ(back.params.seeds[0], Vec3(0.5, 0.5, 0));
  write_navmesh(back, b);
  EXPECT_EQ(bytes_of(a), bytes_of(b));
}

TEST(NavmeshFile, TruncatedFilesAreClearErrors) {
  const auto good = temp_file("throng_trunc_src.navmesh"), bad = temp_file("throng_trunc.navmesh");
  write_navmesh(small_navmesh(), good);
  const std::string bytes = bytes_of(good);
  put_bytes(bad, bytes.substr(0, 20));
  expect_error(bad, "truncated");
  for (std::size_t cut : {bytes.size() - 1, bytes.size() / 2, std::size_t{33}}) {
    put_bytes(bad, bytes.substr(0, cut));
    expect_error(bad, "truncated");
  }
}

TEST(NavmeshFile, ForeignFilesAreRejected) {
  const auto path = temp_file("throng_foreign.navmesh");
  put_bytes(path, "\x89PNG\r\n\x1a\n and then some bytes that are not ours");
  EXPECT_FALSE(is_navmesh_file(path));
  expect_error(path, "not a Throng .navmesh file");
  put_bytes(path, "");
  expect_error(path, "not a Throng .navmesh file");
  expect_error(temp_file("throng_no_such.navmesh"), "no such file");
}

TEST(NavmeshFile, OtherVersionsAskForANewBake) {
  const auto path = temp_file("throng_version.navmesh");
  write_navmesh(small_navmesh(), path);
  std::string bytes = bytes_of(path);
  const std::uint32_t old_version = 0;
  std::memcpy(bytes.data() + 8, &old_version, 4);
  put_bytes(path, bytes);
  expect_error(path, "format version 0");
}

TEST(NavmeshFile, FlippedBytesFailTheChecksum) {
  const auto path = temp_file("throng_flip.navmesh");
  write_navmesh(small_navmesh(), path);
  const std::string good = bytes_of(path);
  for (std::size_t at : {std::size_t{40}, good.size() / 2, good.size() - 1}) {
    std::string bytes = good;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x20);
    put_bytes(path, bytes);
    expect_error(path, "checksum mismatch");
  }
}

TEST(NavmeshFile, BadIndicesBehindAValidChecksumAreCaught) {
  // A file written by a buggy or hostile program: the checksum matches, but a
  // portal points at a cell that does not exist. Reading must not crash.
  NavMesh n = small_navmesh();
  n.cells.portals[0].cells[1] = 7;
  const auto path = temp_file("throng_bad_index.navmesh");
  write_navmesh(n, path);
  expect_error(path, "corrupted");
  n = small_navmesh();
  n.tree.nodes[0].parent = 99;
  write_navmesh(n, path);
  expect_error(path, "corrupted");
  // A cycle in the tree, key points of a roadmap made for another k, and
  // roadmap ranges that do not match the tree: each would crash or hang a
  // planner, so each is refused when read.
  n = small_navmesh();
  n.tree.nodes[2].parent = 0;
  write_navmesh(n, path);
  expect_error(path, "corrupted");
  n = small_navmesh();
  n.roadmap.keys_per_portal = 2;
  write_navmesh(n, path);
  expect_error(path, "corrupted");
  n = small_navmesh();
  n.roadmap.keys_per_portal = 0;
  write_navmesh(n, path);
  expect_error(path, "corrupted");
  n = small_navmesh();
  n.roadmap.node_first_path.clear();
  write_navmesh(n, path);
  expect_error(path, "corrupted");
}

TEST(NavmeshFile, UnwritablePathIsAnInputError) {
  EXPECT_THROW(write_navmesh(small_navmesh(), "/nonexistent-dir/x.navmesh"), InputError);
}

}  // namespace
}  // namespace throng::navmesh
