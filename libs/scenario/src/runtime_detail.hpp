#pragma once
// Shared by the runtime's translation units: what an agent walks to, the
// agents waiting to be released, and the per-goal Dijkstra fields.

#include "throng/crowd/agent_state.hpp"
#include "throng/planning/goal_field.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_world.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace throng::scenario::detail {

// A goal of the scene (goal >= 0, reached inside its area) or a point of a
// rule (goal < 0, reached within the agent's radius).
struct Target {
  Vec2 point = Vec2::Zero();
  std::int32_t goal = -1;
  std::uint32_t cell = planning::no_cell;
};

// An agent placed but not yet in the crowd.
struct PendingAgent {
  double release_s = 0;
  crowd::AgentParams params;
  std::uint32_t spawner = 0;
  std::uint32_t cell = planning::no_cell;
  double min_angle_rad = 0;  // the profile's trajectory threshold
  std::vector<Target> targets;
};

// Radius classes: portals are closed by width, so agents whose radius rounds
// up to the same 5 cm share a field (a field for a slightly larger radius
// only closes portals the agent would barely fit through).
inline constexpr double kRadiusClass = 0.05;  // [m]
double radius_class(double radius);

// Dijkstra fields per (goal, radius class), built on first use.
class GoalFields {
 public:
  explicit GoalFields(const SceneWorld& world) : world_(world) {}
  // Thread-safe; the field stays valid for the lifetime of this object.
  const planning::GoalField& get(std::int32_t goal, double radius);
  std::size_t size() const { return fields_.size(); }

 private:
  const SceneWorld& world_;
  std::mutex mutex_;
  std::map<std::pair<std::int32_t, std::int64_t>, std::unique_ptr<planning::GoalField>> fields_;
};

// Every agent the scene will release, in release order (time, then spawner,
// then index). Throws InputError (scene file, spawner line, region key) when
// a spawner's agents find no navigable room or cannot reach their goals.
std::vector<PendingAgent> place_agents(const SceneSpec& scene, const SceneWorld& world, GoalFields& fields);

}  // namespace throng::scenario::detail
