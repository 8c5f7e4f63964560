#include "throng/scenario/scene_world.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/core/predicates.hpp"
#include "throng/mesh/load_model.hpp"
#include "throng/navmesh/bake.hpp"
#include "throng/navmesh/measure.hpp"
#include "throng/navmesh/navmesh_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace throng::scenario {
namespace {

// A goal's target is its area's centroid when that is navigable, else the
// navigable sample of the area nearest to it (a door marker straddling a wall).
constexpr double kTargetSampleSpacing = 0.05;  // [m]

Vec2 centroid(const Polygon2& polygon) {
  double a = 0;
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& p = polygon.vertices[i];
    const Vec2& q = polygon.vertices[(i + 1) % polygon.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    a += cross;
    c += (p + q) * cross;
  }
  if (std::abs(a) < 1e-12) {
    for (const Vec2& p : polygon.vertices) c += p;
    return c / static_cast<double>(polygon.size());
  }
  return c / (3 * a);
}

void add_bytes(Hasher& h, double value) { h.add(&value, sizeof value); }
void add_bytes(Hasher& h, int value) { h.add(&value, sizeof value); }
void add_bytes(Hasher& h, const std::string& text) {
  const std::size_t n = text.size();
  h.add(&n, sizeof n);
  h.add(text.data(), n);
}

Polygon2 object_footprint(const mesh::TriangleMesh& model, const std::string& name) {
  std::vector<Vec2> points;
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    if (model.objects[model.triangle_object[t]].name != name) continue;
    for (const std::uint32_t v : model.triangles[t]) points.emplace_back(model.positions[v].x(), model.positions[v].y());
  }
  return convex_hull(std::move(points));
}

std::unique_ptr<navmesh::NavMesh> bake_or_load(const SceneSpec& scene, const WorldOptions& options,
                                               std::filesystem::path& file, bool& baked_now,
                                               const mesh::TriangleMesh* model) {
  if (scene.source.kind == SourceKind::navmesh) {
    file = scene.source.path;
    return std::make_unique<navmesh::NavMesh>(navmesh::read_navmesh(file));
  }
  const std::filesystem::path dir = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
  file = dir / bake_cache_name(scene.source.path, scene.bake);
  if (options.use_cache && std::filesystem::exists(file)) {
    try {
      return std::make_unique<navmesh::NavMesh>(navmesh::read_navmesh(file));
    } catch (const InputError&) {
      // A damaged or older cache entry: bake again and replace it.
    }
  }
  if (options.status) options.status("baking " + scene.source.path.filename().string());
  navmesh::BakeContext context;
  auto nav = std::make_unique<navmesh::NavMesh>();
  try {
    *nav = navmesh::bake(*model, scene.bake.params, context);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(scene.source.path, e.message());
  }
  nav->source_hash = hash_file(scene.source.path);
  nav->source_name = scene.source.path.filename().string();
  baked_now = true;
  if (options.use_cache) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::filesystem::path partial = file.string() + ".partial";
    try {  // an unwritable cache only costs the next run a bake
      navmesh::write_navmesh(*nav, partial);
      std::filesystem::rename(partial, file, ec);
    } catch (const InputError&) {
      std::filesystem::remove(partial, ec);
    }
  }
  return nav;
}

// The target of a goal area: navigable, as central as possible.
bool place_target(const planning::CellLocator& locator, double z, GoalSite& site) {
  const Vec2 c = centroid(site.area);
  std::uint32_t cell = locator.locate(Vec3(c.x(), c.y(), z));
  if (cell != planning::kNoCell) {
    site.target = c;
    site.cell = cell;
    return true;
  }
  const Aabb2 box = site.area.bounds();
  double best = INFINITY;
  for (double y = box.min.y(); y <= box.max.y(); y += kTargetSampleSpacing)
    for (double x = box.min.x(); x <= box.max.x(); x += kTargetSampleSpacing) {
      const Vec2 p(x, y);
      const double d = (p - c).squaredNorm();
      if (d >= best || !in_area(site.area, p)) continue;
      cell = locator.locate(Vec3(x, y, z));
      if (cell == planning::kNoCell) continue;
      best = d;
      site.target = p;
      site.cell = cell;
    }
  return std::isfinite(best);
}

std::string kind_key(const GoalRegion& region) {
  if (std::holds_alternative<BoxRegion>(region)) return "goal.box";
  if (std::holds_alternative<Polygon2>(region)) return "goal.polygon";
  return "goal.object";
}

}  // namespace

std::filesystem::path default_cache_dir() {
  if (const char* dir = std::getenv("THRONG_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "throng";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "throng";
  return ".throng-cache";
}

std::string bake_cache_name(const std::filesystem::path& model, const BakeConfig& config) {
  Hasher h;
  const std::uint64_t content = hash_file(model);
  h.add(&content, sizeof content);
  const navmesh::BakeParams& p = config.params;
  for (double v : {p.step_height, p.head_height, p.max_slope_deg, p.cell_size, p.min_region_area,
                   p.min_region_fraction, p.collinear_angle_deg, p.collinear_distance, p.agent_radius})
    add_bytes(h, v);
  for (int v : {p.key_points, p.max_node_boundary_keys}) add_bytes(h, v);
  for (const Vec3& s : p.seeds)
    for (int k = 0; k < 3; ++k) add_bytes(h, s[k]);
  add_bytes(h, static_cast<int>(config.import.up));
  add_bytes(h, config.import.scale);
  for (const auto* list : {&config.import.ignore_objects, &config.import.ignore_materials}) {
    add_bytes(h, static_cast<int>(list->size()));
    for (const std::string& pattern : *list) add_bytes(h, pattern);
  }
  add_bytes(h, static_cast<int>(navmesh::kNavmeshFormatVersion));
  return model.stem().string() + "-" + to_hex(h.value()) + ".navmesh";
}

Polygon2 convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return {points};
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  const auto turn_left = [&](const Vec2& c) { return orientation(hull[k - 2], hull[k - 1], c) == Orientation::counter_clockwise; };
  for (const Vec2& p : points) {
    while (k >= 2 && !turn_left(p)) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && !turn_left(points[i])) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return {hull};
}

Polygon2 box_polygon(const BoxRegion& box) {
  return {{box.min, Vec2(box.max.x(), box.min.y()), box.max, Vec2(box.min.x(), box.max.y())}};
}

std::unique_ptr<SceneWorld> prepare_world(const SceneSpec& scene, const WorldOptions& options) {
  auto world = std::make_unique<SceneWorld>();
  if (scene.source.kind == SourceKind::open) {
    world->walls = scene.walls;
    for (const Segment2& w : world->walls) {
      world->bounds.add(w.a);
      world->bounds.add(w.b);
    }
    for (const GoalSpec& g : scene.goals) {
      GoalSite site{g.name, g.kind, {}, Vec2::Zero(), planning::kNoCell, g.reconsider_when_congested};
      if (const auto* box = std::get_if<BoxRegion>(&g.region)) site.area = box_polygon(*box);
      if (const auto* polygon = std::get_if<Polygon2>(&g.region)) site.area = *polygon;
      site.target = centroid(site.area);
      world->goals.push_back(std::move(site));
    }
    return world;
  }
  // The model is read when it is baked or when a goal names one of its objects.
  const bool needs_objects = std::any_of(scene.goals.begin(), scene.goals.end(), [](const GoalSpec& g) {
    return std::holds_alternative<ModelObject>(g.region);
  });
  std::unique_ptr<mesh::TriangleMesh> model;
  const auto load = [&] {
    if (!model) model = std::make_unique<mesh::TriangleMesh>(mesh::load_model(scene.source.path, scene.bake.import));
  };
  if (scene.source.kind == SourceKind::model) {
    const std::filesystem::path dir = options.cache_dir.empty() ? default_cache_dir() : options.cache_dir;
    if (needs_objects || !options.use_cache || !std::filesystem::exists(dir / bake_cache_name(scene.source.path, scene.bake)))
      load();
  }
  std::unique_ptr<navmesh::NavMesh> nav = bake_or_load(scene, options, world->navmesh_file, world->baked_now, model.get());
  if (!model && scene.source.kind == SourceKind::model && world->baked_now) load();  // cache entry was unreadable
  if (nav->cells.level_heights.size() != 1)
    throw InputError(scene.file, "the navmesh has " + std::to_string(nav->cells.level_heights.size()) +
                                     " levels: the runtime simulates scenes with one level");
  runtime::attach_navmesh(*world, std::move(nav));
  for (const GoalSpec& g : scene.goals) {
    GoalSite site{g.name, g.kind, {}, Vec2::Zero(), planning::kNoCell, g.reconsider_when_congested};
    if (const auto* box = std::get_if<BoxRegion>(&g.region)) site.area = box_polygon(*box);
    if (const auto* polygon = std::get_if<Polygon2>(&g.region)) site.area = *polygon;
    if (const auto* object = std::get_if<ModelObject>(&g.region)) {
      if (scene.source.kind != SourceKind::model)
        throw InputError(scene.file, "goal.object: \"" + object->name + "\" needs the scene's model, not a navmesh",
                         g.line);
      load();
      site.area = object_footprint(*model, object->name);
      if (site.area.size() < 3)
        throw InputError(scene.file, "goal.object: the model has no object \"" + object->name + "\" with an area",
                         g.line);
    }
    if (!place_target(*world->locator, world->floor_z, site))
      throw InputError(scene.file, kind_key(g.region) + ": goal \"" + g.name + "\" is not on the navigable area",
                       g.line);
    world->goals.push_back(std::move(site));
  }
  return world;
}

}  // namespace throng::scenario
