#include "throng/render/scene_drawing.hpp"

#include "throng/render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace throng::render {

namespace {

Rgba to_rgba(const std::array<float, 3>& linear) {
  Rgba c{0, 0, 0, 255};
  for (int k = 0; k < 3; ++k) {
    // Materials are linear RGB; images are sRGB.
    const double v = std::clamp(static_cast<double>(linear[k]), 0.0, 1.0);
    const double srgb = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    c[k] = static_cast<std::uint8_t>(std::lround(255 * srgb));
  }
  return c;
}

void add_face(LitTriangles& out, const Vec3f& a, const Vec3f& b, const Vec3f& c, Rgba colour) {
  Vec3f n = (b - a).cross(c - a);
  const float length = n.norm();
  n = length > 0 ? Vec3f(n / length) : Vec3f(0, 0, 1);
  for (const Vec3f* p : {&a, &b, &c}) {
    out.positions.push_back(*p);
    out.normals.push_back(n);
    out.colours.push_back(colour);
  }
}

// A wall segment raised into a thin box.
void add_wall(LitTriangles& out, const Segment2& wall, float z, float height, float thickness) {
  const Vec2 d = wall.b - wall.a;
  if (d.norm() < 1e-9) return;
  const Vec2 side = Vec2(-d.y(), d.x()).normalized() * (thickness / 2);
  const Vec2 base[4] = {wall.a - side, wall.b - side, wall.b + side, wall.a + side};
  Vec3f lo[4], hi[4];
  for (int i = 0; i < 4; ++i) {
    lo[i] = Vec3f(static_cast<float>(base[i].x()), static_cast<float>(base[i].y()), z);
    hi[i] = lo[i] + Vec3f(0, 0, height);
  }
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    add_face(out, lo[i], lo[j], hi[j], kWallColour);
    add_face(out, lo[i], hi[j], hi[i], kWallColour);
  }
  add_face(out, hi[0], hi[1], hi[2], shade(kWallColour, 1.15));
  add_face(out, hi[0], hi[2], hi[3], shade(kWallColour, 1.15));
}

Vec3f at(const Vec2& p, double z) {
  return Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(z));
}

// A fan around the centroid: exact for convex and star-shaped areas, which
// goal areas (boxes, hulls) and cells are.
void add_polygon(ColouredPrimitives& out, std::span<const Vec2> loop, double z, Rgba colour) {
  if (loop.size() < 3) return;
  Vec2 centre = Vec2::Zero();
  for (const Vec2& p : loop) centre += p;
  centre /= static_cast<double>(loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i) {
    out.add(at(centre, z), colour);
    out.add(at(loop[i], z), colour);
    out.add(at(loop[(i + 1) % loop.size()], z), colour);
  }
}

void add_line(ColouredPrimitives& out, const Vec2& a, const Vec2& b, double z, Rgba colour) {
  out.add(at(a, z), colour);
  out.add(at(b, z), colour);
}

}  // namespace

LitTriangles model_triangles(const mesh::TriangleMesh& model) {
  std::vector<Rgba> object_colours;
  object_colours.reserve(model.objects.size());
  for (const mesh::MeshObject& object : model.objects)
    object_colours.push_back(object.name.starts_with("exit") ? kExitTint : to_rgba(object.base_colour));
  for (Rgba& c : object_colours) c[3] = 255;
  LitTriangles out;
  out.positions.reserve(model.triangles.size() * 3);
  out.normals.reserve(model.triangles.size() * 3);
  out.colours.reserve(model.triangles.size() * 3);
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const auto& tri = model.triangles[t];
    const std::uint32_t object = t < model.triangle_object.size() ? model.triangle_object[t] : 0;
    const Rgba colour = object < object_colours.size() ? object_colours[object] : Rgba{200, 200, 200, 255};
    add_face(out, model.positions[tri[0]], model.positions[tri[1]], model.positions[tri[2]], colour);
  }
  return out;
}

StaticScene build_static_scene(const scenario::SceneWorld& world, const mesh::TriangleMesh* model,
                               const scenario::RenderOverlays& overlays) {
  StaticScene scene;
  const double floor = world.floor_z;
  if (model) {
    scene.model = model_triangles(*model);
  } else {
    // No model: a floor under the scene and the walls raised a little over head height.
    Aabb2 box = world.bounds;
    for (const Segment2& w : world.walls) {
      box.add(w.a);
      box.add(w.b);
    }
    if (!box.empty()) {
      const Vec2 grow = Vec2::Constant(2.0);
      const Vec2 lo = box.min - grow, hi = box.max + grow;
      const auto f = static_cast<float>(floor);
      add_face(scene.model, at(lo, f), at({hi.x(), lo.y()}, f), at(hi, f), kFloorColour);
      add_face(scene.model, at(lo, f), at(hi, f), at({lo.x(), hi.y()}, f), kFloorColour);
    }
    for (const Segment2& w : world.walls) add_wall(scene.model, w, static_cast<float>(floor), 1.2f, 0.12f);
  }

  const double overlay_z = floor + 0.02;
  if (world.navmesh) {
    const navmesh::CellMesh& cells = world.navmesh->cells;
    std::vector<Vec2> loop;
    for (const navmesh::ConvexCell& cell : cells.cells) {
      const double z = cell.level < cells.level_heights.size() ? cells.level_heights[cell.level] + 0.02 : overlay_z;
      loop.clear();
      for (std::uint32_t v : cell.vertices) loop.push_back(cells.vertices[v]);
      if (overlays.navigable) add_polygon(scene.areas, loop, z, kNavigableTint);
      if (overlays.cells) {
        // Walls bold, edges shared with another cell faint.
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const bool wall = cell.edge_portal[i] == navmesh::CellMesh::kNoPortal;
          add_line(scene.lines, loop[i], loop[(i + 1) % loop.size()], z + 0.01,
                   {60, 60, 70, static_cast<std::uint8_t>(wall ? 200 : 90)});
        }
      }
    }
    if (overlays.portals)
      for (const navmesh::Portal& p : cells.portals)
        add_line(scene.lines, cells.vertices[p.a], cells.vertices[p.b], overlay_z + 0.02, {240, 140, 20, 230});
  }
  if (overlays.exits)
    for (const scenario::GoalSite& goal : world.goals) {
      if (goal.kind != scenario::GoalKind::exit) continue;
      add_polygon(scene.areas, goal.area.vertices, overlay_z + 0.01, kExitTint);
      for (std::size_t i = 0; i < goal.area.size(); ++i) {
        const Segment2 e = goal.area.edge(i);
        add_line(scene.lines, e.a, e.b, overlay_z + 0.02, {20, 140, 50, 255});
      }
    }
  return scene;
}

}  // namespace throng::render
