#pragma once
// The static side of a scene, prepared once before a run: the runtime's
// World (the navmesh, baked from the model on first use and cached by
// content hash, its walls and cell boundaries, and every goal as a region
// with a target point on the navigable area). Also the checks of a scene that need
// the navmesh (spawn regions, goals, reachability), whose errors name the
// scene file's line and key.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/navmesh.hpp"
#include "throng/runtime/world.hpp"
#include "throng/scenario/scene.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace throng::scenario {

using runtime::GoalSite;

// The runtime's world, with where its navmesh came from.
struct SceneWorld : runtime::World {
  std::filesystem::path navmesh_file;  // where the navmesh came from (cache or scene); empty when open
  bool baked_now = false;              // the model was baked for this run (no cache entry yet)
};

struct WorldOptions {
  std::filesystem::path cache_dir;  // baked navmeshes; empty: default_cache_dir()
  bool use_cache = true;
  // Called with a one-line status while baking (may be empty).
  std::function<void(const std::string&)> status;
};

// $THRONG_CACHE_DIR, else $XDG_CACHE_HOME/throng, else ~/.cache/throng, else ./.throng-cache.
std::filesystem::path default_cache_dir();

// The cache file name for a model and bake configuration: changes when the
// model's bytes or any bake or import option change.
std::string bake_cache_name(const std::filesystem::path& model, const BakeConfig& config);

// Loads or bakes the navmesh, resolves goals and checks the scene against
// the navmesh. Throws InputError (scene file, line, key) when a goal or
// spawn region is not on the navigable area, or a model object is unknown;
// InputError naming the model when the bake fails.
std::unique_ptr<SceneWorld> prepare_world(const SceneSpec& scene, const WorldOptions& options = {});

// 2D convex hull, counter-clockwise, of the points (collinear points dropped).
Polygon2 convex_hull(std::vector<Vec2> points);

using runtime::distance_to_area;
using runtime::in_area;

Polygon2 box_polygon(const BoxRegion& box);

}  // namespace throng::scenario
