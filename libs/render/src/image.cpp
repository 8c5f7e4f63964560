#include "throng/render/image.hpp"

#include <stdexcept>

namespace throng::render {

Image::Image(int w, int h, Rgba fill) : width(w), height(h) {
  if (w <= 0 || h <= 0) throw std::invalid_argument("image size must be positive");
  pixels.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < pixels.size(); i += 4)
    for (int k = 0; k < 4; ++k) pixels[i + k] = fill[k];
}

Rgba Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
  return {pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]};
}

void Image::set(int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
  for (int k = 0; k < 4; ++k) pixels[i + k] = c[k];
}

Image Image::downsample(int factor) const {
  if (factor <= 1) return *this;
  Image out(width / factor, height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const Rgba c = at(x * factor + dx, y * factor + dy);
          for (int k = 0; k < 4; ++k) sum[k] += c[k];
        }
      out.set(x, y,
              {static_cast<std::uint8_t>(sum[0] / n), static_cast<std::uint8_t>(sum[1] / n),
               static_cast<std::uint8_t>(sum[2] / n), static_cast<std::uint8_t>(sum[3] / n)});
    }
  return out;
}

}  // namespace throng::render
