#pragma once
// A top-down picture of a model drawn on the CPU: triangles projected on the
// ground plane, the highest surface wins, coloured by height and shaded by
// slope; objects named "exit*" in green. Needs no GL context.

#include "throng/mesh/triangle_mesh.hpp"
#include "throng/render/image.hpp"

namespace throng::render {

struct TopDownOptions {
  int max_size = 1600;   // longest image side in pixels [Limit: 16..16384]
  int supersample = 2;   // anti-aliasing factor [Limit: 1..4]
  int margin = 8;        // pixels around the model
  Rgba background{245, 245, 245, 255};
  Rgba exit_colour{40, 200, 70, 255};
};

struct TopDownView {
  Image image;
  double metres_per_pixel = 0;
  Vec2 origin = Vec2::Zero();  // world XY of the image's top-left corner
  double min_height = 0, max_height = 0;

  // Pixel coordinates (x right, y down) of a world point.
  Vec2 to_pixel(const Vec2& world) const {
    return {(world.x() - origin.x()) / metres_per_pixel, (origin.y() - world.y()) / metres_per_pixel};
  }
};

// Throws std::invalid_argument when an option is out of range.
TopDownView render_top_down(const mesh::TriangleMesh& mesh, const TopDownOptions& options = {});

}  // namespace throng::render
