// assimp stays behind this file: nothing else in Throng includes its headers.
#include "throng/mesh/load_model.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <fnmatch.h>
#include <fstream>
#include <system_error>

namespace throng::mesh {

namespace {

bool matches_any(const std::vector<std::string>& patterns, const std::string& name) {
  for (const auto& p : patterns)
    if (fnmatch(p.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

void check_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(status)) throw InputError(path, "is a directory, not a model file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path, "cannot open file for reading");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path, "file is empty");
}

std::array<float, 3> base_colour_of(const aiMaterial* material) {
  aiColor4D c(0.8f, 0.8f, 0.8f, 1.0f);
  if (material->Get(AI_MATKEY_BASE_COLOR, c) != AI_SUCCESS) material->Get(AI_MATKEY_COLOR_DIFFUSE, c);
  return {c.r, c.g, c.b};
}

class SceneFlattener {
 public:
  SceneFlattener(const aiScene& scene, const ImportOptions& options, const std::filesystem::path& path)
      : scene_(scene), options_(options), path_(path) {
    // Y up to Z up is +90 degrees about X: (x, y, z) -> (x, -z, y), which
    // keeps the handedness and so the triangle winding.
    if (options.up == UpAxis::y) axis_ = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
    axis_ *= aiMatrix4x4(static_cast<float>(options.scale), 0, 0, 0, 0, static_cast<float>(options.scale), 0, 0, 0,
                         0, static_cast<float>(options.scale), 0, 0, 0, 0, 1);
  }

  TriangleMesh run() {
    visit(*scene_.mRootNode, axis_);
    return std::move(out_);
  }

 private:
  void visit(const aiNode& node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    const std::string node_name = node.mName.C_Str();
    if (!node_name.empty() && matches_any(options_.ignore_objects, node_name)) return;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) add_mesh(*scene_.mMeshes[node.mMeshes[m]], node_name, world);
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], world);
  }

  void add_mesh(const aiMesh& mesh, const std::string& node_name, const aiMatrix4x4& world) {
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) return;  // points and lines are not surfaces
    const aiMaterial* material = mesh.mMaterialIndex < scene_.mNumMaterials ? scene_.mMaterials[mesh.mMaterialIndex]
                                                                           : nullptr;
    MeshObject object;
    object.name = node_name.empty() ? std::string(mesh.mName.C_Str()) : node_name;
    if (matches_any(options_.ignore_objects, object.name)) return;
    if (material) {
      object.material = material->GetName().C_Str();
      object.base_colour = base_colour_of(material);
      if (matches_any(options_.ignore_materials, object.material)) return;
    }
    const auto base = static_cast<std::uint32_t>(out_.positions.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = world * mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(path_, "vertex " + std::to_string(v) + " of object '" + object.name +
                                    "' is not a finite number");
      out_.positions.emplace_back(p.x, p.y, p.z);
    }
    const auto object_id = static_cast<std::uint32_t>(out_.objects.size());
    bool any = false;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<std::uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw InputError(path_, "face " + std::to_string(f) + " of object '" + object.name +
                                      "' refers to a vertex that does not exist");
        tri[k] = base + face.mIndices[k];
      }
      out_.triangles.push_back(tri);
      out_.triangle_object.push_back(object_id);
      any = true;
    }
    if (any) out_.objects.push_back(std::move(object));
  }

  const aiScene& scene_;
  const ImportOptions& options_;
  const std::filesystem::path& path_;
  aiMatrix4x4 axis_;
  TriangleMesh out_;
};

[[noreturn]] void throw_import_error(const std::filesystem::path& path, std::string why) {
  while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
  // assimp reports a surface-less model in several ways; say it plainly.
  for (const char* no_surface : {"contains no faces", "No meshes", "no meshes"})
    if (why.find(no_surface) != std::string::npos) throw InputError(path, "model has no triangles (" + why + ")");
  if (why.empty()) why = "assimp could not read it";
  throw InputError(path, "cannot read model: " + why);
}

void check_finite(const aiScene& scene, const std::filesystem::path& path) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(path, "vertex " + std::to_string(v) + " of mesh '" + mesh.mName.C_Str() +
                                   "' is not a finite number");
    }
  }
}

}  // namespace

UpAxis parse_up_axis(std::string_view text) {
  if (text == "y" || text == "Y") return UpAxis::y;
  if (text == "z" || text == "Z") return UpAxis::z;
  throw InputError("unknown up axis '" + std::string(text) + "' (expected y or z)");
}

TriangleMesh load_model(const std::filesystem::path& path, const ImportOptions& options) {
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw InputError(path, "scale must be a positive number, got " + std::to_string(options.scale));
  check_file(path);

  Assimp::Importer importer;
  // Points and lines carry no surface; drop them during import.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (!scene) throw_import_error(path, importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    throw InputError(path, "model is incomplete (truncated or corrupt file?)");
  // Check before joining identical vertices: NaN compares equal to nothing,
  // and the join would silently replace a NaN vertex by a neighbour.
  check_finite(*scene, path);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene) throw_import_error(path, importer.GetErrorString());

  TriangleMesh mesh = SceneFlattener(*scene, options, path).run();
  if (mesh.triangles.empty()) throw InputError(path, "model has no triangles");
  log::debug(path.string(), ": ", mesh.triangles.size(), " triangles, ", mesh.objects.size(), " objects");
  return mesh;
}

}  // namespace throng::mesh
