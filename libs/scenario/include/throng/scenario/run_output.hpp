#pragma once
// A run directory: what `throng run` leaves behind.
//   summary.json            counts, times, collisions, per-exit counts, scene and seed
//   trajectories.bin        every recorded frame (trajectory_file.hpp); --csv, --sqlite add
//   trajectories.csv / trajectories.sqlite
//   agents_over_time.csv    per simulated second: spawned, exited, stuck, remaining
//   exit_flow.csv           per simulated second and exit: agents through [1/s]

#include "throng/scenario/simulation.hpp"
#include "throng/scenario/trajectory_export.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace throng::scenario {

struct RunOutputOptions {
  std::filesystem::path dir;
  bool trajectories = true;
  bool csv = false;
  bool sqlite = false;
  bool time_series = true;
  std::size_t every = 1;  // [steps] between recorded frames [Limit: >= 1]
};

// The walkable area of a world as polygons with holes: the loops of the
// navmesh's wall edges (open scenes: the box around walls and agents).
WalkableArea walkable_area(const SceneWorld& world, const crowd::AgentState& agents);

class RunRecorder {
 public:
  // Creates the directory and the writers and records the first frame.
  // Throws InputError when the directory cannot be created or written.
  RunRecorder(const Simulation& simulation, RunOutputOptions options);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  void record(const StepReport& report);
  // Writes the footers and summary.json; returns the summary as JSON text.
  std::string finish(double wall_time_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throng::scenario
