// The OpenGL frame renderer, checked on the pixels it produces: agents where
// the camera projects them, the background and a wall top in their expected
// colours, moving crowds giving different frames, and blank frames caught.
#include "throng/render/colormap.hpp"
#include "throng/render/crowd_renderer.hpp"
#include "throng/render/frame_check.hpp"
#include "throng/render/frame_renderer.hpp"
#include "throng/render/scene_drawing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace throng::render {
namespace {

int distance(Rgba a, Rgba b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

Rgba pixel(const Image& image, const Vec2& p) {
  return image.at(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

// A 20 x 10 m floor with one 4 x 1 m wall block of height 2 at x 8..12, y 6..7.
StaticScene floor_and_block(Rgba floor, Rgba block) {
  StaticScene scene;
  const auto quad = [&](Vec3f a, Vec3f b, Vec3f c, Vec3f d, Rgba colour) {
    for (const Vec3f& p : {a, b, c, a, c, d}) {
      scene.model.positions.push_back(p);
      scene.model.normals.push_back((b - a).cross(c - a).normalized());
      scene.model.colours.push_back(colour);
    }
  };
  quad({0, 0, 0}, {20, 0, 0}, {20, 10, 0}, {0, 10, 0}, floor);
  quad({8, 6, 2}, {12, 6, 2}, {12, 7, 2}, {8, 7, 2}, block);
  scene.background = {10, 20, 200, 255};
  return scene;
}

Aabb2 box(double x0, double y0, double x1, double y1) {
  Aabb2 b;
  b.add(Vec2(x0, y0));
  b.add(Vec2(x1, y1));
  return b;
}

// What the lit shader gives a face looking straight up: the colour times
// ambient + sky + the sun's share.
Rgba lit_from_above(Rgba c) {
  const double sun_z = 0.82 / std::sqrt(0.35 * 0.35 + 0.45 * 0.45 + 0.82 * 0.82);
  const double factor = 0.18 + 0.32 + 0.5 * sun_z;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(c[k] * factor));
  return c;
}

TEST(FrameRenderer, TopViewPutsAgentsWhereTheyProjectAndKeepsSceneColours) {
  const int w = 400, h = 220;
  FrameRenderer renderer(w, h, 1);
  const Rgba floor{200, 200, 200, 255}, block{250, 100, 20, 255};
  renderer.set_scene(floor_and_block(floor, block));
  const CameraView camera = top_view(box(0, 0, 20, 10), 0, 2, w, h);

  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(1, 19), y(1, 5);  // below the block
  // Random agents, kept apart so each centre pixel shows one agent.
  std::vector<AgentInstance> agents;
  for (int tries = 0; tries < 200 && agents.size() < 12; ++tries) {
    const AgentInstance a{x(rng), y(rng), 0, 0.3f, {static_cast<std::uint8_t>(20 * agents.size()), 220, 40, 255}};
    if (std::all_of(agents.begin(), agents.end(), [&](const AgentInstance& b) { return std::hypot(a.x - b.x, a.y - b.y) > 0.7f; }))
      agents.push_back(a);
  }
  ASSERT_EQ(agents.size(), 12u);

  const Image image = renderer.draw(camera, agents);
  ASSERT_EQ(image.width, w);
  ASSERT_EQ(image.height, h);
  EXPECT_EQ(blank_frame_reason(image), "");
  for (const AgentInstance& a : agents) {
    const auto p = camera.project(Vec3(a.x, a.y, a.z));
    ASSERT_TRUE(p);
    // The disc's centre shows the agent's own colour (its rim is darker), within a pixel.
    int best = 1000;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) best = std::min(best, distance(pixel(image, *p + Vec2(dx, dy)), a.colour));
    EXPECT_LE(best, 6) << "agent at " << a.x << "," << a.y;
  }
  // The frame's corner is beyond the floor: background.
  EXPECT_LE(distance(image.at(0, 0), {10, 20, 200, 255}), 3);
  // The top of the block, lit from above.
  EXPECT_LE(distance(pixel(image, *camera.project({10, 6.5, 2})), lit_from_above(block)), 6);
  EXPECT_LE(distance(pixel(image, *camera.project({15, 8.5, 0})), lit_from_above(floor)), 6);
}

TEST(FrameRenderer, SupersamplingSmoothsEdgesAndStaysAligned) {
  FrameRenderer renderer(160, 90, 2);
  renderer.set_scene(floor_and_block({200, 200, 200, 255}, {250, 100, 20, 255}));
  const CameraView camera = top_view(box(0, 0, 20, 10), 0, 2, 160, 90);
  const std::vector<AgentInstance> agents = {{5, 3, 0, 0.5f, {255, 0, 255, 255}}};
  const Image image = renderer.draw(camera, agents);
  EXPECT_EQ(image.width, 160);
  EXPECT_EQ(image.height, 90);
  EXPECT_LE(distance(pixel(image, *camera.project({5, 3, 0})), {255, 0, 255, 255}), 8);
  // The box filter: a disc's edge pixels blend the agent and the floor.
  FrameRenderer sharp(160, 90, 1);
  sharp.set_scene(floor_and_block({200, 200, 200, 255}, {250, 100, 20, 255}));
  const Image aliased = sharp.draw(camera, agents);
  const auto count_colours = [](const Image& im) {
    std::set<std::array<std::uint8_t, 4>> colours;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) colours.insert(im.at(x, y));
    return colours.size();
  };
  EXPECT_GT(count_colours(image), count_colours(aliased) + 5);
}

TEST(FrameRenderer, PerspectiveCylindersAppearWhereTheyProject) {
  const int w = 320, h = 240;
  FrameRenderer renderer(w, h, 1);
  renderer.set_scene(floor_and_block({200, 200, 200, 255}, {250, 100, 20, 255}));
  const CameraView camera = perspective_view({10, -8, 6}, {10, 4, 0}, 50, 20, w, h);
  const std::vector<AgentInstance> agents = {{6, 3, 0, 0.3f, {230, 20, 20, 255}}, {14, 2, 0, 0.3f, {20, 20, 230, 255}}};
  const Image image = renderer.draw(camera, agents, {AgentShape::cylinder});
  // Half-way up each cylinder the agent's hue dominates.
  const Rgba red = pixel(image, *camera.project({6, 3, 0.85}));
  const Rgba blue = pixel(image, *camera.project({14, 2, 0.85}));
  EXPECT_GT(red[0], red[2] + 60);
  EXPECT_GT(blue[2], blue[0] + 60);
  // Nothing at that spot without agents: the floor is grey there.
  const Image empty = renderer.draw(camera, {}, {AgentShape::cylinder});
  const Rgba floor = pixel(empty, *camera.project({6, 3, 0.85}));
  EXPECT_LT(std::abs(floor[0] - floor[2]), 20);
}

TEST(FrameRenderer, MovingCrowdGivesDifferentFramesAndStillOneIsSame) {
  FrameRenderer renderer(200, 100, 1);
  renderer.set_scene(floor_and_block({200, 200, 200, 255}, {250, 100, 20, 255}));
  const CameraView camera = top_view(box(0, 0, 20, 10), 0, 2, 200, 100);
  std::vector<AgentInstance> agents = {{3, 3, 0, 0.3f, {0, 0, 0, 255}}, {9, 2, 0, 0.3f, {0, 0, 0, 255}}};
  const Image a = renderer.draw(camera, agents);
  const Image again = renderer.draw(camera, agents);
  for (AgentInstance& agent : agents) agent.x += 1.0f;
  const Image b = renderer.draw(camera, agents);
  EXPECT_EQ(a.pixels, again.pixels);  // drawing is repeatable
  EXPECT_NE(a.pixels, b.pixels);
}

TEST(FrameCheck, BlankAndBlackFramesAreCaught) {
  EXPECT_EQ(blank_frame_reason(Image(64, 64, {0, 0, 0, 255})), "black");
  EXPECT_EQ(blank_frame_reason(Image(64, 64, {214, 222, 230, 255})), "one flat colour");
  Image some(64, 64, {214, 222, 230, 255});
  for (int x = 10; x < 30; ++x)
    for (int y = 10; y < 20; ++y) some.set(x, y, {20, 20, 20, 255});
  EXPECT_EQ(blank_frame_reason(some), "");
  EXPECT_EQ(blank_frame_reason(Image()), "empty");
}

// An open scene world: walls only, no navmesh.
scenario::SceneWorld open_world() {
  scenario::SceneWorld world;
  world.walls = {{{0, 0}, {20, 0}}, {{20, 0}, {20, 10}}, {{20, 10}, {0, 10}}, {{0, 10}, {0, 0}}};
  world.bounds = box(0, 0, 20, 10);
  scenario::GoalSite exit;
  exit.name = "east";
  exit.area.vertices = {{19, 4}, {20, 4}, {20, 6}, {19, 6}};
  world.goals.push_back(exit);
  return world;
}

output::TrajectoryFrame frame_of(std::vector<std::pair<float, float>> positions, double speed) {
  output::TrajectoryFrame f;
  f.step = 10;
  f.time_s = 1.0;
  for (std::uint32_t i = 0; i < positions.size(); ++i)
    f.agents.push_back({i, positions[i].first, positions[i].second, 0, static_cast<float>(speed), 0});
  return f;
}

TEST(CrowdRenderer, FinishedFrameHasAgentsLegendAndExit) {
  const scenario::SceneWorld world = open_world();
  CrowdScene scene;
  scene.world = &world;
  scene.bounds = world.bounds;
  scene.name = "test";
  scene.exit_names = {"east"};
  scenario::RenderSpec spec;
  spec.width = 480;
  spec.height = 270;
  CrowdRenderer renderer(scene, spec);
  const output::TrajectoryFrame frame = frame_of({{6, 5}, {10, 5}, {14, 5}}, 1.0);
  std::vector<output::TrajectoryAgent> table(3);
  for (std::uint32_t i = 0; i < 3; ++i) table[i].id = i;
  const Image image = renderer.render_image(frame, table);
  ASSERT_EQ(image.width, 480);
  const CameraView& camera = renderer.camera();
  for (const auto& s : frame.agents) {
    const Rgba expected = viridis(1.0 / kSpeedScaleMax);
    EXPECT_LE(distance(pixel(image, *camera.project({s.x, s.y, 0})), expected), 12);
  }
  // The exit's tint over the floor: greener than the floor beside it.
  const Rgba exit = pixel(image, *camera.project({19.5, 5, 0}));
  const Rgba floor = pixel(image, *camera.project({17, 8, 0}));
  EXPECT_GT(exit[1] - exit[0], floor[1] - floor[0] + 40);
  // The time stamp panel in the top-left corner is darker than the scene behind it.
  EXPECT_LT(static_cast<int>(image.at(14, 14)[0]), 120);
}

TEST(CrowdRenderer, ColourModes) {
  std::vector<output::TrajectoryAgent> table(4);
  for (std::uint32_t i = 0; i < 4; ++i) {
    table[i].id = i;
    table[i].group = i % 2;
  }
  table[3].fate = output::AgentFate::stuck;
  table[3].end_step = 5;
  table[2].exit = 1;
  output::TrajectoryFrame f = frame_of({{0, 0}, {0.5f, 0}, {0, 0.5f}, {10, 10}}, 0.0);
  f.agents[0].vx = 2.0f;  // top of the speed scale
  const auto speed = agent_colours(scenario::ColourMode::speed, f, table);
  EXPECT_EQ(speed[0], viridis(1.0));
  EXPECT_EQ(speed[1], viridis(0.0));
  const auto group = agent_colours(scenario::ColourMode::group, f, table);
  EXPECT_EQ(group[0], group[2]);
  EXPECT_NE(group[0], group[1]);
  const auto exit = agent_colours(scenario::ColourMode::exit, f, table);
  EXPECT_EQ(exit[2], category_colour(1));
  const auto stuck = agent_colours(scenario::ColourMode::stuck, f, table);
  EXPECT_EQ(stuck[3], kStuckColour);     // declared stuck at step 5, frame at step 10
  EXPECT_EQ(stuck[1], kStandingColour);  // not moving
  EXPECT_EQ(stuck[0], kMovingColour);
  // Three agents within a metre of each other, one alone.
  const auto density = local_densities(f);
  EXPECT_NEAR(density[0], 3 / M_PI, 1e-9);
  EXPECT_NEAR(density[3], 1 / M_PI, 1e-9);
}

TEST(CrowdRenderer, RejectsSizesOutOfRange) {
  const scenario::SceneWorld world = open_world();
  CrowdScene scene;
  scene.world = &world;
  scene.bounds = world.bounds;
  scenario::RenderSpec spec;
  spec.width = spec.height = 0;
  EXPECT_THROW(CrowdRenderer(scene, spec), std::invalid_argument);
  spec.width = spec.height = 100000;
  EXPECT_THROW(CrowdRenderer(scene, spec), std::invalid_argument);
}

}  // namespace
}  // namespace throng::render
