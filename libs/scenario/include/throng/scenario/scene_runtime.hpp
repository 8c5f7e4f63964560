#pragma once
// A scene as the runtime takes it: the agents placed, their routes and exit
// rules, and the [simulation] parameters, over the scene's prepared world.

#include "throng/runtime/goal_fields.hpp"
#include "throng/runtime/runtime_spec.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_world.hpp"

#include <memory>

namespace throng::scenario {

struct SceneRuntime {
  runtime::RuntimeSpec spec;
  std::shared_ptr<runtime::GoalFields> fields;  // built while checking that every agent can reach its goals
};

// Places every agent the scene spawns (positions, profiles, goals) and
// checks that each can reach its goals. Throws InputError naming the scene
// file's line and key when a spawn region has no navigable room for its
// agents or a goal cannot be reached from it.
SceneRuntime runtime_input(const SceneSpec& scene, const SceneWorld& world);

// The scene's simulation over `world`, which must outlive it.
std::unique_ptr<runtime::Simulation> make_simulation(const SceneSpec& scene, const SceneWorld& world,
                                                     runtime::SimulationOptions options = {});

}  // namespace throng::scenario
