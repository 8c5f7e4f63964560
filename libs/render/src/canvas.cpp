#include "throng/render/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace throng::render {

Canvas::Canvas(const Aabb2& world, int max_size, Rgba background, int margin_px, int supersample)
    : supersample_(supersample) {
  if (world.empty()) throw std::invalid_argument("canvas: empty world box");
  if (max_size < 16 || max_size > 16384) throw std::invalid_argument("canvas: size must be within 16..16384 pixels");
  const double extent = std::max({world.size().x(), world.size().y(), 1e-6});
  metres_per_pixel_ = extent / std::max(max_size - 2 * margin_px, 1);
  const int w = static_cast<int>(std::ceil(world.size().x() / metres_per_pixel_)) + 2 * margin_px;
  const int h = static_cast<int>(std::ceil(world.size().y() / metres_per_pixel_)) + 2 * margin_px;
  origin_ = {world.min.x() - margin_px * metres_per_pixel_, world.max.y() + margin_px * metres_per_pixel_};
  image_ = Image(w * supersample, h * supersample, background);
}

Vec2 Canvas::to_pixel(const Vec2& p) const {
  const double s = supersample_ / metres_per_pixel_;
  return {(p.x() - origin_.x()) * s, (origin_.y() - p.y()) * s};
}

void Canvas::fill_convex_px(std::span<const Vec2> px, Rgba colour) {
  // Scanline fill of a convex polygon in pixel space: sample pixel centres.
  double y_min = px[0].y(), y_max = px[0].y();
  for (const Vec2& p : px) y_min = std::min(y_min, p.y()), y_max = std::max(y_max, p.y());
  const int y0 = std::max(0, static_cast<int>(std::floor(y_min))), y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(y_max)));
  const std::size_t n = px.size();
  for (int y = y0; y <= y1; ++y) {
    const double yc = y + 0.5;
    double x_lo = 1e300, x_hi = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = px[i], b = px[(i + 1) % n];
      if ((a.y() <= yc && b.y() > yc) || (b.y() <= yc && a.y() > yc)) {
        const double x = a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
      }
    }
    if (x_lo > x_hi) continue;
    const int xa = std::max(0, static_cast<int>(std::ceil(x_lo - 0.5)));
    const int xb = std::min(image_.width - 1, static_cast<int>(std::floor(x_hi - 0.5)));
    for (int x = xa; x <= xb; ++x) image_.set(x, y, colour);
  }
}

void Canvas::fill_polygon(std::span<const Vec2> polygon, Rgba colour) {
  if (polygon.size() < 3) return;
  std::vector<Vec2> px;
  px.reserve(polygon.size());
  for (const Vec2& p : polygon) px.push_back(to_pixel(p));
  // Even-odd scanline fill works for convex and non-convex simple polygons.
  double y_min = px[0].y(), y_max = px[0].y();
  for (const Vec2& p : px) y_min = std::min(y_min, p.y()), y_max = std::max(y_max, p.y());
  const int y0 = std::max(0, static_cast<int>(std::floor(y_min)));
  const int y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(y_max)));
  std::vector<double> xs;
  for (int y = y0; y <= y1; ++y) {
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0, n = px.size(); i < n; ++i) {
      const Vec2 a = px[i], b = px[(i + 1) % n];
      if ((a.y() <= yc && b.y() > yc) || (b.y() <= yc && a.y() > yc))
        xs.push_back(a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int xa = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5)));
      const int xb = std::min(image_.width - 1, static_cast<int>(std::floor(xs[i + 1] - 0.5)));
      for (int x = xa; x <= xb; ++x) image_.set(x, y, colour);
    }
  }
}

void Canvas::line(const Vec2& a, const Vec2& b, double width_px, Rgba colour) {
  const Vec2 pa = to_pixel(a), pb = to_pixel(b);
  const double half = std::max(width_px * supersample_, 1.0) / 2;
  Vec2 d = pb - pa;
  const double len = d.norm();
  if (len < 1e-9) {
    disc(a, width_px / 2, colour);
    return;
  }
  d /= len;
  const Vec2 n(-d.y() * half, d.x() * half);
  const Vec2 quad[4] = {pa + n, pb + n, pb - n, pa - n};
  fill_convex_px(quad, colour);
}

void Canvas::disc(const Vec2& centre, double radius_px, Rgba colour) {
  const Vec2 c = to_pixel(centre);
  const double r = std::max(radius_px * supersample_, 0.75);
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - r))), x1 = std::min(image_.width - 1, static_cast<int>(std::ceil(c.x() + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - r))), y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(c.y() + r)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((Vec2(x + 0.5, y + 0.5) - c).squaredNorm() <= r * r) image_.set(x, y, colour);
}

Image Canvas::finish() const { return image_.downsample(supersample_); }

}  // namespace throng::render
