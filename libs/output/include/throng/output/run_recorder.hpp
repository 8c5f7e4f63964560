#pragma once
// A run directory: what `throng run` leaves behind, written by an observer
// of the simulation as it steps.
//   summary.json            counts, times, collisions, per-exit counts, scene and seed
//   trajectories.bin        every recorded frame (trajectory_file.hpp); --csv, --sqlite add
//   trajectories.csv / trajectories.sqlite
//   agents_over_time.csv    per simulated second: spawned, exited, stuck, remaining
//   exit_flow.csv           per simulated second and exit: agents through [1/s]

#include "throng/output/run_series.hpp"
#include "throng/output/trajectory_export.hpp"
#include "throng/runtime/simulation.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace throng::output {

struct RunOutputOptions {
  std::filesystem::path dir;
  bool trajectories = true;
  bool csv = false;
  bool sqlite = false;
  bool time_series = true;
  bool density = true;    // keep the peak density grid in series() (for the plots)
  std::size_t every = 1;  // [steps] between recorded frames [Limit: >= 1]
};

// Where the run came from, for the summary and the file headers.
struct RunInfo {
  std::string scene;                 // its name
  std::filesystem::path scene_file;  // as given
  std::filesystem::path navmesh_file;
};

// The walkable area of a world as polygons with holes: the loops of the
// navmesh's wall edges (open worlds: the box around walls and agents).
WalkableArea walkable_area(const runtime::World& world, const crowd::AgentState& agents);

class RunRecorder : public runtime::StepObserver {
 public:
  // Creates the directory and the writers and records the first frame.
  // Throws InputError when the directory cannot be created or written.
  RunRecorder(const runtime::Simulation& simulation, RunInfo info, RunOutputOptions options);
  ~RunRecorder() override;
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  void on_step(const runtime::Simulation& simulation, const runtime::StepReport& report) override;
  // Writes the footers and summary.json; returns the summary as JSON text.
  std::string finish(double wall_time_s);
  // What the run's plots are drawn from.
  const RunSeries& series() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throng::output
