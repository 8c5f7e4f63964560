#pragma once
// Plan views of a baked navmesh, one per bake stage, so a person can check
// each stage by eye: obstacles and the first CDT, the bottleneck refinement,
// the convex cells with portals coloured by width, the abstraction tree's
// groups, and the roadmap.

#include "throng/navmesh/navmesh.hpp"
#include "throng/render/image.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace throng::render {

enum class NavmeshStage { cdt, bottlenecks, cells, tree, roadmap };

std::optional<NavmeshStage> parse_navmesh_stage(std::string_view name);

// Throws std::invalid_argument for a size out of 16..16384 or an empty navmesh.
Image draw_navmesh(const navmesh::NavMesh& navmesh, NavmeshStage stage, int max_size = 1600);

// The cells with a path over them: the crossed portals highlighted, the
// polyline in red, start (green) and goal (red) marked.
Image draw_navmesh_path(const navmesh::NavMesh& navmesh, std::span<const Vec2> path, const Vec2& start,
                        const Vec2& goal, std::span<const std::uint32_t> portals, int max_size = 1600);

}  // namespace throng::render
