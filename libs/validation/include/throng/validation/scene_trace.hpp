#pragma once
// A validation run: a scene stepped to its end in-process with one local
// model and seed, every agent's track kept (positions every step), so that
// a test can measure crossing times, flows and wall clearances.

#include "throng/core/geometry.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/output/trajectory_file.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace throng::validation {

// A scene read and its world prepared once, for every model and seed.
struct PreparedScene {
  scenario::SceneSpec spec;
  std::unique_ptr<scenario::SceneWorld> world;
  std::vector<std::string> exit_names;  // the scene's exits, in scene order
};

// Throws InputError for a missing or bad scene file (or model).
PreparedScene prepare_scene(const std::filesystem::path& file, const std::filesystem::path& cache_dir);

struct AgentTrack {
  std::vector<double> time_s;  // one sample per step while in the crowd
  std::vector<Vec2> position;
  std::vector<Vec2> velocity;
};

struct SceneTrace {
  std::string scene;
  crowd::LocalModel model = crowd::LocalModel::clearpath1;
  std::uint64_t seed = 1;
  double dt = 0.1;
  std::uint64_t steps = 0;
  double end_time_s = 0;
  double evacuation_time_s = -1;  // negative when someone did not get out
  std::size_t spawned = 0, exited = 0, stuck = 0;
  std::size_t collisions = 0, wall_penetrations = 0;
  std::vector<output::TrajectoryAgent> agents;  // by id
  std::vector<AgentTrack> tracks;                 // by id
  std::vector<std::size_t> finished_at_goal;      // per scene goal

  bool all_out() const { return spawned > 0 && exited == spawned; }
};

struct TraceOptions {
  crowd::LocalModel model = crowd::LocalModel::clearpath1;
  std::uint64_t seed = 1;
  std::optional<std::size_t> agents;  // scale the scene's counts
  int threads = 0;                    // 0: the scene's
  // Applied to the scene after the overrides above (a test's variant: other counts, spawners left out).
  std::function<void(scenario::SceneSpec&)> adjust;
};

SceneTrace run_trace(const PreparedScene& scene, const TraceOptions& options);

// When the track first crosses the segment (linear between steps); nullopt
// when it never does.
std::optional<double> crossing_time(const AgentTrack& track, const Segment2& gate);

// Every agent's first crossing of the gate, sorted.
std::vector<double> crossing_times(const SceneTrace& trace, const Segment2& gate);

// Flow through a gate [1/s]: agents between the k-th and the (n−k)-th
// crossing over the time between them (k = 10 % of n, at least 1); 0 when
// fewer than 4 crossed.
double steady_flow(const std::vector<double>& sorted_crossings);

}  // namespace throng::validation
