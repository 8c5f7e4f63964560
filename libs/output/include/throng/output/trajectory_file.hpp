#pragma once
// trajectories.bin: the positions and velocities of every agent in the crowd
// at every recorded frame of a run, in a compact little-endian binary file
// (docs/trajectory-format.md) that the renderer and analysis tools read back.
// Frames are written as the run goes; the agent table (one row per agent
// ever spawned) and a frame index follow at the end, so a reader can jump
// to any frame.

#include "throng/core/geometry.hpp"
#include "throng/runtime/frame.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace throng::output {

// What every frame shares.
struct TrajectoryHeader {
  std::string scene;          // the scene's name
  std::uint64_t seed = 0;
  double dt = 0.1;            // [s] simulation step
  std::uint32_t every = 1;    // a frame is kept every `every` steps
  Aabb2 bounds;               // [m] of the walkable area (or of the open scene's agents and walls)
};

using runtime::AgentFate;
using runtime::TrajectoryAgent;
using runtime::TrajectoryFrame;
using runtime::TrajectorySample;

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

}  // namespace throng::output
