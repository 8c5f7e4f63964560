#pragma once
// Command-line values that replace a scene file's: `throng run` --threads,
// --seed, --model, --max-steps, --agents.

#include "throng/crowd/avoidance.hpp"
#include "throng/scenario/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace throng::scenario {

struct SceneOverrides {
  std::optional<int> threads;  // [Limit: >= 0] 0: every core
  std::optional<std::uint64_t> seed;
  std::optional<crowd::LocalModel> local_model;
  std::optional<std::uint64_t> max_steps;
  // Total agents: every spawner's count is scaled by agents / agent_count(),
  // rounded so that the counts add up to exactly this. [Limit: >= 1]
  std::optional<std::size_t> agents;
};

// Throws InputError for a negative thread count, a scene without agents to
// scale, or a scaled count that its region cannot hold (naming the spawner's
// file and line).
void apply_overrides(SceneSpec& scene, const SceneOverrides& overrides);

}  // namespace throng::scenario
