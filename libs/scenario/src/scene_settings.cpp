// The scene's single tables: [scene], [simulation], [output], and the
// [[wall]] polylines of open scenes.
#include "scene_reading.hpp"

#include <algorithm>
#include <cstdlib>
#include <string_view>
#include <stdexcept>

namespace throng::scenario::detail {

namespace {

template <class Parse>
auto read_named_enum(const TomlTable& t, std::string_view key, Parse parse, decltype(parse("")) fallback) {
  const std::optional<std::string> text = t.text(key);
  if (!text) return fallback;
  try {
    return parse(*text);
  } catch (const std::invalid_argument& e) {
    t.fail(key, e.what());
  }
}

}  // namespace

void read_scene_table(const TomlTable& root, SceneSpec& scene) {
  const std::optional<TomlTable> t = root.subtable("scene");
  if (!t) return;
  t->allow_only({"name", "model", "navmesh"});
  if (const auto name = t->text("name")) {
    if (name->empty()) t->fail("name", "must not be empty");
    scene.name = *name;
  }
  if (t->has("model") && t->has("navmesh")) t->fail("navmesh", "give model or navmesh, not both");
  if (t->has("model")) scene.source = {SourceKind::model, read_existing_path(*t, "model")};
  if (t->has("navmesh")) scene.source = {SourceKind::navmesh, read_existing_path(*t, "navmesh")};
}

SimulationSpec read_simulation(const TomlTable& root) {
  SimulationSpec s;
  const std::optional<TomlTable> t = root.subtable("simulation");
  if (!t) return s;
  t->allow_only({"dt", "stop", "duration_s", "max_steps", "seed", "threads", "local_model", "neighbour_graph",
                 "max_neighbours", "neighbour_distance_m", "time_horizon_s", "wall_time_horizon_s", "on_exit",
                 "stuck_after_s", "density_speed", "keep_right"});
  s.dt = t->positive("dt").value_or(s.dt);
  s.stop = read_choice(*t, "stop", {{"all_exited", StopCondition::all_exited}, {"duration", StopCondition::duration}},
                       s.stop);
  s.duration_s = t->positive("duration_s");
  if (s.stop == StopCondition::duration && !s.duration_s) t->fail("duration_s", "required when stop = \"duration\"");
  s.max_steps = static_cast<std::uint64_t>(t->integer_at_least("max_steps", 0).value_or(0));
  s.seed = static_cast<std::uint64_t>(t->integer_at_least("seed", 0).value_or(1));
  if (const auto threads = t->integer_at_least("threads", 0)) {
    if (*threads > 4096) t->fail("threads", "must be <= 4096, got " + std::to_string(*threads));
    s.threads = static_cast<int>(*threads);
  }
  s.local_model = read_named_enum(*t, "local_model", crowd::parse_local_model, s.local_model);
  s.neighbour_graph = read_named_enum(*t, "neighbour_graph", crowd::parse_neighbour_graph, s.neighbour_graph);
  if (const auto k = t->integer_at_least("max_neighbours", 1)) s.max_neighbours = static_cast<std::size_t>(*k);
  s.neighbour_distance_m = t->positive("neighbour_distance_m").value_or(s.neighbour_distance_m);
  s.time_horizon_s = t->positive("time_horizon_s").value_or(s.time_horizon_s);
  s.wall_time_horizon_s = t->positive("wall_time_horizon_s").value_or(s.wall_time_horizon_s);
  s.on_exit = read_choice(*t, "on_exit", {{"remove", OnExit::remove}, {"stand", OnExit::stand}}, s.on_exit);
  s.stuck_after_s = t->positive("stuck_after_s").value_or(s.stuck_after_s);
  s.density_speed = t->boolean("density_speed").value_or(s.density_speed);
  s.keep_right = t->boolean("keep_right").value_or(s.keep_right);
  return s;
}

OutputSpec read_output(const TomlTable& root) {
  OutputSpec o;
  const std::optional<TomlTable> t = root.subtable("output");
  if (!t) return o;
  t->allow_only({"trajectories", "every", "csv", "sqlite", "time_series"});
  o.trajectories = t->boolean("trajectories").value_or(o.trajectories);
  if (const auto every = t->integer_at_least("every", 1)) o.every = static_cast<std::size_t>(*every);
  o.csv = t->boolean("csv").value_or(o.csv);
  o.sqlite = t->boolean("sqlite").value_or(o.sqlite);
  o.time_series = t->boolean("time_series").value_or(o.time_series);
  return o;
}

std::vector<Segment2> read_walls(const TomlTable& root, const SceneSpec& scene) {
  std::vector<Segment2> walls;
  for (const TomlTable& t : root.table_array("wall")) {
    t.allow_only({"points", "closed"});
    if (scene.source.kind != SourceKind::open)
      t.fail_table("walls belong to open scenes; a model's or navmesh's walls come from its geometry");
    const std::optional<std::vector<Vec2>> points = t.points("points");
    if (!points) t.fail("points", "required: the polyline [[x, y], ...] in metres");
    if (points->size() < 2) t.fail("points", "a wall needs at least 2 points, got " + std::to_string(points->size()));
    const bool closed = t.boolean("closed").value_or(false);
    if (closed && points->size() < 3) t.fail("closed", "a closed wall needs at least 3 points");
    const std::size_t n = points->size(), segments = closed ? n : n - 1;
    for (std::size_t i = 0; i < segments; ++i) {
      const Segment2 s{(*points)[i], (*points)[(i + 1) % n]};
      if (s.a == s.b) t.fail("points", "point " + std::to_string((i + 1) % n + 1) + " repeats the one before it");
      walls.push_back(s);
    }
  }
  return walls;
}

std::string read_name(const TomlTable& t, const std::vector<std::string>& taken, const std::string& fallback) {
  const std::optional<std::string> name = t.text("name");
  if (!name && fallback.empty()) t.fail("name", "required");
  const std::string result = name.value_or(fallback);
  if (result.empty()) t.fail("name", "must not be empty");
  if (std::find(taken.begin(), taken.end(), result) != taken.end()) t.fail("name", "duplicate name \"" + result + "\"");
  return result;
}

std::vector<std::filesystem::path> asset_search_path() {
  std::vector<std::filesystem::path> dirs;
  const char* value = std::getenv("THRONG_ASSET_PATH");
  if (!value) return dirs;
  std::string_view rest(value);
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    if (!dir.empty()) dirs.emplace_back(std::string(dir));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return dirs;
}

std::filesystem::path read_existing_path(const TomlTable& t, std::string_view key) {
  const std::optional<std::string> text = t.text(key);
  if (!text) t.fail(key, "expected a path");
  if (text->empty()) t.fail(key, "must not be empty");
  std::filesystem::path path(*text);
  std::error_code ec;
  if (path.is_relative()) {
    // Relative to the scene file, so that a scene runs from any directory;
    // then in the asset directories (generated models live in the build).
    const std::filesystem::path beside = (t.file().parent_path() / path).lexically_normal();
    if (std::filesystem::is_regular_file(beside, ec)) return beside;
    for (const std::filesystem::path& dir : asset_search_path()) {
      const std::filesystem::path found = (dir / path).lexically_normal();
      if (std::filesystem::is_regular_file(found, ec)) return found;
    }
    t.fail(key, "no such file: " + beside.string() + " (nor in $THRONG_ASSET_PATH)");
  }
  if (!std::filesystem::is_regular_file(path, ec)) t.fail(key, "no such file: " + path.string());
  return path;
}

}  // namespace throng::scenario::detail
