#include "model_files.hpp"

#include "throng/core/error.hpp"
#include "throng/mesh/load_model.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace throng::mesh {
namespace {

using test::scratch_dir;
using test::write_bytes;
using test::write_text;

// The error names the file and says why, in one line.
void expect_input_error(const std::filesystem::path& path, const std::string& why, const ImportOptions& options = {}) {
  try {
    load_model(path, options);
    FAIL() << "loading " << path << " should fail";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(why), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(LoadModel, ObjObjectsAreConvertedFromYUpToZUp) {
  const auto path = scratch_dir("obj") / "cubes.obj";
  write_text(path, test::two_cubes_obj());
  const TriangleMesh mesh = load_model(path);
  EXPECT_EQ(mesh.triangle_count(), 24u);
  ASSERT_EQ(mesh.objects.size(), 2u);
  EXPECT_EQ(mesh.objects[0].name, "left");
  EXPECT_EQ(mesh.objects[1].name, "right");
  const Aabb3 box = mesh.bounds();
  // OBJ y in [0,1] becomes z; OBJ z in [0,1] becomes -y.
  EXPECT_NEAR(box.min.z(), 0, 1e-6);
  EXPECT_NEAR(box.max.z(), 1, 1e-6);
  EXPECT_NEAR(box.min.y(), -1, 1e-6);
  EXPECT_NEAR(box.max.y(), 0, 1e-6);
  EXPECT_NEAR(box.max.x(), 3, 1e-6);
  ASSERT_EQ(mesh.triangle_object.size(), mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const double x = mesh.positions[mesh.triangles[t][0]].x();
    EXPECT_EQ(mesh.triangle_object[t], x < 1.5 ? 0u : 1u);
  }
}

TEST(LoadModel, UpAxisZAndScaleAreApplied) {
  const auto path = scratch_dir("obj_z") / "cubes.obj";
  write_text(path, test::two_cubes_obj());
  ImportOptions options;
  options.up = UpAxis::z;
  options.scale = 2.0;
  const Aabb3 box = load_model(path, options).bounds();
  EXPECT_NEAR(box.max.x(), 6, 1e-6);
  EXPECT_NEAR(box.max.y(), 2, 1e-6);
  EXPECT_NEAR(box.max.z(), 2, 1e-6);
}

TEST(LoadModel, IgnoredObjectsAreLeftOut) {
  const auto path = scratch_dir("obj_ignore") / "cubes.obj";
  write_text(path, test::two_cubes_obj());
  ImportOptions options;
  options.ignore_objects = {"ri*"};
  const TriangleMesh mesh = load_model(path, options);
  ASSERT_EQ(mesh.objects.size(), 1u);
  EXPECT_EQ(mesh.objects[0].name, "left");
  options.ignore_objects = {"*"};
  expect_input_error(path, "no triangles", options);
}

TEST(LoadModel, GltfAndGlbKeepNodeNamesAndMaterialColours) {
  const auto dir = scratch_dir("gltf");
  for (const bool binary : {false, true}) {
    const auto path = dir / (binary ? "floor.glb" : "floor.gltf");
    write_bytes(path, test::floor_quad_gltf(binary));
    const TriangleMesh mesh = load_model(path);
    EXPECT_EQ(mesh.triangle_count(), 2u);
    ASSERT_EQ(mesh.objects.size(), 1u);
    EXPECT_EQ(mesh.objects[0].name, "floor");
    EXPECT_EQ(mesh.objects[0].material, "red");
    EXPECT_FLOAT_EQ(mesh.objects[0].base_colour[0], 1.0f);
    EXPECT_FLOAT_EQ(mesh.objects[0].base_colour[1], 0.0f);
    const Aabb3 box = mesh.bounds();
    // glTF z in [-2, 0] is Y up's "towards the viewer": it becomes y in [0, 2].
    EXPECT_NEAR(box.max.y(), 2, 1e-6);
    EXPECT_NEAR(box.max.x(), 4, 1e-6);
    EXPECT_NEAR(box.size().z(), 0, 1e-6);
    EXPECT_NEAR(mesh.normal(0).z(), 1.0, 1e-6);  // the floor faces up after conversion
  }
}

TEST(LoadModel, PlyAsciiAndBinary) {
  const auto dir = scratch_dir("ply");
  write_text(dir / "a.ply", test::triangle_ply_ascii());
  write_bytes(dir / "b.ply", test::triangle_ply_binary());
  for (const char* name : {"a.ply", "b.ply"}) {
    const TriangleMesh mesh = load_model(dir / name);
    ASSERT_EQ(mesh.triangle_count(), 1u) << name;
    EXPECT_NEAR(mesh.area(0), 0.5, 1e-6);
    EXPECT_NEAR(mesh.normal(0).z(), 1.0, 1e-6);
  }
}

TEST(LoadModelErrors, MissingFile) { expect_input_error(scratch_dir("missing") / "nope.obj", "no such file"); }

TEST(LoadModelErrors, Directory) { expect_input_error(scratch_dir("directory"), "is a directory"); }

TEST(LoadModelErrors, EmptyFile) {
  const auto path = scratch_dir("empty") / "empty.obj";
  write_text(path, "");
  expect_input_error(path, "file is empty");
}

TEST(LoadModelErrors, GarbageBytes) {
  const auto dir = scratch_dir("garbage");
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk += static_cast<char>((i * 7919 + 13) % 251);
  for (const char* name : {"junk.glb", "junk.ply", "junk.fbx", "junk.bin"}) {
    write_bytes(dir / name, junk);
    expect_input_error(dir / name, "cannot read model");
  }
}

TEST(LoadModelErrors, TruncatedGlb) {
  const auto path = scratch_dir("truncated_glb") / "floor.glb";
  const std::string glb = test::floor_quad_gltf(true);
  write_bytes(path, glb.substr(0, glb.size() - 30));
  expect_input_error(path, "cannot read model");
}

TEST(LoadModelErrors, TruncatedBinaryPly) {
  const auto path = scratch_dir("truncated_ply") / "tri.ply";
  const std::string ply = test::triangle_ply_binary();
  write_bytes(path, ply.substr(0, ply.size() - 20));
  expect_input_error(path, "cannot read model");
}

TEST(LoadModelErrors, NonFiniteVertices) {
  const auto dir = scratch_dir("nan");
  write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 0 1\nf 1 2 3\n");
  expect_input_error(dir / "nan.obj", "not a finite number");
  write_text(dir / "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 1\nf 1 2 3\n");
  expect_input_error(dir / "inf.obj", "not a finite number");
}

TEST(LoadModelErrors, ZeroTriangles) {
  const auto dir = scratch_dir("no_triangles");
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\n");
  expect_input_error(dir / "points.obj", "no triangles");
  write_text(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nl 1 2\nl 2 3\n");
  expect_input_error(dir / "lines.obj", "no triangles");
}

TEST(LoadModelErrors, BadScale) {
  const auto path = scratch_dir("scale") / "cubes.obj";
  write_text(path, test::two_cubes_obj());
  ImportOptions options;
  options.scale = 0;
  expect_input_error(path, "scale must be a positive number", options);
  options.scale = std::numeric_limits<double>::quiet_NaN();
  expect_input_error(path, "scale must be a positive number", options);
}

TEST(ParseUpAxis, AcceptsYAndZOnly) {
  EXPECT_EQ(parse_up_axis("y"), UpAxis::y);
  EXPECT_EQ(parse_up_axis("Z"), UpAxis::z);
  EXPECT_THROW(parse_up_axis("x"), InputError);
}

}  // namespace
}  // namespace throng::mesh
