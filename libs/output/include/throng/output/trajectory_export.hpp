#pragma once
// Trajectories in the formats other tools read, written frame by frame
// alongside trajectories.bin:
//  - CSV, one row per agent and frame: `frame,time,id,x,y,z,vx,vy`;
//  - SQLite in JuPedSim's trajectory database layout, version 3, so that
//    PedPy and the JuPedSim visualiser open a Throng run as it is:
//      trajectory_data(frame INTEGER, id INTEGER, pos_x REAL, pos_y REAL, ori_x REAL, ori_y REAL)
//      metadata(key TEXT, value TEXT)   version = 3, fps, xmin, xmax, ymin, ymax
//      geometry(hash INTEGER, wkt TEXT) the walkable area as WKT
//      frame_data(frame INTEGER, geometry_hash INTEGER)

#include "throng/core/geometry.hpp"
#include "throng/output/trajectory_file.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace throng::output {

// Throws InputError when the file cannot be created or written.
class TrajectoryCsvWriter {
 public:
  explicit TrajectoryCsvWriter(const std::filesystem::path& path);
  ~TrajectoryCsvWriter();
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;
  void write(const TrajectoryFrame& frame);
  void finish();  // flushes and closes; throws when the disk refused a write

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The walkable area as a WKT (MULTI)POLYGON: each polygon a ring of
// counter-clockwise outer vertices, holes clockwise, in metres.
struct WalkableArea {
  std::vector<Polygon2> outer;               // one per connected region
  std::vector<std::vector<Polygon2>> holes;  // holes[i] belong to outer[i]
};
std::string walkable_area_wkt(const WalkableArea& area);

// One transaction per frame. Throws InputError when the database cannot be
// created (an existing file is replaced) or a write fails.
class TrajectorySqliteWriter {
 public:
  TrajectorySqliteWriter(const std::filesystem::path& path, const TrajectoryHeader& header, const WalkableArea& area);
  ~TrajectorySqliteWriter();
  TrajectorySqliteWriter(const TrajectorySqliteWriter&) = delete;
  TrajectorySqliteWriter& operator=(const TrajectorySqliteWriter&) = delete;
  void write(const TrajectoryFrame& frame);
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throng::output
