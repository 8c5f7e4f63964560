#pragma once
// A 2D vector canvas over an Image for plan views (navmesh stages, paths,
// plots): world coordinates in metres, Y up; shapes are supersampled so edges
// come out anti-aliased. Needs no GL context.

#include "throng/core/geometry.hpp"
#include "throng/render/image.hpp"

#include <span>

namespace throng::render {

class Canvas {
 public:
  // A canvas showing `world` (plus `margin_px` around it) whose longest side
  // is `max_size` pixels; drawn at `supersample` times the resolution.
  Canvas(const Aabb2& world, int max_size, Rgba background, int margin_px = 8, int supersample = 2);

  void fill_polygon(std::span<const Vec2> polygon, Rgba colour);  // any simple polygon
  void line(const Vec2& a, const Vec2& b, double width_px, Rgba colour);
  void disc(const Vec2& centre, double radius_px, Rgba colour);

  double metres_per_pixel() const { return metres_per_pixel_; }
  // The final, downsampled picture.
  Image finish() const;

 private:
  Vec2 to_pixel(const Vec2& world) const;  // in supersampled pixels
  void fill_convex_px(std::span<const Vec2> px, Rgba colour);
  Image image_;
  Vec2 origin_;  // world XY of the top-left corner
  double metres_per_pixel_;
  int supersample_;
};

}  // namespace throng::render
