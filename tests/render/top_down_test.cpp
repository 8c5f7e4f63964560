#include "throng/render/colormap.hpp"
#include "throng/render/top_down.hpp"

#include <gtest/gtest.h>

namespace throng::render {
namespace {

// A 10 x 10 m floor at z = 0 with a 2 x 2 m block of height 3 at (6..8, 6..8)
// and an exit marker at (0..1, 0..2).
mesh::TriangleMesh scene() {
  mesh::TriangleMesh m;
  auto quad = [&](Vec3f a, Vec3f b, Vec3f c, Vec3f d, std::uint32_t object) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c, d});
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
    m.triangle_object.insert(m.triangle_object.end(), {object, object});
  };
  m.objects = {{"floor", "", {}}, {"block", "", {}}, {"exit_main", "", {}}};
  quad({0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, 0);
  quad({6, 6, 3}, {8, 6, 3}, {8, 8, 3}, {6, 8, 3}, 1);
  quad({0, 0, 0.01f}, {1, 0, 0.01f}, {1, 2, 0.01f}, {0, 2, 0.01f}, 2);
  return m;
}

Rgba pixel_at(const TopDownView& view, Vec2 world) {
  const Vec2 p = view.to_pixel(world);
  return view.image.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

TEST(TopDown, HigherSurfacesWinAndAreColouredByHeight) {
  TopDownOptions options;
  options.max_size = 200;
  const TopDownView view = render_top_down(scene(), options);
  EXPECT_EQ(view.image.width, view.image.height);  // square model
  const Rgba floor = pixel_at(view, {3, 5}), block = pixel_at(view, {7, 7});
  // Heights 0 and 3 sit at the two ends of the colour map: dark purple vs yellow.
  EXPECT_GT(static_cast<int>(block[0]) + block[1], static_cast<int>(floor[0]) + floor[1] + 200);
  EXPECT_EQ(pixel_at(view, {0.5, 1}), options.exit_colour);
  // Outside the model is background.
  EXPECT_EQ(view.image.at(1, 1), options.background);
}

TEST(TopDown, WorldToPixelMapsTheModelCornersInsideTheMargin) {
  TopDownOptions options;
  options.max_size = 216;
  options.margin = 8;
  const TopDownView view = render_top_down(scene(), options);
  EXPECT_NEAR(view.metres_per_pixel, 10.0 / 200, 1e-12);
  const Vec2 top_left = view.to_pixel({0, 10}), bottom_right = view.to_pixel({10, 0});
  EXPECT_NEAR(top_left.x(), 8, 1e-9);
  EXPECT_NEAR(top_left.y(), 8, 1e-9);
  EXPECT_NEAR(bottom_right.x(), 208, 1e-9);
  EXPECT_NEAR(bottom_right.y(), 208, 1e-9);
}

TEST(TopDown, RejectsBadOptionsAndEmptyMeshes) {
  TopDownOptions options;
  options.max_size = 4;
  EXPECT_THROW(render_top_down(scene(), options), std::invalid_argument);
  EXPECT_THROW(render_top_down(mesh::TriangleMesh{}, {}), std::invalid_argument);
}

TEST(Colormap, EndsAndClamping) {
  EXPECT_EQ(viridis(0), (Rgba{68, 1, 84, 255}));
  EXPECT_EQ(viridis(1), (Rgba{253, 231, 37, 255}));
  EXPECT_EQ(viridis(-5), viridis(0));
  EXPECT_EQ(viridis(7), viridis(1));
  EXPECT_EQ(shade({100, 200, 50, 255}, 0.5), (Rgba{50, 100, 25, 255}));
}

}  // namespace
}  // namespace throng::render
