#pragma once
// Where each agent of a scene starts, who it is and where it goes.

#include "throng/runtime/goal_fields.hpp"
#include "throng/runtime/runtime_spec.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_world.hpp"

#include <vector>

namespace throng::scenario::detail {

using runtime::AgentToRelease;
using runtime::GoalFields;
using runtime::radius_class;
using runtime::Target;

// Every agent the scene will release, in release order (time, then spawner,
// then index). Throws InputError (scene file, spawner line, region key) when
// a spawner's agents find no navigable room or cannot reach their goals.
std::vector<AgentToRelease> place_agents(const SceneSpec& scene, const SceneWorld& world, GoalFields& fields);

}  // namespace throng::scenario::detail
