// [[spawner]] tables: who starts where, when, and where they go.
#include "scene_reading.hpp"

#include "throng/scenario/seats_file.hpp"

#include <algorithm>
#include <cmath>

namespace throng::scenario::detail {

namespace {

constexpr std::string_view kRegionKeys[] = {"box", "polygon", "seats", "grid", "circle"};

std::string known_names(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list.empty() ? "none" : list;
}

GridRegion read_grid(const TomlTable& t) {
  const TomlTable g = *t.subtable("grid");
  g.allow_only({"origin", "centre", "columns", "rows", "spacing"});
  GridRegion grid;
  const std::optional<std::int64_t> columns = g.integer_at_least("columns", 1), rows = g.integer_at_least("rows", 1);
  if (!columns) g.fail("columns", "required");
  if (!rows) g.fail("rows", "required");
  constexpr std::int64_t kMostPlaces = 100'000'000;
  if (*columns > kMostPlaces || *rows > kMostPlaces || *columns * *rows > kMostPlaces)
    g.fail("columns", "columns × rows must be <= 100,000,000");
  grid.columns = static_cast<std::size_t>(*columns);
  grid.rows = static_cast<std::size_t>(*rows);
  const std::optional<double> spacing = g.positive("spacing");
  if (!spacing) g.fail("spacing", "required: the distance between neighbouring agents in metres");
  grid.spacing = *spacing;
  if (g.has("origin") == g.has("centre")) g.fail("origin", "give origin (the first agent) or centre, one of them");
  if (g.has("origin")) {
    grid.origin = *g.point("origin");
  } else {
    const Vec2 half_extent =
        grid.spacing / 2 * Vec2(static_cast<double>(grid.columns - 1), static_cast<double>(grid.rows - 1));
    grid.origin = *g.point("centre") - half_extent;
  }
  return grid;
}

CircleRegion read_circle(const TomlTable& t) {
  const TomlTable c = *t.subtable("circle");
  c.allow_only({"centre", "radius"});
  CircleRegion circle;
  circle.centre = c.point("centre").value_or(circle.centre);
  const std::optional<double> radius = c.positive("radius");
  if (!radius) c.fail("radius", "required [m]");
  circle.radius = *radius;
  return circle;
}

std::string_view read_region(const TomlTable& t, SpawnerSpec& s) {
  std::string_view key;
  for (std::string_view k : kRegionKeys) {
    if (!t.has(k)) continue;
    if (!key.empty()) t.fail(k, "give one region: " + std::string(key) + " is given already");
    key = k;
  }
  if (key.empty()) t.fail_table("a region is required: box, polygon, seats, grid or circle");
  if (key == "box") s.region = read_box(t, key);
  if (key == "polygon") s.region = read_polygon(t, key);
  if (key == "seats") {
    SeatsRegion seats;
    seats.file = read_existing_path(t, key);
    seats.positions = read_seats(seats.file);
    s.region = std::move(seats);
  }
  if (key == "grid") s.region = read_grid(t);
  if (key == "circle") s.region = read_circle(t);
  return key;
}

// The count, and the key to blame when the region cannot hold it.
std::string_view read_count(const TomlTable& t, SpawnerSpec& s, std::string_view region_key) {
  const std::optional<std::int64_t> count = t.integer_at_least("count", 1);
  if (count && *count > 100'000'000) t.fail("count", "must be <= 100,000,000");
  const bool area_region = std::holds_alternative<BoxRegion>(s.region) || std::holds_alternative<Polygon2>(s.region);
  if (t.has("density") && !area_region) t.fail("density", "only box and polygon regions take a density");
  if (area_region) {
    if (t.has("count") == t.has("density")) t.fail("count", "give count or density (agents/m²), one of them");
    if (count) {
      s.count = static_cast<std::size_t>(*count);
      return "count";
    }
    const double density = *t.positive("density");
    const double region_area = std::holds_alternative<BoxRegion>(s.region) ? area(std::get<BoxRegion>(s.region))
                                                                           : std::get<Polygon2>(s.region).area();
    const double agents = std::round(density * region_area);
    if (agents < 1) t.fail("density", "gives no agent on " + format_measure(region_area) + " m²");
    if (agents > 1e8) t.fail("density", "gives more than 100,000,000 agents");
    s.count = static_cast<std::size_t>(agents);
    return "density";
  }
  if (const auto* grid = std::get_if<GridRegion>(&s.region)) {
    s.count = count ? static_cast<std::size_t>(*count) : grid->capacity();
  } else if (const auto* seats = std::get_if<SeatsRegion>(&s.region)) {
    s.count = count ? static_cast<std::size_t>(*count) : seats->positions.size();
  } else {
    if (!count) t.fail("count", "required for a circle");
    s.count = static_cast<std::size_t>(*count);
  }
  return count ? std::string_view("count") : region_key;
}

std::vector<ProfileShare> read_profile_shares(const TomlTable& t, const SceneSpec& scene) {
  std::vector<std::string> known;
  for (const ProfileSpec& p : scene.profiles) known.push_back(p.name);
  auto check = [&](const TomlTable& table, std::string_view key, const std::string& name) {
    if (!scene.find_profile(name))
      table.fail(key, "unknown profile \"" + name + "\" (known: " + known_names(known) + ")");
  };
  if (t.has("profile") && t.has("profiles")) t.fail("profiles", "give profile or profiles, not both");
  if (const auto mix = t.subtable("profiles")) {
    std::vector<ProfileShare> shares;
    for (const auto& [key, node] : mix->table()) {
      const std::string name(key.str());
      check(*mix, name, name);
      shares.push_back({name, *mix->positive(name)});
    }
    if (shares.empty()) t.fail("profiles", "needs at least one profile = weight");
    return shares;
  }
  const std::string name = t.text("profile").value_or("default");
  if (!t.has("profile") && !scene.find_profile(name))
    t.fail("profile", "required: the scene has no profile named \"default\"");
  check(t, "profile", name);
  return {{name, 1.0}};
}

Release read_release(const TomlTable& t) {
  Release r;
  const std::optional<TomlTable> table = t.subtable("release");
  if (!table) return r;
  table->allow_only({"at", "rate", "from"});
  if (table->has("at") && (table->has("rate") || table->has("from")))
    table->fail("at", "give at (all at once) or rate and from (a flow), not both");
  if (table->has("from") && !table->has("rate")) table->fail("rate", "required with from [agents/s]");
  if (table->has("rate")) {
    r.kind = ReleaseKind::flow;
    r.rate_per_s = *table->positive("rate");
    r.time_s = table->positive("from", false).value_or(0);
  } else {
    r.time_s = table->positive("at", false).value_or(0);
  }
  return r;
}

RuleGoal read_rule(const TomlTable& t) {
  const TomlTable r = *t.subtable("rule");
  r.allow_only({"kind", "centre", "axis", "legs", "box", "min_distance"});
  RuleGoal rule;
  if (!r.has("kind")) r.fail("kind", "required: \"antipode\", \"mirror\" or \"random\"");
  rule.rule = read_choice(
      r, "kind", {{"antipode", GoalRule::antipode}, {"mirror", GoalRule::mirror}, {"random", GoalRule::random}},
      rule.rule);
  const bool random = rule.rule == GoalRule::random;
  for (std::string_view key : {"box", "min_distance"})
    if (r.has(key) && !random) r.fail(key, "only a random goal has " + std::string(key));
  for (std::string_view key : {"centre", "legs"})
    if (r.has(key) && random) r.fail(key, "a random goal has no " + std::string(key));
  if (r.has("box")) rule.area = read_box(r, "box");
  if (const auto d = r.positive("min_distance", false)) rule.min_distance = *d;
  rule.centre = r.point("centre").value_or(rule.centre);
  if (r.has("axis") && rule.rule != GoalRule::mirror) r.fail("axis", "only a mirror has an axis");
  rule.axis = read_choice(r, "axis", {{"x", MirrorAxis::x}, {"y", MirrorAxis::y}}, rule.axis);
  if (const auto legs = r.integer_at_least("legs", 1)) {
    if (*legs > 1000) r.fail("legs", "must be <= 1000");
    rule.legs = static_cast<int>(*legs);
  }
  return rule;
}

const GoalSpec& known_goal(const TomlTable& t, std::string_view key, const SceneSpec& scene, const std::string& name) {
  if (const GoalSpec* g = scene.find_goal(name)) return *g;
  std::vector<std::string> known;
  for (const GoalSpec& g : scene.goals) known.push_back(g.name);
  t.fail(key, "unknown goal \"" + name + "\" (known: " + known_names(known) + ")");
}

GoalAssignment read_goal_assignment(const TomlTable& t, const SceneSpec& scene) {
  GoalAssignment a;
  if (t.has("rule")) {
    for (std::string_view key : {"route", "exit", "exits"})
      if (t.has(key)) t.fail(key, "give rule, or route and exit, not both");
    a.rule = read_rule(t);
    return a;
  }
  const bool has_exit_goal =
      std::any_of(scene.goals.begin(), scene.goals.end(), [](const GoalSpec& g) { return g.kind == GoalKind::exit; });
  if (const auto route = t.texts("route")) {
    if (route->empty()) t.fail("route", "needs at least one goal");
    for (std::size_t i = 0; i < route->size(); ++i) {
      const GoalSpec& g = known_goal(t, "route", scene, (*route)[i]);
      if (g.kind == GoalKind::exit && i + 1 < route->size())
        t.fail("route", "exit \"" + g.name + "\" can only be the route's last goal");
    }
    a.route = *route;
  }
  const bool route_exits = !a.route.empty() && scene.find_goal(a.route.back())->kind == GoalKind::exit;
  if (const auto exit = t.text("exit")) {
    if (route_exits) t.fail("exit", "the route already ends at exit \"" + a.route.back() + "\"");
    if (*exit == "nearest" || *exit == "random") {
      a.exit = *exit == "nearest" ? ExitChoice::nearest : ExitChoice::random;
      if (!has_exit_goal && !t.has("exits")) t.fail("exit", "the scene has no goal of kind \"exit\"");
    } else {
      if (known_goal(t, "exit", scene, *exit).kind != GoalKind::exit)
        t.fail("exit", "goal \"" + *exit + "\" is a waypoint, not an exit");
      a.exit = ExitChoice::assigned;
      a.assigned_exit = *exit;
    }
  } else if (a.route.empty()) {
    if (!has_exit_goal) t.fail_table("no goal: give route, exit or rule (the scene has no exit)");
    a.exit = ExitChoice::nearest;  // an evacuation's usual choice
  }
  if (const auto exits = t.texts("exits")) {
    if (a.exit != ExitChoice::nearest && a.exit != ExitChoice::random)
      t.fail("exits", "candidates need exit = \"nearest\" or \"random\"");
    if (exits->empty()) t.fail("exits", "needs at least one exit");
    for (std::size_t i = 0; i < exits->size(); ++i) {
      const std::string& name = (*exits)[i];
      if (known_goal(t, "exits", scene, name).kind != GoalKind::exit)
        t.fail("exits", "goal \"" + name + "\" is a waypoint, not an exit");
      if (std::find(exits->begin(), exits->begin() + static_cast<std::ptrdiff_t>(i), name) !=
          exits->begin() + static_cast<std::ptrdiff_t>(i))
        t.fail("exits", "\"" + name + "\" is listed twice");
    }
    a.exits = *exits;
  }
  return a;
}

SpawnerSpec read_spawner(const TomlTable& t, const SceneSpec& scene, std::size_t index,
                         const std::vector<std::string>& taken) {
  t.allow_only({"name", "profile", "profiles", "box", "polygon", "seats", "grid", "circle", "z", "level", "count",
                "density", "release", "route", "exit", "exits", "rule", "group"});
  SpawnerSpec s;
  s.name = read_name(t, taken, "spawner_" + std::to_string(index + 1));
  s.line = t.line();
  s.profiles = read_profile_shares(t, scene);
  const std::string_view region_key = read_region(t, s);
  read_floor(t, s.z, s.level);
  const std::string_view count_key = read_count(t, s, region_key);
  s.release = read_release(t);
  s.goal = read_goal_assignment(t, scene);
  s.group = static_cast<std::uint32_t>(index);
  if (const auto group = t.integer_at_least("group", 0)) {
    if (*group > 0xffffffffLL) t.fail("group", "must be < 2^32");
    s.group = static_cast<std::uint32_t>(*group);
  }
  // The profiles are read, so the region's capacity can be checked.
  if (const std::string problem = capacity_problem(s, s.count, smallest_radius(scene, s)); !problem.empty())
    t.fail(count_key, problem);
  return s;
}

}  // namespace

std::vector<SpawnerSpec> read_spawners(const TomlTable& root, const SceneSpec& scene) {
  std::vector<SpawnerSpec> spawners;
  std::vector<std::string> names;
  for (const TomlTable& t : root.table_array("spawner")) {
    spawners.push_back(read_spawner(t, scene, spawners.size(), names));
    names.push_back(spawners.back().name);
  }
  return spawners;
}

}  // namespace throng::scenario::detail
