#pragma once
// The result of a bake: everything the runtime and the inspector read.
// Immutable once built: any number of threads may share one NavMesh; queries
// keep their scratch state elsewhere.

#include "throng/core/geometry.hpp"
#include "throng/navmesh/abstraction.hpp"
#include "throng/navmesh/bake_params.hpp"
#include "throng/navmesh/cells.hpp"
#include "throng/navmesh/roadmap.hpp"
#include "throng/navmesh/triangulation.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace throng::navmesh {

// What each level looked like along the way, kept for drawing and checking.
struct LevelStages {
  double height = 0;
  std::vector<Segment2> obstacles;  // slice output
  Triangulation cdt;                // first CDT, flooded
  Triangulation refined;            // after bottleneck refinement
  double navigable_area_m2 = 0;
};

struct NavMesh {
  BakeParams params;
  std::uint64_t source_hash = 0;   // of the model file's bytes
  std::string source_name;         // the model file's name, for messages
  std::vector<LevelStages> levels;
  CellMesh cells;
  AbstractionTree tree;
  Roadmap roadmap;
  std::map<std::string, double> counts;  // the bake report's counts
};

}  // namespace throng::navmesh
