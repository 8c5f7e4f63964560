#pragma once
// Small model files written on the fly for tests, in the formats assimp reads.

#include <filesystem>
#include <string>

namespace throng::test {

// A fresh, empty folder under the system temp directory for one test.
std::filesystem::path scratch_dir(const std::string& name);

void write_text(const std::filesystem::path& path, const std::string& text);
void write_bytes(const std::filesystem::path& path, const std::string& bytes);
std::string read_bytes(const std::filesystem::path& path);

// Two unit cubes as OBJ objects "left" (x in [0,1]) and "right" (x in [2,3]),
// Y up, y in [0, 1] (so z in [0, 1] after conversion to Z up).
std::string two_cubes_obj();

// A glTF 2.0 scene with one named node "floor" holding a 4 x 2 m quad at y = 0
// (Y up) with a red material named "red"; `binary` selects .glb over .gltf.
std::string floor_quad_gltf(bool binary);

// An ASCII and a binary little-endian PLY of one triangle.
std::string triangle_ply_ascii();
std::string triangle_ply_binary();

}  // namespace throng::test
