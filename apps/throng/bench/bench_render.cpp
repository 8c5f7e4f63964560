// `throng bench render`: frames per second of the off-screen renderer at
// 1280x720 on whole scenes (Evac-1K, Stad-25K, City-100K), drawing only and
// drawing + PNG encoding (on the sink's worker), side by side in one run:
// the modes alternate round by round and the medians are reported.
#include "cli_support.hpp"
#include "commands.hpp"
#include "render_setup.hpp"

#include "throng/core/log.hpp"
#include "throng/core/timer.hpp"
#include "throng/scenario/scene_overrides.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene_runtime.hpp"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cstdio>
#include <unistd.h>

namespace throng::app {
namespace {

constexpr int kRounds = 3;
constexpr int kCapturedSteps = 6;  // frames of the crowd moving, drawn in turn

std::vector<std::filesystem::path> render_scenes() {
  const std::filesystem::path dir = std::filesystem::path(THRONG_DEFAULT_SOURCE_DIR) / "scenes";
  return {dir / "evac-1k.toml", dir / "stadium.toml", dir / "city-100k.toml"};
}

struct Mode {
  const char* name;
  bool png;
};

// Frames per second drawing `count` frames through a sink (PNGs or none).
double time_frames(render::CrowdRenderer& renderer, const std::vector<output::TrajectoryFrame>& frames,
                   const std::vector<output::TrajectoryAgent>& table, int count, const std::filesystem::path& dir) {
  render::FrameSinkOptions options;
  options.frames_dir = dir;
  render::FrameSink sink(options);
  Stopwatch watch;
  for (int i = 0; i < count; ++i) renderer.render(frames[static_cast<std::size_t>(i) % frames.size()], table, sink);
  sink.finish();
  return count / watch.seconds();
}

}  // namespace

int run_bench_render(const BenchOptions& o) {
  const std::vector<std::filesystem::path> files = o.scenes.empty() ? render_scenes() : o.scenes;
  const int threads = o.threads.empty() ? 2 : o.threads.front();
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("throng-bench-render-" + std::to_string(getpid()));
  const Mode modes[] = {{"draw", false}, {"draw+png", true}};
  nlohmann::json runs = nlohmann::json::array();
  std::printf("%-14s %7s %9s %3s %10s %12s %14s\n", "scene", "agents", "size", "ss", "frames", "draw fps", "draw+png fps");
  for (const std::filesystem::path& file : files) {
    scenario::SceneSpec scene = scenario::read_scene(file);
    scenario::SceneOverrides overrides;
    overrides.threads = threads;
    scenario::apply_overrides(scene, overrides);
    scenario::WorldOptions world_options;
    if (o.cache_dir) world_options.cache_dir = *o.cache_dir;
    const std::unique_ptr<scenario::SceneWorld> world = scenario::prepare_world(scene, world_options);
    const std::optional<mesh::TriangleMesh> model = load_scene_model(scene);
    const std::unique_ptr<runtime::Simulation> simulation =
        scenario::make_simulation(scene, *world, {.count_collisions = false});
    runtime::Simulation& sim = *simulation;
    std::vector<output::TrajectoryFrame> frames;
    for (int s = 0; s < kCapturedSteps && !sim.finished(); ++s) {
      sim.step();
      frames.push_back(sim.frame());
    }
    const std::vector<output::TrajectoryAgent> table = sim.agent_table();
    Aabb2 bounds = world->bounds;
    // The same view for every scene: from above, the whole scene (the stadium's file flies a camera path).
    scenario::RenderSpec spec = scene.render;
    spec.camera = {};
    spec.width = 1280;
    spec.height = 720;
    const int frame_count = frames.front().agents.size() > 50000 ? 20 : frames.front().agents.size() > 5000 ? 40 : 90;
    for (const int supersample : {2, 1}) {
      spec.supersample = supersample;
      render::CrowdRenderer renderer(crowd_scene(scene, *world, model ? &*model : nullptr, bounds), spec);
      time_frames(renderer, frames, table, 3, {});  // shaders compiled, buffers sized
      std::map<std::string, std::vector<double>> fps;
      for (int round = 0; round < kRounds; ++round)
        for (const Mode& m : modes)
          fps[m.name].push_back(time_frames(renderer, frames, table, frame_count, m.png ? scratch : std::filesystem::path{}));
      nlohmann::json r;
      r["scene"] = scene.name;
      r["agents"] = frames.back().agents.size();
      r["model_triangles"] = model ? model->triangle_count() : 0;
      r["width"] = spec.width;
      r["height"] = spec.height;
      r["supersample"] = supersample;
      r["frames_per_round"] = frame_count;
      r["rounds"] = kRounds;
      r["draw_fps"] = median(fps["draw"]);
      r["draw_png_fps"] = median(fps["draw+png"]);
      r["draw_fps_all"] = fps["draw"];
      r["draw_png_fps_all"] = fps["draw+png"];
      r["gl"] = renderer.gl_description();
      std::printf("%-14s %7zu %4dx%-4d %3d %10d %12.1f %14.1f\n", scene.name.c_str(), frames.back().agents.size(),
                  spec.width, spec.height, supersample, frame_count, r["draw_fps"].get<double>(),
                  r["draw_png_fps"].get<double>());
      std::fflush(stdout);
      runs.push_back(std::move(r));
    }
  }
  std::filesystem::remove_all(scratch);
  if (o.json) {
    nlohmann::json report;
    report["suite"] = "render";
    report["threads"] = threads;
    report["lp_num_threads"] = std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "";
    report["note"] = "frames/s over a round of frames incl. legend and downsampling; medians of the rounds; "
                     "draw and draw+png alternate";
    report["runs"] = runs;
    write_text_file(*o.json, report.dump(2) + "\n");
  }
  return exit_ok;
}

}  // namespace throng::app
