#pragma once
// Everything the bake can be told, with units and limits. Filled from the
// [bake] table of a TOML file and from `throng bake` options; checked once,
// when read, with messages naming the key.

#include "throng/core/vec.hpp"

#include <vector>

namespace throng::navmesh {

struct BakeParams {
  // Slicing (L&D §3.1, "2D map extraction").
  double step_height = 0.3;    // [m] [Limit: >= 0] floor changes up to this are walked over
  double head_height = 1.8;    // [m] [Limit: > step_height] top of the obstacle slab above the floor
  double max_slope_deg = 45;   // [deg] [Limit: 0..89] steeper surfaces are not floor
  double cell_size = 0.5;      // [m] [Limit: > 0] spacing of the vertical ray grid
  // Navigable area.
  std::vector<Vec3> seeds;         // [m] flood seeds; empty: every large enough region
  double min_region_area = 20.0;   // [m²] [Limit: >= 0] automatic seeds skip smaller regions ...
  double min_region_fraction = 0.05;  // [Limit: 0..1] ... and regions smaller than this share of the largest
                                      // (roofs, closed rooms and building interiors are not walked into)
  double collinear_angle_deg = 0.5;  // [deg] [Limit: >= 0] merge consecutive segments turning less
  double collinear_distance = 0.01;  // [m] [Limit: >= 0] ... and whose middle point is this close to the chord
  // Roadmap (L&D §3.3).
  int key_points = 1;          // [Limit: 1..64] key points per portal
  double agent_radius = 0.25;  // [m] [Limit: >= 0] key points keep this clearance from portal ends
  int max_node_boundary_keys = 32;   // [Limit: >= 2] abstract nodes with more boundary key points store no
                                     // paths (their count grows with the square of the boundary)
};

// Throws InputError naming the offending key when a limit is broken.
void check(const BakeParams& params);

}  // namespace throng::navmesh
