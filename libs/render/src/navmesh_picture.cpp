#include "throng/render/navmesh_picture.hpp"

#include "throng/render/canvas.hpp"
#include "throng/render/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace throng::render {

namespace {

constexpr Rgba kBackground{255, 255, 255, 255};
constexpr Rgba kWall{20, 20, 20, 255};
constexpr Rgba kNavigableFill{222, 238, 220, 255};
constexpr Rgba kBlockedFill{236, 236, 236, 255};
constexpr Rgba kThinEdge{170, 170, 170, 255};
constexpr Rgba kGeneratedPoint{220, 40, 40, 255};
constexpr double kPortalColourRangeM = 3.0;  // portals wider than this share the top colour

// A light, well-separated colour per id (golden-ratio hue steps).
Rgba pastel(std::uint32_t id) {
  const double h = std::fmod(id * 0.618033988749895, 1.0) * 6.0;
  const double s = 0.45, v = 0.95;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
  }
  return {static_cast<std::uint8_t>(r * 255), static_cast<std::uint8_t>(g * 255), static_cast<std::uint8_t>(b * 255), 255};
}

Aabb2 bounds_of(const navmesh::NavMesh& n) {
  Aabb2 box;
  for (const auto& level : n.levels) {
    for (const Segment2& s : level.obstacles) box.add(s.a), box.add(s.b);
    for (const Vec2& v : level.refined.vertices) box.add(v);
  }
  for (const Vec2& v : n.cells.vertices) box.add(v);
  return box;
}

void draw_triangulation(Canvas& canvas, const navmesh::Triangulation& t, bool colour_free_by_length) {
  for (std::size_t f = 0; f < t.size(); ++f) {
    const Vec2 tri[3] = {t.vertices[t.triangles[f][0]], t.vertices[t.triangles[f][1]], t.vertices[t.triangles[f][2]]};
    canvas.fill_polygon(tri, t.navigable[f] ? kNavigableFill : kBlockedFill);
  }
  for (std::size_t f = 0; f < t.size(); ++f)
    for (int e = 0; e < 3; ++e) {
      const Vec2& a = t.vertices[t.triangles[f][(e + 1) % 3]];
      const Vec2& b = t.vertices[t.triangles[f][(e + 2) % 3]];
      if (t.constrained[f][e]) continue;
      const bool show_length = colour_free_by_length && t.navigable[f];
      canvas.line(a, b, show_length ? 1.2 : 0.6,
                  show_length ? viridis((b - a).norm() / kPortalColourRangeM) : kThinEdge);
    }
  for (std::size_t f = 0; f < t.size(); ++f)
    for (int e = 0; e < 3; ++e)
      if (t.constrained[f][e])
        canvas.line(t.vertices[t.triangles[f][(e + 1) % 3]], t.vertices[t.triangles[f][(e + 2) % 3]], 1.6, kWall);
}

std::vector<Vec2> cell_polygon(const navmesh::CellMesh& m, const navmesh::ConvexCell& c) {
  std::vector<Vec2> poly;
  poly.reserve(c.vertices.size());
  for (auto v : c.vertices) poly.push_back(m.vertices[v]);
  return poly;
}

void draw_cell_walls(Canvas& canvas, const navmesh::CellMesh& m) {
  for (const auto& c : m.cells)
    for (std::size_t i = 0; i < c.vertices.size(); ++i)
      if (c.edge_portal[i] == navmesh::CellMesh::kNoPortal)
        canvas.line(m.vertices[c.vertices[i]], m.vertices[c.vertices[(i + 1) % c.vertices.size()]], 1.6, kWall);
}

void draw_cells(Canvas& canvas, const navmesh::NavMesh& n) {
  const auto& m = n.cells;
  for (std::uint32_t i = 0; i < m.cells.size(); ++i) canvas.fill_polygon(cell_polygon(m, m.cells[i]), pastel(i));
  draw_cell_walls(canvas, m);
  for (const auto& p : m.portals)
    canvas.line(m.vertices[p.a], m.vertices[p.b], 2.0, viridis(p.width / kPortalColourRangeM));
}

// Colour each cell by its ancestor a few levels below the root, so the
// tree's grouping of cells into abstract cells shows.
void draw_tree(Canvas& canvas, const navmesh::NavMesh& n) {
  const auto& m = n.cells;
  const auto& tree = n.tree;
  const std::uint32_t group_height = tree.depth > 3 ? tree.depth - 3 : 1;
  std::vector<std::uint32_t> group(m.cells.size());
  for (std::uint32_t i = 0; i < m.cells.size(); ++i) {
    std::uint32_t node = i;
    while (tree.nodes[node].parent != navmesh::AbstractNode::kNone &&
           tree.nodes[tree.nodes[node].parent].height <= group_height)
      node = tree.nodes[node].parent;
    group[i] = node;
    canvas.fill_polygon(cell_polygon(m, m.cells[i]), pastel(node));
  }
  draw_cell_walls(canvas, m);
  for (const auto& p : m.portals)
    if (group[p.cells[0]] != group[p.cells[1]]) canvas.line(m.vertices[p.a], m.vertices[p.b], 1.4, {90, 90, 90, 255});
}

void draw_roadmap(Canvas& canvas, const navmesh::NavMesh& n) {
  const auto& m = n.cells;
  for (const auto& c : m.cells) canvas.fill_polygon(cell_polygon(m, c), kNavigableFill);
  draw_cell_walls(canvas, m);
  const auto& r = n.roadmap;
  const std::uint32_t leaves = n.tree.leaf_count;
  if (!r.node_first_path.empty())
    for (std::uint32_t path = r.node_first_path[0]; path < r.node_first_path[std::min<std::size_t>(leaves, r.node_first_path.size() - 1)]; ++path)
      canvas.line(r.key_points[r.paths[path].from].position, r.key_points[r.paths[path].to].position, 0.7,
                  {70, 110, 200, 255});
  for (const auto& k : r.key_points) canvas.disc(k.position, 1.8, {240, 140, 20, 255});
}

}  // namespace

std::optional<NavmeshStage> parse_navmesh_stage(std::string_view name) {
  if (name == "cdt") return NavmeshStage::cdt;
  if (name == "bottlenecks") return NavmeshStage::bottlenecks;
  if (name == "cells") return NavmeshStage::cells;
  if (name == "tree") return NavmeshStage::tree;
  if (name == "roadmap") return NavmeshStage::roadmap;
  return std::nullopt;
}

Image draw_navmesh(const navmesh::NavMesh& n, NavmeshStage stage, int max_size) {
  const Aabb2 box = bounds_of(n);
  if (box.empty()) throw std::invalid_argument("the navmesh is empty");
  Canvas canvas(box, max_size, kBackground);
  switch (stage) {
    case NavmeshStage::cdt:
      for (const auto& level : n.levels) draw_triangulation(canvas, level.cdt, false);
      break;
    case NavmeshStage::bottlenecks:
      for (const auto& level : n.levels) {
        draw_triangulation(canvas, level.refined, true);
        for (std::size_t v = 0; v < level.refined.vertices.size(); ++v)
          if (level.refined.vertex_generated[v]) canvas.disc(level.refined.vertices[v], 2.0, kGeneratedPoint);
      }
      break;
    case NavmeshStage::cells: draw_cells(canvas, n); break;
    case NavmeshStage::tree: draw_tree(canvas, n); break;
    case NavmeshStage::roadmap: draw_roadmap(canvas, n); break;
  }
  return canvas.finish();
}

Image draw_navmesh_path(const navmesh::NavMesh& n, std::span<const Vec2> path, const Vec2& start, const Vec2& goal,
                        std::span<const std::uint32_t> portals, int max_size) {
  Aabb2 box = bounds_of(n);
  box.add(start), box.add(goal);
  if (box.empty()) throw std::invalid_argument("the navmesh is empty");
  Canvas canvas(box, max_size, kBackground);
  const auto& m = n.cells;
  for (const auto& c : m.cells) canvas.fill_polygon(cell_polygon(m, c), kNavigableFill);
  for (const auto& p : m.portals) canvas.line(m.vertices[p.a], m.vertices[p.b], 0.6, kThinEdge);
  draw_cell_walls(canvas, m);
  for (std::uint32_t p : portals)
    if (p < m.portals.size()) canvas.line(m.vertices[m.portals[p].a], m.vertices[m.portals[p].b], 2.2, {240, 160, 30, 255});
  for (std::size_t i = 1; i < path.size(); ++i) canvas.line(path[i - 1], path[i], 2.6, {210, 30, 30, 255});
  canvas.disc(start, 5, {30, 170, 60, 255});
  canvas.disc(goal, 5, {210, 30, 30, 255});
  return canvas.finish();
}

}  // namespace throng::render
