#pragma once
// The static side of a scene, prepared once before a run: the navmesh (baked
// from the model on first use and cached by content hash), the cell locator
// and wall segments the runtime needs, and every goal as a region with a
// target point on the navigable area. Also the checks of a scene that need
// the navmesh (spawn regions, goals, reachability), whose errors name the
// scene file's line and key.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/navmesh.hpp"
#include "throng/planning/cell_locator.hpp"
#include "throng/scenario/scene.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace throng::scenario {

struct GoalSite {
  std::string name;
  GoalKind kind = GoalKind::exit;
  Polygon2 area;                                // [m] where an agent counts as arrived
  Vec2 target = Vec2::Zero();                   // [m] where paths lead: on the navigable area
  std::uint32_t cell = planning::no_cell;       // the target's cell (no_cell in open scenes)
};

struct SceneWorld {
  std::unique_ptr<navmesh::NavMesh> navmesh;  // null for open scenes
  std::unique_ptr<planning::CellLocator> locator;
  std::vector<Segment2> walls;                // navmesh walls, or the open scene's [[wall]]s
  // Per navmesh cell, the walls (indices into `walls`) of the cell and of
  // the cells sharing a portal with it: what an agent in the cell avoids.
  std::vector<std::uint32_t> cell_walls_begin;  // cells + 1 offsets
  std::vector<std::uint32_t> cell_walls;
  // Per navmesh cell, its corners where a wall meets a portal (door jambs,
  // row ends): where a body can graze what the funnel-cone does not see.
  std::vector<std::uint32_t> cell_corners_begin;  // cells + 1 offsets
  std::vector<Vec2> cell_corners;
  std::vector<GoalSite> goals;                // in scene order
  Aabb2 bounds;                               // [m] walkable area (open: agents' starts and walls, grown later)
  double floor_z = 0;                         // [m] of the one level
  std::filesystem::path navmesh_file;         // where the navmesh came from (cache or scene); empty when open
  bool baked_now = false;                     // the model was baked for this run (no cache entry yet)

  bool open() const { return !navmesh; }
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

// True when p is inside or on the boundary of the polygon.
bool in_area(const Polygon2& polygon, const Vec2& p);
// 0 inside, else the distance to the nearest edge [m].
double distance_to_area(const Polygon2& polygon, const Vec2& p);

Polygon2 box_polygon(const BoxRegion& box);

}  // namespace throng::scenario
