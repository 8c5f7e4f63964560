#include "throng/scenario/scene_runtime.hpp"

#include "spawn_placement.hpp"

#include <algorithm>

namespace throng::scenario {
namespace {

runtime::ExitRule exit_rule(const SpawnerSpec& spawner, const SceneWorld& world) {
  runtime::ExitRule rule;
  rule.nearest = spawner.goal.exit == ExitChoice::nearest;
  for (std::size_t g = 0; g < world.goals.size(); ++g)
    if (std::find(spawner.goal.exits.begin(), spawner.goal.exits.end(), world.goals[g].name) != spawner.goal.exits.end())
      rule.candidates.push_back(static_cast<std::uint32_t>(g));
  return rule;
}

}  // namespace

SceneRuntime runtime_input(const SceneSpec& scene, const SceneWorld& world) {
  SceneRuntime input;
  input.fields = std::make_shared<runtime::GoalFields>(world);
  runtime::RuntimeSpec& spec = input.spec;
  spec.parameters = scene.simulation;
  spec.agents = detail::place_agents(scene, world, *input.fields);
  for (const SpawnerSpec& s : scene.spawners) spec.spawners.push_back(exit_rule(s, world));
  spec.density_every = std::max<std::size_t>(1, scene.output.every);
  return input;
}

std::unique_ptr<runtime::Simulation> make_simulation(const SceneSpec& scene, const SceneWorld& world,
                                                     runtime::SimulationOptions options) {
  SceneRuntime input = runtime_input(scene, world);
  return std::make_unique<runtime::Simulation>(std::move(input.spec), world, options, std::move(input.fields));
}

}  // namespace throng::scenario
