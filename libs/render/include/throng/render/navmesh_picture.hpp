#pragma once
// Plan views of a baked navmesh, one per bake stage, so a person can check
// each stage by eye: obstacles and the first CDT, the bottleneck refinement,
// the convex cells with portals coloured by width, the abstraction tree's
// groups, and the roadmap.

#include "throng/navmesh/navmesh.hpp"
#include "throng/render/image.hpp"

#include <optional>
#include <string_view>

namespace throng::render {

enum class NavmeshStage { cdt, bottlenecks, cells, tree, roadmap };

std::optional<NavmeshStage> parse_navmesh_stage(std::string_view name);

// Throws std::invalid_argument for a size out of 16..16384 or an empty navmesh.
Image draw_navmesh(const navmesh::NavMesh& navmesh, NavmeshStage stage, int max_size = 1600);

}  // namespace throng::render
