#pragma once
// Frames of a crowd: one run's scene drawn once, then every frame's agents
// coloured by the chosen mode, seen by the chosen camera, with a time stamp
// and a legend burnt in. Serves `throng render` (frames read back from
// trajectories.bin) and `throng run --frames` (frames from the live run).

#include "throng/mesh/triangle_mesh.hpp"
#include "throng/render/camera.hpp"
#include "throng/render/frame_renderer.hpp"
#include "throng/render/frame_sink.hpp"
#include "throng/scenario/render_spec.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/output/trajectory_file.hpp"

#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace throng::render {

// The agents' colour under each mode, for one frame. `table` is indexed by
// agent id (the trajectory footer or Simulation::agent_table()).
std::vector<Rgba> agent_colours(scenario::ColourMode mode, const output::TrajectoryFrame& frame,
                                std::span<const output::TrajectoryAgent> table);

// Local density at each agent of the frame: agents (itself included) whose
// centres lie within 1 m, per π m² [1/m²].
std::vector<double> local_densities(const output::TrajectoryFrame& frame);

// Colours used by the `stuck` mode.
inline constexpr Rgba kMovingColour{96, 128, 176, 255};
inline constexpr Rgba kStandingColour{245, 160, 30, 255};
inline constexpr Rgba kStuckColour{220, 30, 30, 255};
inline constexpr Rgba kFollowedColour{255, 255, 255, 255};  // the follow camera's agent
inline constexpr double kSpeedScaleMax = 2.0;               // [m/s] top of the speed colour bar
inline constexpr double kDensityScaleMax = 6.0;             // [1/m²] top of the density colour bar

struct CrowdScene {
  const scenario::SceneWorld* world = nullptr;
  const mesh::TriangleMesh* model = nullptr;  // may be null
  Aabb2 bounds;                               // what a top camera shows by default
  std::string name;                           // in the caption
  std::vector<std::string> exit_names;        // for the exit legend
};

class CrowdRenderer {
 public:
  // Throws std::invalid_argument for a size or supersampling out of range,
  // std::runtime_error when no GL context can be made.
  CrowdRenderer(const CrowdScene& scene, const scenario::RenderSpec& spec);
  ~CrowdRenderer();

  // Draws the frame and queues it on the sink; downsampling and the legend
  // happen on the sink's worker.
  void render(const output::TrajectoryFrame& frame, std::span<const output::TrajectoryAgent> table,
              FrameSink& sink);
  // The same, finished here: for tests and single pictures.
  Image render_image(const output::TrajectoryFrame& frame, std::span<const output::TrajectoryAgent> table);

  // The camera of the last frame drawn.
  const CameraView& camera() const { return camera_; }
  std::string gl_description() const { return renderer_.gl_description(); }

 private:
  Image draw(const output::TrajectoryFrame& frame, std::span<const output::TrajectoryAgent> table,
             FinishFrame& finish);
  void update_camera(const output::TrajectoryFrame& frame);
  void update_trails(const output::TrajectoryFrame& frame);

  CrowdScene scene_;
  scenario::RenderSpec spec_;
  FrameRenderer renderer_;
  CameraView camera_;
  double z_min_ = 0, z_max_ = 3, scene_size_ = 10;
  Vec2 follow_heading_{0, 1};
  bool have_camera_ = false;
  bool checked_first_frame_ = false;
  std::unordered_map<std::uint32_t, std::vector<Vec3f>> trails_;
};

}  // namespace throng::render
