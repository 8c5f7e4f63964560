#pragma once
// The [bake] table of a TOML file (a scene file or a bake-only file):
// the bake parameters and how to read the model.
//
//   [bake]
//   up = "y"              # model's up axis: "y" or "z"
//   scale = 1.0           # model units to metres
//   step_height = 0.3     # m
//   head_height = 1.8     # m
//   max_slope_deg = 45    # degrees
//   cell_size = 0.5       # m, spacing of the floor ray grid
//   min_region_area = 20  # m2
//   min_region_fraction = 0.05
//   collinear_angle_deg = 0.5
//   collinear_distance = 0.01  # m
//   key_points = 1
//   agent_radius = 0.25   # m
//   max_node_boundary_keys = 32
//   seeds = [[10.0, 5.0], [3.0, 4.0, 0.0]]   # x, y[, z] in m

#include "throng/mesh/load_model.hpp"
#include "throng/navmesh/bake_params.hpp"

#include <filesystem>

namespace throng::scenario {

struct BakeConfig {
  navmesh::BakeParams params;
  mesh::ImportOptions import;
};

// Values in the file's [bake] table replace those of `base`; a file without
// one changes nothing. Throws InputError naming the file, the line and the
// key for a syntax error, an unknown key, a wrong type or a value out of range.
BakeConfig read_bake_config(const std::filesystem::path& path, BakeConfig base = {});

}  // namespace throng::scenario
