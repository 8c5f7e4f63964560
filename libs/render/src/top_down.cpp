#include "throng/render/top_down.hpp"

#include "throng/render/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace throng::render {

namespace {

// Light from the north-west and above, so that slopes and ramps read as relief.
const Vec3 kLightDirection = Vec3(-1, 1, 2).normalized();

struct ScreenVertex {
  double x, y, z;
};

class Rasteriser {
 public:
  Rasteriser(Image& image, std::vector<float>& depth) : image_(image), depth_(depth) {}

  // Fills the pixels whose centres lie in the triangle, keeping the highest z.
  template <typename ColourAt>
  void fill(ScreenVertex a, ScreenVertex b, ScreenVertex c, ColourAt colour_at) {
    const double area = edge(a, b, c.x, c.y);
    if (std::abs(area) < 1e-12) return;  // seen edge-on: a vertical face
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(image_.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = edge(b, c, px, py) / area, w1 = edge(c, a, px, py) / area, w2 = edge(a, b, px, py) / area;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a.z + w1 * b.z + w2 * c.z;
        float& d = depth_[static_cast<std::size_t>(y) * image_.width + x];
        if (z <= d) continue;
        d = static_cast<float>(z);
        image_.set(x, y, colour_at(z));
      }
  }

 private:
  static double edge(const ScreenVertex& p, const ScreenVertex& q, double x, double y) {
    return (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x);
  }
  Image& image_;
  std::vector<float>& depth_;
};

}  // namespace

TopDownView render_top_down(const mesh::TriangleMesh& mesh, const TopDownOptions& options) {
  if (options.max_size < 16 || options.max_size > 16384)
    throw std::invalid_argument("top-down image size must be within 16..16384 pixels");
  if (options.supersample < 1 || options.supersample > 4)
    throw std::invalid_argument("supersampling factor must be within 1..4");
  const Aabb3 box = mesh.bounds();
  if (box.empty()) throw std::invalid_argument("cannot draw an empty mesh");

  TopDownView view;
  const double extent = std::max({box.size().x(), box.size().y(), 1e-6});
  const int inner = options.max_size - 2 * options.margin;
  view.metres_per_pixel = extent / std::max(inner, 1);
  const int w = static_cast<int>(std::ceil(box.size().x() / view.metres_per_pixel)) + 2 * options.margin;
  const int h = static_cast<int>(std::ceil(box.size().y() / view.metres_per_pixel)) + 2 * options.margin;
  view.origin = {box.min.x() - options.margin * view.metres_per_pixel, box.max.y() + options.margin * view.metres_per_pixel};
  view.min_height = box.min.z();
  view.max_height = box.max.z();

  const int s = options.supersample;
  Image big(w * s, h * s, options.background);
  std::vector<float> depth(static_cast<std::size_t>(big.width) * big.height, -std::numeric_limits<float>::infinity());
  Rasteriser raster(big, depth);
  const double scale = 1.0 / (view.metres_per_pixel / s);
  const double height_range = std::max(box.size().z(), 1e-6);

  std::vector<char> is_exit(mesh.objects.size(), 0);
  for (std::uint32_t o : mesh.objects_named("exit")) is_exit[o] = 1;

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    ScreenVertex v[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3f& p = mesh.positions[mesh.triangles[t][k]];
      v[k] = {(p.x() - view.origin.x()) * scale, (view.origin.y() - p.y()) * scale, p.z()};
    }
    const Vec3 n = mesh.normal(t);
    const double light = 0.45 + 0.55 * std::max(0.0, std::abs(n.z()) * kLightDirection.z() +
                                                         n.x() * kLightDirection.x() + n.y() * kLightDirection.y());
    const bool exit = is_exit[mesh.triangle_object[t]] != 0;
    raster.fill(v[0], v[1], v[2], [&](double z) {
      if (exit) return options.exit_colour;
      return shade(viridis((z - box.min.z()) / height_range), light);
    });
  }
  view.image = big.downsample(s);
  return view;
}

}  // namespace throng::render
