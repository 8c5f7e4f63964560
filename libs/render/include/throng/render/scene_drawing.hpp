#pragma once
// What a run's frames share, ready for the frame renderer: the model's
// triangles (or, for scenes without one, a floor and walls raised from the
// wall segments), the navigable area and exits as translucent overlays,
// cell outlines and portals as lines.

#include "throng/mesh/triangle_mesh.hpp"
#include "throng/render/frame_renderer.hpp"
#include "throng/scenario/render_spec.hpp"
#include "throng/scenario/scene_world.hpp"

namespace throng::render {

// Colours the overlays use, for the legends and the tests.
inline constexpr Rgba kNavigableTint{70, 140, 220, 60};
inline constexpr Rgba kExitTint{30, 200, 70, 150};
inline constexpr Rgba kWallColour{120, 124, 132, 255};
inline constexpr Rgba kFloorColour{236, 233, 226, 255};

// `model` may be null (open scenes, scenes from a navmesh file).
StaticScene build_static_scene(const scenario::SceneWorld& world, const mesh::TriangleMesh* model,
                               const scenario::RenderOverlays& overlays);

// The model's triangles, flat shaded with their objects' base colours;
// objects named "exit*" in the exit colour.
LitTriangles model_triangles(const mesh::TriangleMesh& model);

}  // namespace throng::render
