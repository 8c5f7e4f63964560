#include "throng/render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace throng::render {

Rgba viridis(double t) {
  // Eight samples of viridis, linearly interpolated.
  static constexpr double stops[8][3] = {{68, 1, 84},    {70, 50, 127},  {54, 92, 141},  {39, 127, 142},
                                         {31, 161, 135}, {74, 194, 109}, {159, 218, 58}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 7.0;
  const int i = std::min(static_cast<int>(t), 6);
  const double f = t - i;
  Rgba c{0, 0, 0, 255};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] * (1 - f) + stops[i + 1][k] * f));
  return c;
}

Rgba shade(Rgba c, double factor) {
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::clamp(c[k] * factor, 0.0, 255.0));
  return c;
}

}  // namespace throng::render
