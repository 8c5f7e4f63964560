#pragma once
// A scene file: the TOML a user writes to describe one crowd simulation
// (docs/scene-format.md lists every table and key with its unit and default).
// read_scene turns it into the plain data below, which the runtime consumes;
// everything that can be checked without the navmesh is checked here.

#include "throng/runtime/goal_kind.hpp"
#include "throng/runtime/parameters.hpp"
#include "throng/scenario/bake_config.hpp"
#include "throng/scenario/distribution.hpp"
#include "throng/scenario/regions.hpp"
#include "throng/scenario/render_spec.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace throng::scenario {

// [scene] model = "..." or navmesh = "...", or neither: an open scene whose
// only obstacles are its [[wall]] polylines.
enum class SourceKind { open, model, navmesh };

struct SceneSource {
  SourceKind kind = SourceKind::open;
  std::filesystem::path path;  // resolved against the scene file's folder; empty when open
};

// [simulation]
using runtime::OnExit;
using runtime::StopCondition;
using SimulationSpec = runtime::Parameters;

// [[profile]]: the body and walking behaviour of a kind of agent.
struct ProfileSpec {
  std::string name;
  Distribution radius = constant(0.25);           // [m]   [Limit: > 0]
  Distribution preferred_speed = constant(1.34);  // [m/s] [Limit: > 0]
  // [m/s] [Limit: > 0]; an agent's draw is raised to its preferred speed.
  Distribution max_speed = constant(2.0);
  double max_acceleration = 2.0;  // [m/s²] [Limit: > 0]
  // [deg] [Limit: 0..180) L&D 2004 §4.2: the funnel stops at a cone narrower
  // than this; large passes portal middles, small skims along walls.
  double trajectory_threshold_deg = 5.0;
  double personal_space_m = 0.4;  // [m] [Limit: >= 0] gap kept to others (reactive model)
};

struct ProfileShare {
  std::string profile;
  double weight = 1.0;  // [Limit: > 0] relative; the shares of a spawner need not add up to 1
  friend bool operator==(const ProfileShare&, const ProfileShare&) = default;
};

enum class ReleaseKind { at_time, flow };

// release = { at = t } or { rate = r, from = t0 }
struct Release {
  ReleaseKind kind = ReleaseKind::at_time;
  double time_s = 0;      // [s] [Limit: >= 0] at_time: all at once; flow: the first one
  double rate_per_s = 0;  // [agents/s] [Limit: > 0] flow only, until the spawner's count is out
};

enum class ExitChoice {
  none,      // the route's last goal is the final one
  nearest,   // the exit with the shortest path, among `exits`
  assigned,  // `exit` names it
  random,    // uniformly among `exits`, per agent (seeded)
};

// Where a spawner's agents go: a route of goals, then an exit choice; or, in
// open scenes, a geometric rule per agent.
struct GoalAssignment {
  std::vector<std::string> route;  // goal names, in order; exits only last
  ExitChoice exit = ExitChoice::none;
  std::string assigned_exit;       // ExitChoice::assigned
  std::vector<std::string> exits;  // nearest / random candidates; empty: every exit
  std::optional<RuleGoal> rule;    // instead of route and exit
};

// [[spawner]]
struct SpawnerSpec {
  std::string name;                    // default "spawner_N", N counting from 1
  std::vector<ProfileShare> profiles;  // one share of weight 1 for `profile = "..."`
  SpawnRegion region;
  std::optional<double> z;   // [m] floor height to stand on (multi-level models)
  std::optional<int> level;  // or the floor level, 0 the lowest [Limit: >= 0]
  // Agents to spawn: `count`, or round(density · area), or every grid point
  // or seat when neither is given.
  std::size_t count = 0;
  Release release;
  GoalAssignment goal;
  std::uint32_t group = 0;  // output group; default the spawner's index
  int line = 0;             // of its [[spawner]] header, for the runtime's messages
};

using runtime::GoalKind;

// [[goal]]
struct GoalSpec {
  std::string name;
  GoalKind kind = GoalKind::exit;
  GoalRegion region;
  std::optional<double> z;  // [m] as for spawners
  std::optional<int> level;
  bool reconsider_when_congested = false;  // agents choosing the nearest exit may switch away from this one
  int line = 0;
};

// [output]
struct OutputSpec {
  bool trajectories = true;  // trajectories.bin
  std::size_t every = 1;     // [frames] [Limit: >= 1] trajectory outputs keep every N-th step
  bool csv = false;          // trajectories.csv
  bool sqlite = false;       // trajectories.sqlite (JuPedSim layout)
  bool time_series = true;   // agents remaining and flow per exit, CSV
};

struct SceneSpec {
  std::filesystem::path file;  // the scene file, as given
  std::string name;            // default: the file's stem
  SceneSource source;
  BakeConfig bake;  // the [bake] table (used when the source is a model)
  SimulationSpec simulation;
  std::vector<ProfileSpec> profiles;  // a "default" profile when the file has none
  std::vector<SpawnerSpec> spawners;
  std::vector<GoalSpec> goals;
  OutputSpec output;
  RenderSpec render;  // the [render] table
  std::vector<Segment2> walls;  // open scenes only

  std::size_t agent_count() const;
  const ProfileSpec* find_profile(std::string_view name) const;
  const GoalSpec* find_goal(std::string_view name) const;
};

// Reads and checks a scene file. Throws InputError naming the file, the line
// and the key for: a syntax error, an unknown key or table, a wrong type, a
// value out of range, a bad polygon, an unknown or duplicate name, more agents
// than a region can hold, a missing model, navmesh or seats file.
SceneSpec read_scene(const std::filesystem::path& path);

// The smallest radius an agent of this spawner can draw [m].
double smallest_radius(const SceneSpec& scene, const SpawnerSpec& spawner);

// Why `count` agents cannot start in the spawner's region (packing bound,
// grid or seat capacity, spacing below two radii); empty when they can.
std::string capacity_problem(const SpawnerSpec& spawner, std::size_t count, double radius);

// Checks that need the baked navmesh belong to the runtime, which owns it:
//
//   // Throws InputError(scene.file, "spawner.box: ...", spawner.line) when a
//   // spawn region has no navigable part (or its z/level matches no floor),
//   // a goal region or model object is not on the navigable area, or no spawn
//   // region of a spawner reaches one of its goals.
//   void check_against_navmesh(const SceneSpec& scene, const navmesh::NavMesh& navmesh);

}  // namespace throng::scenario
