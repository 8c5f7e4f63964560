#include "throng/scenario/scene_overrides.hpp"

#include "throng/core/error.hpp"

#include <algorithm>
#include <numeric>

namespace throng::scenario {

namespace {

// Scales the counts to add up to `total` exactly: each gets the floor of its
// share, and the largest remainders (ties: file order) one more.
std::vector<std::size_t> scaled_counts(const std::vector<SpawnerSpec>& spawners, std::size_t total) {
  const std::size_t before = std::accumulate(spawners.begin(), spawners.end(), std::size_t{0},
                                             [](std::size_t n, const SpawnerSpec& s) { return n + s.count; });
  std::vector<std::size_t> counts(spawners.size());
  std::vector<std::pair<double, std::size_t>> remainders;  // (−remainder, index): sorted, largest first
  std::size_t assigned = 0;
  for (std::size_t i = 0; i < spawners.size(); ++i) {
    const double exact =
        static_cast<double>(spawners[i].count) * static_cast<double>(total) / static_cast<double>(before);
    counts[i] = static_cast<std::size_t>(exact);
    assigned += counts[i];
    remainders.emplace_back(-(exact - static_cast<double>(counts[i])), i);
  }
  std::sort(remainders.begin(), remainders.end());
  for (std::size_t k = 0; assigned < total && k < remainders.size(); ++k, ++assigned) ++counts[remainders[k].second];
  return counts;
}

}  // namespace

void apply_overrides(SceneSpec& scene, const SceneOverrides& overrides) {
  if (overrides.threads) {
    if (*overrides.threads < 0) throw InputError("--threads: must be >= 0, got " + std::to_string(*overrides.threads));
    scene.simulation.threads = *overrides.threads;
  }
  if (overrides.seed) scene.simulation.seed = *overrides.seed;
  if (overrides.local_model) scene.simulation.local_model = *overrides.local_model;
  if (overrides.max_steps) scene.simulation.max_steps = *overrides.max_steps;
  if (!overrides.agents) return;
  if (*overrides.agents == 0) throw InputError("--agents: must be >= 1");
  if (scene.agent_count() == 0) throw InputError(scene.file, "--agents: the scene's spawners have no agents to scale");
  const std::vector<std::size_t> counts = scaled_counts(scene.spawners, *overrides.agents);
  for (std::size_t i = 0; i < scene.spawners.size(); ++i) {
    const SpawnerSpec& s = scene.spawners[i];
    if (const std::string problem = capacity_problem(s, counts[i], smallest_radius(scene, s)); !problem.empty())
      throw InputError(scene.file,
                       "--agents " + std::to_string(*overrides.agents) + ": spawner \"" + s.name + "\": " + problem,
                       s.line);
  }
  for (std::size_t i = 0; i < scene.spawners.size(); ++i) scene.spawners[i].count = counts[i];
}

}  // namespace throng::scenario
