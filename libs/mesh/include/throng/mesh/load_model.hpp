#pragma once
// Model import through assimp: OBJ, glTF/GLB, PLY, FBX, STL, DAE and the rest
// of assimp's 40-odd formats become one TriangleMesh.

#include "throng/mesh/triangle_mesh.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace throng::mesh {

enum class UpAxis { y, z };

struct ImportOptions {
  UpAxis up = UpAxis::y;  // the model's up axis; glTF is Y up by definition
  double scale = 1.0;     // model units to metres [Limit: > 0]
  // Objects (node names) and materials to leave out; shell-style patterns
  // ("furniture*", "*_proxy").
  std::vector<std::string> ignore_objects;
  std::vector<std::string> ignore_materials;
};

// Throws InputError naming the file for: a missing or unreadable file, an
// empty file, a format assimp cannot read, a truncated or corrupt file,
// non-finite vertices, or a model with no triangles left.
TriangleMesh load_model(const std::filesystem::path& path, const ImportOptions& options = {});

// Parses "y" / "z" (case-insensitive); throws InputError otherwise.
UpAxis parse_up_axis(std::string_view text);

}  // namespace throng::mesh
