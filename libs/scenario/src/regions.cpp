#include "throng/scenario/regions.hpp"

#include "throng/core/predicates.hpp"

#include <cmath>
#include <numbers>

namespace throng::scenario {

double area(const BoxRegion& box) { return (box.max.x() - box.min.x()) * (box.max.y() - box.min.y()); }

double perimeter(const BoxRegion& box) { return 2 * ((box.max.x() - box.min.x()) + (box.max.y() - box.min.y())); }

double perimeter(const Polygon2& polygon) {
  double length = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) length += polygon.edge(i).length();
  return length;
}

std::size_t packing_capacity(double region_area, double region_perimeter, double radius) {
  const double grown = region_area + region_perimeter * radius + std::numbers::pi * radius * radius;
  const double per_agent = 2 * std::sqrt(3.0) * radius * radius;  // a hexagonal cell
  return static_cast<std::size_t>(std::floor(grown / per_agent));
}

std::string polygon_problem(const Polygon2& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return "a polygon needs at least 3 vertices, got " + std::to_string(n);
  for (std::size_t i = 0; i < n; ++i)
    if (polygon.vertices[i] == polygon.vertices[(i + 1) % n])
      return "vertex " + std::to_string((i + 1) % n + 1) + " repeats the one before it";
  for (std::size_t i = 0; i < n; ++i) {
    // Adjacent edges (a, v) and (v, b) may only share v: no fold-back.
    const Vec2& a = polygon.vertices[i];
    const Vec2& v = polygon.vertices[(i + 1) % n];
    const Vec2& b = polygon.vertices[(i + 2) % n];
    if (orientation(a, v, b) == Orientation::collinear && (a - v).dot(b - v) > 0)
      return "edges " + std::to_string(i + 1) + " and " + std::to_string((i + 1) % n + 1) + " overlap";
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      if (segments_intersect(polygon.edge(i), polygon.edge(j)))
        return "edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " cross (not a simple polygon)";
    }
  }
  if (polygon.signed_area() == 0) return "the polygon has zero area";
  return {};
}

std::vector<Vec2> grid_positions(const GridRegion& grid) {
  std::vector<Vec2> out;
  out.reserve(grid.capacity());
  for (std::size_t r = 0; r < grid.rows; ++r)
    for (std::size_t c = 0; c < grid.columns; ++c)
      out.push_back(grid.origin + grid.spacing * Vec2(static_cast<double>(c), static_cast<double>(r)));
  return out;
}

std::vector<Vec2> circle_positions(const CircleRegion& circle, std::size_t count) {
  std::vector<Vec2> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double angle = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(count);
    out.push_back(circle.centre + circle.radius * Vec2(std::cos(angle), std::sin(angle)));
  }
  return out;
}

std::vector<Vec2> rule_waypoints(const RuleGoal& rule, const Vec2& start) {
  if (rule.rule == GoalRule::random) throw std::logic_error("rule_waypoints: a random goal needs the navmesh");
  Vec2 target = 2 * rule.centre - start;
  if (rule.rule == GoalRule::mirror) {
    target = start;
    const int k = rule.axis == MirrorAxis::x ? 0 : 1;
    target[k] = 2 * rule.centre[k] - start[k];
  }
  std::vector<Vec2> out;
  for (int leg = 0; leg < rule.legs; ++leg) out.push_back(leg % 2 == 0 ? target : start);
  return out;
}

}  // namespace throng::scenario
