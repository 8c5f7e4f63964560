#include "throng/render/crowd_renderer.hpp"

#include "throng/render/colormap.hpp"
#include "throng/render/frame_check.hpp"
#include "throng/render/legend.hpp"
#include "throng/render/scene_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

namespace throng::render {

namespace {

using scenario::ColourMode;
using output::TrajectoryAgent;
using output::TrajectoryFrame;

constexpr std::size_t kMaxTrails = 200;       // agents whose walked path is drawn
constexpr std::size_t kMaxTrailPoints = 600;  // the most recent points kept per trail

double speed_of(const output::TrajectorySample& s) { return std::hypot(s.vx, s.vy); }

const TrajectoryAgent* find_agent(std::span<const TrajectoryAgent> table, std::uint32_t id) {
  if (id < table.size() && table[id].id == id) return &table[id];
  const auto it = std::lower_bound(table.begin(), table.end(), id,
                                   [](const TrajectoryAgent& a, std::uint32_t v) { return a.id < v; });
  return it != table.end() && it->id == id ? &*it : nullptr;
}

struct Legend {
  ColourMode mode;
  std::vector<LegendEntry> categories;
  std::string caption;
};

void draw_legend(Image& image, const Legend& legend) {
  const double scale = image.height / 720.0;
  draw_caption(image, Corner::top_left, legend.caption, scale);
  switch (legend.mode) {
    case ColourMode::speed:
      draw_colour_bar(image, Corner::bottom_left, viridis, 0, kSpeedScaleMax, "speed [m/s]", scale);
      break;
    case ColourMode::density:
      draw_colour_bar(image, Corner::bottom_left, density_ramp, 0, kDensityScaleMax, "local density [1/m²]", scale);
      break;
    case ColourMode::group:
      draw_category_legend(image, Corner::top_right, "group", legend.categories, scale);
      break;
    case ColourMode::exit:
      draw_category_legend(image, Corner::top_right, "exit", legend.categories, scale);
      break;
    case ColourMode::stuck:
      draw_category_legend(image, Corner::top_right, "agents", legend.categories, scale);
      break;
  }
}

std::string format_time(double t) {
  char text[64];
  const int minutes = static_cast<int>(t / 60);
  std::snprintf(text, sizeof text, "t = %d:%04.1f", minutes, t - 60.0 * minutes);
  return text;
}

}  // namespace

std::vector<double> local_densities(const TrajectoryFrame& frame) {
  // Agents hashed into 1 m cells; a disc of 1 m around each agent touches 3×3 cells.
  const auto key = [](double x, double y) {
    return (static_cast<std::int64_t>(std::floor(x)) << 32) ^ (static_cast<std::int64_t>(std::floor(y)) & 0xffffffff);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(frame.agents.size());
  for (std::uint32_t i = 0; i < frame.agents.size(); ++i) grid[key(frame.agents[i].x, frame.agents[i].y)].push_back(i);
  std::vector<double> density(frame.agents.size(), 0.0);
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    const auto& a = frame.agents[i];
    int count = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(key(static_cast<double>(a.x) + dx, static_cast<double>(a.y) + dy));
        if (it == grid.end()) continue;
        for (std::uint32_t j : it->second) {
          const double ex = static_cast<double>(frame.agents[j].x) - a.x, ey = static_cast<double>(frame.agents[j].y) - a.y;
          if (ex * ex + ey * ey <= 1.0) ++count;
        }
      }
    density[i] = count / M_PI;
  }
  return density;
}

std::vector<Rgba> agent_colours(ColourMode mode, const TrajectoryFrame& frame, std::span<const TrajectoryAgent> table) {
  std::vector<Rgba> colours(frame.agents.size());
  std::vector<double> density;
  if (mode == ColourMode::density) density = local_densities(frame);
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    const auto& s = frame.agents[i];
    const TrajectoryAgent* agent = find_agent(table, s.id);
    switch (mode) {
      case ColourMode::speed:
        colours[i] = viridis(speed_of(s) / kSpeedScaleMax);
        break;
      case ColourMode::density:
        colours[i] = density_ramp(density[i] / kDensityScaleMax);
        break;
      case ColourMode::group:
        colours[i] = category_colour(agent ? agent->group : 0);
        break;
      case ColourMode::exit:
        colours[i] = agent && agent->exit >= 0 ? category_colour(static_cast<std::size_t>(agent->exit))
                                               : Rgba{150, 150, 150, 255};
        break;
      case ColourMode::stuck:
        if (agent && agent->fate == output::AgentFate::stuck && frame.step >= agent->end_step)
          colours[i] = kStuckColour;
        else
          colours[i] = speed_of(s) < 0.1 ? kStandingColour : kMovingColour;
        break;
    }
  }
  return colours;
}

CrowdRenderer::CrowdRenderer(const CrowdScene& scene, const scenario::RenderSpec& spec)
    : scene_(scene),
      spec_(spec),
      renderer_((spec.width >= 16 && spec.width <= 8192 && spec.height >= 16 && spec.height <= 8192)
                    ? spec.width
                    : throw std::invalid_argument("image size " + std::to_string(spec.width) + "x" +
                                                  std::to_string(spec.height) + " is out of 16..8192"),
                spec.height,
                (spec.supersample >= 1 && spec.supersample <= 4)
                    ? spec.supersample
                    : throw std::invalid_argument("supersampling " + std::to_string(spec.supersample) +
                                                  " is out of 1..4")) {
  renderer_.set_scene(build_static_scene(*scene.world, scene.model, spec.overlays));
  z_min_ = scene.world->floor_z;
  z_max_ = z_min_ + 3;
  if (scene.model) {
    const Aabb3 b = scene.model->bounds();
    z_min_ = std::min(z_min_, b.min.z());
    z_max_ = std::max(z_max_, b.max.z());
  }
  const Vec2 size = scene_.bounds.size();
  scene_size_ = std::max({size.x(), size.y(), z_max_ - z_min_, 1.0});
}

CrowdRenderer::~CrowdRenderer() = default;

void CrowdRenderer::update_camera(const TrajectoryFrame& frame) {
  const scenario::CameraSpec& c = spec_.camera;
  const int w = spec_.width, h = spec_.height;
  switch (c.kind) {
    case scenario::CameraKind::top:
      camera_ = top_view(c.box.value_or(scene_.bounds), z_min_, z_max_, w, h);
      break;
    case scenario::CameraKind::perspective:
      if (!c.keyframes.empty()) {
        const scenario::CameraKeyframe k = camera_on_path(c.keyframes, frame.time_s);
        camera_ = perspective_view(k.eye, k.target, k.fov_deg, scene_size_, w, h);
      } else {
        const Vec2 centre = scene_.bounds.center();
        const Vec3 target = c.target.value_or(Vec3(centre.x(), centre.y(), z_min_));
        const Vec3 eye = c.eye.value_or(target + Vec3(-0.2 * scene_size_, -0.65 * scene_size_, 0.5 * scene_size_));
        camera_ = perspective_view(eye, target, c.fov_deg, scene_size_, w, h);
      }
      break;
    case scenario::CameraKind::follow: {
      const auto it = std::lower_bound(frame.agents.begin(), frame.agents.end(), c.agent,
                                       [](const output::TrajectorySample& s, std::uint32_t id) { return s.id < id; });
      if (it != frame.agents.end() && it->id == c.agent) {
        const Vec2 v(it->vx, it->vy);
        // Turn with the agent, but not with every sidestep.
        if (v.norm() > 0.1) follow_heading_ = (0.85 * follow_heading_ + 0.15 * v.normalized()).normalized();
        camera_ = follow_view(Vec3(it->x, it->y, it->z), follow_heading_, c.follow_distance_m, c.follow_height_m,
                              c.fov_deg, scene_size_, w, h);
      } else if (!have_camera_) {
        // Not in the crowd (yet): look at the whole scene from the south.
        const Vec2 centre = scene_.bounds.center();
        const Vec3 target(centre.x(), centre.y(), z_min_);
        camera_ = perspective_view(target + Vec3(0, -0.9 * scene_size_, 0.7 * scene_size_), target, c.fov_deg,
                                   scene_size_, w, h);
      }
      break;
    }
  }
  have_camera_ = true;
}

void CrowdRenderer::update_trails(const TrajectoryFrame& frame) {
  if (!spec_.overlays.paths) return;
  ColouredPrimitives lines;
  for (const auto& s : frame.agents) {
    auto it = trails_.find(s.id);
    if (it == trails_.end()) {
      if (trails_.size() >= kMaxTrails) continue;
      it = trails_.emplace(s.id, std::vector<Vec3f>{}).first;
    }
    auto& trail = it->second;
    trail.push_back(Vec3f(s.x, s.y, s.z + 0.05f));
    if (trail.size() > kMaxTrailPoints) trail.erase(trail.begin(), trail.begin() + kMaxTrailPoints / 4);
  }
  for (const auto& [id, trail] : trails_) {
    Rgba c = category_colour(id);
    c[3] = 200;
    for (std::size_t i = 1; i < trail.size(); ++i) {
      lines.add(trail[i - 1], c);
      lines.add(trail[i], c);
    }
  }
  renderer_.set_dynamic_lines(lines);
}

Image CrowdRenderer::draw(const TrajectoryFrame& frame, std::span<const TrajectoryAgent> table, FinishFrame& finish) {
  update_camera(frame);
  update_trails(frame);
  const std::vector<Rgba> colours = agent_colours(spec_.colour, frame, table);
  std::vector<AgentInstance> agents(frame.agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& s = frame.agents[i];
    const TrajectoryAgent* a = find_agent(table, s.id);
    agents[i] = {s.x, s.y, s.z, a ? a->radius : 0.25f, colours[i]};
  }
  const bool following = spec_.camera.kind == scenario::CameraKind::follow;
  if (following)
    for (std::size_t i = 0; i < agents.size(); ++i)
      if (frame.agents[i].id == spec_.camera.agent) agents[i].colour = kFollowedColour;
  AgentStyle style;
  style.shape = camera_.orthographic ? AgentShape::disc : AgentShape::cylinder;
  // Seen from far away (a body under ~2 pixels across at the scene's centre), a cylinder is a dot: discs do.
  const Vec2 centre = scene_.bounds.center();
  if (!camera_.orthographic && camera_.pixels_per_metre(Vec3(centre.x(), centre.y(), z_min_)) * 0.5 < 2.0)
    style.shape = AgentShape::disc;
  Image raw = renderer_.draw(camera_, agents, style);
  if (!checked_first_frame_) {
    // A scene always has a floor or walls to draw: a flat first frame means a broken context or camera.
    if (const std::string why = blank_frame_reason(raw); !why.empty())
      throw std::runtime_error("the first frame came out blank (" + why + "): check the camera (" +
                               std::string(scenario::name(spec_.camera.kind)) + ") and the OpenGL driver (" +
                               renderer_.gl_description() + ")");
    checked_first_frame_ = true;
  }

  Legend legend;
  legend.mode = spec_.colour;
  legend.caption = format_time(frame.time_s) + "   " + std::to_string(frame.agents.size()) + " agents   " + scene_.name;
  if (following) legend.caption += "   following agent " + std::to_string(spec_.camera.agent) + " (white)";
  if (spec_.colour == ColourMode::group) {
    std::set<std::uint32_t> groups;
    for (const TrajectoryAgent& a : table) groups.insert(a.group);
    for (std::uint32_t g : groups) legend.categories.push_back({category_colour(g), "group " + std::to_string(g)});
  } else if (spec_.colour == ColourMode::exit) {
    for (std::size_t e = 0; e < scene_.exit_names.size(); ++e)
      legend.categories.push_back({category_colour(e), scene_.exit_names[e]});
    legend.categories.push_back({{150, 150, 150, 255}, "not out"});
  } else if (spec_.colour == ColourMode::stuck) {
    legend.categories = {{kMovingColour, "walking"}, {kStandingColour, "standing (< 0.1 m/s)"}, {kStuckColour, "stuck"}};
  }
  finish = [legend = std::move(legend)](Image&& image) {
    Image out = std::move(image);
    draw_legend(out, legend);
    return out;
  };
  return raw;
}

void CrowdRenderer::render(const TrajectoryFrame& frame, std::span<const TrajectoryAgent> table, FrameSink& sink) {
  FinishFrame finish;
  Image raw = draw(frame, table, finish);
  sink.submit(std::move(raw), std::move(finish));
}

Image CrowdRenderer::render_image(const TrajectoryFrame& frame, std::span<const TrajectoryAgent> table) {
  FinishFrame finish;
  Image raw = draw(frame, table, finish);
  return finish(std::move(raw));
}

}  // namespace throng::render
