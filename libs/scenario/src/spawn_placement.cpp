// Where each agent of a scene starts, who it is and where it goes: drawn
// once, before the run, from the scene's seed (each spawner its own stream).
#include "spawn_placement.hpp"

#include "throng/core/error.hpp"
#include "throng/core/rng.hpp"
#include "throng/crowd/walls.hpp"
#include "throng/planning/hierarchical_astar.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace throng::scenario::detail {

namespace {

// [m] at the start, more than ClearPath's comfort margin (0.05 m): nobody starts
// inside it, where the local model lets them only stand or part.
constexpr double kSpawnGap = 0.06;      // between bodies
constexpr double kSpawnWallGap = 0.1;   // to walls
constexpr std::uint64_t kSpawnerStream = 0x5350'0000'0000ull;
constexpr std::uint64_t kDestinationStream = 0x4445'0000'0000ull;
constexpr int kDestinationDraws = 500;

std::string region_key(const SpawnRegion& region) {
  switch (region.index()) {
    case 0: return "spawner.box";
    case 1: return "spawner.polygon";
    case 2: return "spawner.seats";
    case 3: return "spawner.grid";
    default: return "spawner.circle";
  }
}

// Agents already placed, hashed by 1 m cells, to keep new ones apart.
class PlacedAgents {
 public:
  bool free(const Vec2& p, double radius) const {
    const auto [cx, cy] = cell_of(p);
    for (std::int64_t y = cy - 1; y <= cy + 1; ++y)
      for (std::int64_t x = cx - 1; x <= cx + 1; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const auto& [q, r] : it->second)
          if ((q - p).norm() < r + radius + kSpawnGap) return false;
      }
    return true;
  }
  void add(const Vec2& p, double radius) {
    const auto [cx, cy] = cell_of(p);
    cells_[key(cx, cy)].emplace_back(p, radius);
  }

 private:
  static constexpr double kCell = 1.0;  // [m] >= two radii plus the gap for the usual radii
  static std::pair<std::int64_t, std::int64_t> cell_of(const Vec2& p) {
    return {static_cast<std::int64_t>(std::floor(p.x() / kCell)), static_cast<std::int64_t>(std::floor(p.y() / kCell))};
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y & 0xffffffff);
  }
  std::unordered_map<std::uint64_t, std::vector<std::pair<Vec2, double>>> cells_;
};

struct Placement {
  const SceneSpec& scene;
  const SceneWorld& world;
  GoalFields& fields;
  crowd::WallIndex walls;
  PlacedAgents placed;
  std::vector<std::uint32_t> near;

  std::uint32_t cell_at(const Vec2& p) const {
    return world.open() ? planning::kNoCell : world.locator->locate(Vec3(p.x(), p.y(), world.floor_z));
  }
  // A body of `radius` at p keeps kSpawnWallGap from every wall (near()
  // lists exactly the walls within that reach). `scratch` is the caller's.
  bool clear_of_walls(const Vec2& p, double radius, std::vector<std::uint32_t>& scratch) const {
    scratch.clear();
    walls.near(p, radius + kSpawnWallGap, scratch);
    return scratch.empty();
  }
  [[noreturn]] void fail(const SpawnerSpec& s, const std::string& why) const {
    throw InputError(scene.file, region_key(s.region) + ": spawner \"" + s.name + "\" " + why, s.line);
  }

  const ProfileSpec& draw_profile(const SpawnerSpec& s, Rng& rng) const {
    double total = 0;
    for (const ProfileShare& share : s.profiles) total += share.weight;
    double pick = rng.uniform(0, total);
    for (const ProfileShare& share : s.profiles) {
      if (pick < share.weight) return *scene.find_profile(share.profile);
      pick -= share.weight;
    }
    return *scene.find_profile(s.profiles.back().profile);
  }

  // Random points of a box or polygon region, on the navigable area, apart.
  std::vector<Vec2> scatter(const SpawnerSpec& s, const std::vector<double>& radii, Rng& rng, bool keep_apart) {
    const Polygon2 area = std::holds_alternative<BoxRegion>(s.region) ? box_polygon(std::get<BoxRegion>(s.region))
                                                                       : std::get<Polygon2>(s.region);
    const Aabb2 box = area.bounds();
    std::vector<Vec2> out;
    std::size_t navigable = 0;
    const std::size_t attempts = 200 * radii.size() + 2000;
    for (std::size_t attempt = 0; attempt < attempts && out.size() < radii.size(); ++attempt) {
      const Vec2 p(rng.uniform(box.min.x(), box.max.x()), rng.uniform(box.min.y(), box.max.y()));
      if (!in_area(area, p)) continue;
      if (!world.open() && cell_at(p) == planning::kNoCell) continue;
      ++navigable;
      const double r = radii[out.size()];
      if (!clear_of_walls(p, r, near) || (keep_apart && !placed.free(p, r))) continue;
      if (keep_apart) placed.add(p, r);
      out.push_back(p);
    }
    if (navigable == 0) fail(s, "has no part on the navigable area");
    if (out.size() < radii.size())
      fail(s, "has room for only " + std::to_string(out.size()) + " of its " + std::to_string(radii.size()) +
                  " agents on the navigable area (region too small or too cluttered)");
    return out;
  }

  std::vector<Vec2> given_positions(const SpawnerSpec& s) {
    std::vector<Vec2> out;
    if (const auto* seats = std::get_if<SeatsRegion>(&s.region))
      for (const Vec3& p : seats->positions) out.emplace_back(p.x(), p.y());
    if (const auto* grid = std::get_if<GridRegion>(&s.region)) out = grid_positions(*grid);
    if (const auto* circle = std::get_if<CircleRegion>(&s.region)) out = circle_positions(*circle, s.count);
    out.resize(std::min(out.size(), s.count));
    if (!world.open())
      for (std::size_t i = 0; i < out.size(); ++i)
        if (cell_at(out[i]) == planning::kNoCell)
          fail(s, "places agent " + std::to_string(i) + " at (" + std::to_string(out[i].x()) + ", " +
                      std::to_string(out[i].y()) + "), which is not on the navigable area");
    return out;
  }

  Target goal_target(std::int32_t goal) const {
    const GoalSite& site = world.goals[static_cast<std::size_t>(goal)];
    return {site.target, goal, site.cell};
  }
  std::int32_t goal_index(const std::string& name) const {
    for (std::size_t g = 0; g < world.goals.size(); ++g)
      if (world.goals[g].name == name) return static_cast<std::int32_t>(g);
    return -1;
  }
  double distance(std::int32_t goal, const Vec2& from, std::uint32_t cell, double radius) {
    if (world.open()) return (goal_target(goal).point - from).norm();
    return fields.get(goal, radius).distance_from(from, cell);
  }

  // The scene goals of a route and exit choice (not rules).
  std::vector<Target> route_targets(const SpawnerSpec& s, const Vec2& start, std::uint32_t cell, double radius,
                                    Rng& rng) {
    std::vector<Target> targets;
    Vec2 from = start;
    std::uint32_t from_cell = cell;
    for (const std::string& name : s.goal.route) {
      targets.push_back(goal_target(goal_index(name)));
      from = targets.back().point;
      from_cell = targets.back().cell;
    }
    std::vector<std::int32_t> candidates;
    if (s.goal.exits.empty()) {
      for (std::size_t g = 0; g < world.goals.size(); ++g)
        if (world.goals[g].kind == GoalKind::exit) candidates.push_back(static_cast<std::int32_t>(g));
    } else {
      for (const std::string& name : s.goal.exits) candidates.push_back(goal_index(name));
    }
    switch (s.goal.exit) {
      case ExitChoice::none: break;
      case ExitChoice::assigned: targets.push_back(goal_target(goal_index(s.goal.assigned_exit))); break;
      case ExitChoice::random:
        targets.push_back(goal_target(candidates[static_cast<std::size_t>(rng.below(candidates.size()))]));
        break;
      case ExitChoice::nearest: {
        std::int32_t best = -1;
        double best_distance = INFINITY;
        for (const std::int32_t g : candidates) {
          const double d = distance(g, from, from_cell, radius);
          if (d < best_distance) best_distance = d, best = g;
        }
        if (best < 0) fail(s, "reaches none of its exits from (" + std::to_string(from.x()) + ", " +
                                  std::to_string(from.y()) + ") for agents of radius " + std::to_string(radius));
        targets.push_back(goal_target(best));
        break;
      }
    }
    return targets;
  }

  void check_reachable(const SpawnerSpec& s, const AgentToRelease& a) {
    if (world.open()) return;
    Vec2 from = a.params.position;
    std::uint32_t cell = a.cell;
    for (const Target& t : a.targets) {
      if (t.goal >= 0 && !std::isfinite(fields.get(t.goal, a.params.radius).distance_from(from, cell)))
        fail(s, "cannot reach goal \"" + world.goals[static_cast<std::size_t>(t.goal)].name + "\" from (" +
                    std::to_string(from.x()) + ", " + std::to_string(from.y()) + ") for agents of radius " +
                    std::to_string(a.params.radius));
      from = t.point;
      cell = t.cell;
    }
  }
};

// Per-agent destinations (random rule): drawn in parallel, each agent from
// its own stream, until one is navigable, far enough and reachable.
void draw_destinations(Placement& place, const SpawnerSpec& s, std::size_t spawner_index,
                       std::vector<AgentToRelease>& agents, std::size_t first) {
  const RuleGoal& rule = *s.goal.rule;
  Aabb2 box;
  if (rule.area) {
    box.add(rule.area->min);
    box.add(rule.area->max);
  } else if (const auto* b = std::get_if<BoxRegion>(&s.region)) {
    box.add(b->min);
    box.add(b->max);
  } else if (const auto* p = std::get_if<Polygon2>(&s.region)) {
    box = p->bounds();
  } else {
    box = place.world.bounds;
  }
  tbb::enumerable_thread_specific<planning::HierarchicalPlanner> planners(
      [&] { return planning::HierarchicalPlanner(*place.world.navmesh); });
  std::vector<char> failed(agents.size() - first, 0);
  tbb::parallel_for(std::size_t{first}, agents.size(), [&](std::size_t i) {
    AgentToRelease& a = agents[i];
    std::vector<std::uint32_t> near;  // this task's scratch: the placement's own is not shared
    Rng rng(place.scene.simulation.seed, kDestinationStream + (spawner_index << 24) + (i - first));
    planning::HierarchicalPlanner& planner = planners.local();
    for (int draw = 0; draw < kDestinationDraws; ++draw) {
      const Vec2 p(rng.uniform(box.min.x(), box.max.x()), rng.uniform(box.min.y(), box.max.y()));
      if ((p - a.params.position).norm() < rule.min_distance) continue;
      const std::uint32_t cell = place.cell_at(p);
      // Walked up to within the radius: the point must keep the body clear of walls.
      if (cell == planning::kNoCell || !place.clear_of_walls(p, a.params.radius, near)) continue;
      const planning::PathResult path =
          planner.find_path({a.params.position, p, a.cell, cell, radius_class(a.params.radius)});
      if (!path.found) continue;
      a.targets = {Target{p, -1, cell}};
      return;
    }
    failed[i - first] = 1;
  });
  if (std::find(failed.begin(), failed.end(), 1) != failed.end())
    place.fail(s, "found no reachable destination " + std::to_string(rule.min_distance) +
                      " m away for some agents in " + std::to_string(kDestinationDraws) + " draws");
}

}  // namespace

std::vector<AgentToRelease> place_agents(const SceneSpec& scene, const SceneWorld& world, GoalFields& fields) {
  Placement place{scene, world, fields, crowd::WallIndex(world.walls), {}, {}};
  std::vector<AgentToRelease> agents;
  agents.reserve(scene.agent_count());
  for (std::size_t k = 0; k < scene.spawners.size(); ++k) {
    const SpawnerSpec& s = scene.spawners[k];
    Rng rng(scene.simulation.seed, kSpawnerStream + k);
    const std::size_t first = agents.size();
    std::vector<const ProfileSpec*> profiles(s.count);
    std::vector<double> radii(s.count);
    for (std::size_t i = 0; i < s.count; ++i) {
      profiles[i] = &place.draw_profile(s, rng);
      radii[i] = sample(profiles[i]->radius, rng);
    }
    const bool scattered = std::holds_alternative<BoxRegion>(s.region) || std::holds_alternative<Polygon2>(s.region);
    // Agents released together must not overlap; a flow's agents only need
    // room when their turn comes (the runtime waits for it).
    const bool together = s.release.kind == ReleaseKind::at_time;
    const std::vector<Vec2> positions = scattered ? place.scatter(s, radii, rng, together) : place.given_positions(s);
    for (std::size_t i = 0; i < s.count; ++i) {
      const ProfileSpec& profile = *profiles[i];
      AgentToRelease a;
      a.spawner = static_cast<std::uint32_t>(k);
      a.release_s = s.release.kind == ReleaseKind::at_time
                        ? s.release.time_s
                        : s.release.time_s + static_cast<double>(i) / s.release.rate_per_s;
      a.params.position = positions[i];
      a.params.radius = radii[i];
      a.params.preferred_speed = sample(profile.preferred_speed, rng);
      a.params.max_speed = std::max(a.params.preferred_speed, sample(profile.max_speed, rng));
      a.params.max_acceleration = profile.max_acceleration;
      a.params.group = s.group;
      a.min_angle_rad = profile.trajectory_threshold_deg * std::numbers::pi / 180;
      a.cell = place.cell_at(positions[i]);
      if (s.goal.rule && s.goal.rule->rule != GoalRule::random) {
        for (const Vec2& p : rule_waypoints(*s.goal.rule, positions[i])) a.targets.push_back({p, -1, place.cell_at(p)});
        if (!world.open())
          for (const Target& t : a.targets)
            if (t.cell == planning::kNoCell) place.fail(s, "has a rule goal off the navigable area");
      } else if (!s.goal.rule) {
        a.targets = place.route_targets(s, positions[i], a.cell, a.params.radius, rng);
        place.check_reachable(s, a);
      }
      agents.push_back(std::move(a));
    }
    if (s.goal.rule && s.goal.rule->rule == GoalRule::random) {
      if (world.open()) place.fail(s, "has a random goal, which needs a model or navmesh");
      draw_destinations(place, s, k, agents, first);
    }
  }
  std::stable_sort(agents.begin(), agents.end(),
                   [](const AgentToRelease& a, const AgentToRelease& b) { return a.release_s < b.release_s; });
  return agents;
}

}  // namespace throng::scenario::detail
