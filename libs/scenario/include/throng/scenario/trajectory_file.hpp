#pragma once
// trajectories.bin: the positions and velocities of every agent in the crowd
// at every recorded frame of a run, in a compact little-endian binary file
// (docs/trajectory-format.md) that the renderer and analysis tools read back.
// Frames are written as the run goes; the agent table (one row per agent
// ever spawned) and a frame index follow at the end, so a reader can jump
// to any frame.

#include "throng/core/geometry.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace throng::scenario {

// What every frame shares.
struct TrajectoryHeader {
  std::string scene;          // the scene's name
  std::uint64_t seed = 0;
  double dt = 0.1;            // [s] simulation step
  std::uint32_t every = 1;    // a frame is kept every `every` steps
  Aabb2 bounds;               // [m] of the walkable area (or of the open scene's agents and walls)
};

// One agent in one frame. Floats: centimetre resolution over tens of km.
struct TrajectorySample {
  std::uint32_t id = 0;            // AgentId::value, stable for the whole run
  float x = 0, y = 0, z = 0;       // [m] centre on the floor
  float vx = 0, vy = 0;            // [m/s]
};

struct TrajectoryFrame {
  std::uint64_t frame = 0;  // step / every
  std::uint64_t step = 0;   // simulation steps done
  double time_s = 0;        // step · dt
  std::vector<TrajectorySample> agents;  // the agents in the crowd, in increasing id order
};

// How each agent's run ended.
enum class AgentFate : std::uint8_t { remaining = 0, exited = 1, stuck = 2 };

// Per agent ever spawned, indexed by id.
struct TrajectoryAgent {
  std::uint32_t id = 0;
  std::uint32_t group = 0;       // the spawner's group
  float radius = 0.25f;          // [m]
  float preferred_speed = 1.34f; // [m/s]
  std::uint64_t spawn_step = 0;
  std::uint64_t end_step = 0;    // when it exited or was declared stuck; the last step when remaining
  std::int32_t exit = -1;        // index into TrajectoryFile::exit_names when exited, else -1
  AgentFate fate = AgentFate::remaining;
};

// Everything a finished file holds besides the frames.
struct TrajectoryFooter {
  std::vector<TrajectoryAgent> agents;   // sorted by id
  std::vector<std::string> exit_names;   // the scene's exits, in scene order
};

// Writes frames as they come. Throws InputError when the file cannot be
// created or written. finish() writes the footer and the frame index; a file
// whose writer was destroyed without finish() is reported as truncated by
// the reader.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::filesystem::path& path, const TrajectoryHeader& header);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void write(const TrajectoryFrame& frame);
  void finish(const TrajectoryFooter& footer);
  std::uint64_t frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a finished file. Throws InputError (naming the file) for a missing
// file, a bad magic number, an unsupported version, a truncated or
// inconsistent file.
class TrajectoryReader {
 public:
  explicit TrajectoryReader(const std::filesystem::path& path);
  ~TrajectoryReader();
  TrajectoryReader(TrajectoryReader&&) noexcept;
  TrajectoryReader& operator=(TrajectoryReader&&) noexcept;

  const TrajectoryHeader& header() const;
  const TrajectoryFooter& footer() const;
  std::uint64_t frame_count() const;
  // Frame `index` (0-based, < frame_count()), read from the file on demand.
  TrajectoryFrame frame(std::uint64_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throng::scenario
