// Shapes and floors shared by spawners and goals.
#include "scene_reading.hpp"

#include <cmath>

namespace throng::scenario::detail {

BoxRegion read_box(const TomlTable& t, std::string_view key) {
  const toml::node* node = t.find(key);
  const toml::array* list = node ? node->as_array() : nullptr;
  if (!list || list->size() != 4) t.fail(key, "expected [x0, y0, x1, y1] in metres");
  double v[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const toml::node& item = *list->get(i);
    const std::optional<double> x = item.value<double>();
    if (!x || item.is_boolean() || !std::isfinite(*x)) t.fail(key, "expected [x0, y0, x1, y1] in metres");
    v[i] = *x;
  }
  if (!(v[0] < v[2]) || !(v[1] < v[3])) t.fail(key, "needs x0 < x1 and y0 < y1");
  return {Vec2(v[0], v[1]), Vec2(v[2], v[3])};
}

Polygon2 read_polygon(const TomlTable& t, std::string_view key) {
  Polygon2 polygon{*t.points(key)};
  if (const std::string problem = polygon_problem(polygon); !problem.empty()) t.fail(key, problem);
  return polygon;
}

void read_floor(const TomlTable& t, std::optional<double>& z, std::optional<int>& level) {
  if (t.has("z") && t.has("level")) t.fail("level", "give z or level, not both");
  z = t.number("z");
  if (const auto l = t.integer_at_least("level", 0)) {
    if (*l > 1000) t.fail("level", "must be <= 1000, got " + std::to_string(*l));
    level = static_cast<int>(*l);
  }
}

}  // namespace throng::scenario::detail
