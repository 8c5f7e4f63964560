// [[goal]] tables: exits and waypoints.
#include "scene_reading.hpp"

namespace throng::scenario::detail {

namespace {

GoalRegion read_goal_region(const TomlTable& t, const SceneSpec& scene) {
  int given = 0;
  for (std::string_view key : {"box", "polygon", "object"}) given += t.has(key) ? 1 : 0;
  if (given != 1) t.fail_table("give exactly one region: box, polygon or object");
  if (t.has("box")) return read_box(t, "box");
  if (t.has("polygon")) return read_polygon(t, "polygon");
  if (scene.source.kind == SourceKind::open) t.fail("object", "an open scene has no model objects");
  const std::optional<std::string> object = t.text("object");
  if (object->empty()) t.fail("object", "must not be empty");
  return ModelObject{*object};
}

}  // namespace

std::vector<GoalSpec> read_goals(const TomlTable& root, const SceneSpec& scene) {
  std::vector<GoalSpec> goals;
  std::vector<std::string> names;
  for (const TomlTable& t : root.table_array("goal")) {
    t.allow_only({"name", "kind", "box", "polygon", "object", "z", "level", "reconsider_when_congested"});
    GoalSpec g;
    g.name = read_name(t, names);
    // A spawner's `exit` takes a goal name or one of these words.
    if (g.name == "nearest" || g.name == "random") t.fail("name", "\"" + g.name + "\" is reserved");
    g.kind = read_choice(t, "kind", {{"exit", GoalKind::exit}, {"waypoint", GoalKind::waypoint}}, g.kind);
    g.region = read_goal_region(t, scene);
    read_floor(t, g.z, g.level);
    g.reconsider_when_congested = t.boolean("reconsider_when_congested").value_or(false);
    if (g.reconsider_when_congested && g.kind != GoalKind::exit)
      t.fail("reconsider_when_congested", "only exits are reconsidered");
    g.line = t.line();
    names.push_back(g.name);
    goals.push_back(std::move(g));
  }
  return goals;
}

}  // namespace throng::scenario::detail
