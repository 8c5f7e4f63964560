// The plan view of a run's last state: walls, exits, and every agent in the
// crowd as a disc (blue walking, red stuck, grey standing at its goal).
#include "run_picture.hpp"

#include "throng/render/canvas.hpp"
#include "throng/render/image.hpp"

namespace throng::app {

void write_run_picture(const runtime::Simulation& sim, const std::filesystem::path& path, int max_size,
                       const Aabb2* view) {
  const runtime::World& world = sim.world();
  const crowd::AgentState& agents = sim.agents();
  Aabb2 box = world.bounds;
  for (std::size_t i = 0; i < agents.size(); ++i) box.add(Vec2(agents.px[i], agents.py[i]));
  if (box.empty()) box.add(Vec2::Zero());
  if (view) box = *view;
  render::Canvas canvas(box, max_size, {255, 255, 255, 255}, 12, 2);
  if (!world.open())
    for (const navmesh::ConvexCell& cell : world.navmesh->cells.cells) {
      std::vector<Vec2> loop;
      for (const std::uint32_t v : cell.vertices) loop.push_back(world.navmesh->cells.vertices[v]);
      canvas.fill_polygon(loop, {232, 236, 242, 255});
    }
  for (const runtime::GoalSite& goal : world.goals)
    canvas.fill_polygon(goal.area.vertices, goal.kind == runtime::GoalKind::exit ? render::Rgba{60, 190, 90, 255}
                                                                                   : render::Rgba{240, 200, 60, 255});
  const double wall_px = std::max(1.0, 0.1 / canvas.metres_per_pixel());
  for (const Segment2& w : world.walls) canvas.line(w.a, w.b, wall_px, {40, 40, 40, 255});
  const std::vector<std::pair<std::uint32_t, Vec2>> stuck = sim.stuck_agents();
  std::vector<char> is_stuck;
  for (const auto& [id, p] : stuck) {
    if (is_stuck.size() <= id) is_stuck.resize(id + 1, 0);
    is_stuck[id] = 1;
  }
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::uint32_t id = agents.id[i].value;
    const bool red = id < is_stuck.size() && is_stuck[id];
    const render::Rgba colour = red ? render::Rgba{220, 40, 40, 255} : render::Rgba{40, 90, 200, 255};
    canvas.disc(Vec2(agents.px[i], agents.py[i]), std::max(1.0, agents.radius[i] / canvas.metres_per_pixel()), colour);
  }
  render::write_png(canvas.finish(), path);
}

}  // namespace throng::app
