#pragma once
// The .navmesh file: a little-endian binary with a magic number, a format
// version, the bake parameters, the source model hash, a checksum of the
// payload, then every structure of the NavMesh. The same bake gives the same
// bytes. Reading a truncated, foreign, other-version or corrupted file throws
// InputError naming the file.

#include "throng/navmesh/navmesh.hpp"

#include <filesystem>

namespace throng::navmesh {

inline constexpr std::uint32_t kNavmeshFormatVersion = 1;

void write_navmesh(const NavMesh& navmesh, const std::filesystem::path& path);
NavMesh read_navmesh(const std::filesystem::path& path);

// True when the file starts with the .navmesh magic number.
bool is_navmesh_file(const std::filesystem::path& path);

}  // namespace throng::navmesh
