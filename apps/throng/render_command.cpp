// `throng render RUN_DIR`: the frames of a finished run, drawn off-screen
// (OSMesa) from its trajectories, as numbered PNGs and/or a video, plus the
// analyst's plots (density map, evacuation curve, exit flow).
#include "commands.hpp"
#include "render_setup.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/progress.hpp"
#include "throng/core/timer.hpp"
#include "throng/render/run_plots.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/output/trajectory_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

namespace throng::app {

namespace {

// The scene a run came from, as summary.json names it.
std::filesystem::path scene_of_run(const std::filesystem::path& run_dir) {
  const std::filesystem::path summary = run_dir / "summary.json";
  std::ifstream in(summary);
  if (!in) throw InputError(run_dir, "not a run directory: no summary.json (made by `throng run`)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    throw InputError(summary, "is not valid JSON");
  }
  for (const char* key : {"scene_path", "scene_file"})
    if (j.contains(key) && j[key].is_string()) {
      const std::filesystem::path p = j[key].get<std::string>();
      if (std::filesystem::exists(p)) return p;
    }
  throw InputError(summary, "names no scene file that exists (scene_path / scene_file)");
}

}  // namespace

int run_render(const RenderOptions& o) {
  const std::filesystem::path trajectories = o.run_dir / "trajectories.bin";
  if (!std::filesystem::is_directory(o.run_dir)) throw InputError(o.run_dir, "no such run directory");
  if (!std::filesystem::exists(trajectories))
    throw InputError(o.run_dir, "has no trajectories.bin (run the scene without --no-trajectories)");
  const output::TrajectoryReader reader(trajectories);
  if (reader.frame_count() == 0) throw InputError(trajectories, "holds no frames");

  const scenario::SceneSpec scene = scenario::read_scene(scene_of_run(o.run_dir));
  const scenario::RenderSpec spec = resolve_render_spec(scene, o.view);
  if (o.no_frames && !o.view.video) throw UsageError{"--no-frames: nothing to make without --video"};
  const std::filesystem::path frames_dir = o.no_frames ? std::filesystem::path{} : o.output.value_or(o.run_dir / "frames");

  scenario::WorldOptions world_options;
  if (o.cache_dir) world_options.cache_dir = *o.cache_dir;
  world_options.status = [](const std::string& text) { log::info(text); };
  const std::unique_ptr<scenario::SceneWorld> world = scenario::prepare_world(scene, world_options);
  const std::optional<mesh::TriangleMesh> model = load_scene_model(scene);

  render::CrowdScene crowd = crowd_scene(scene, *world, model ? &*model : nullptr, reader.header().bounds);
  crowd.exit_names = reader.footer().exit_names;
  const std::uint64_t total = (reader.frame_count() + spec.every - 1) / spec.every;
  const double seconds_per_frame = reader.header().dt * reader.header().every * static_cast<double>(spec.every);
  render::FrameSink sink(sink_options(frames_dir, o.view, spec.fps.value_or(real_time_fps(seconds_per_frame))));
  render::CrowdRenderer renderer(crowd, spec);
  log::info("rendering " + std::to_string(total) + " frames at " + std::to_string(spec.width) + "x" +
            std::to_string(spec.height) + " with " + renderer.gl_description());

  ProgressBar bar("render", total, "frames");
  Stopwatch wall;
  for (std::uint64_t i = 0, k = 0; i < reader.frame_count(); i += spec.every, ++k) {
    renderer.render(reader.frame(i), reader.footer().agents, sink);
    if (bar.active()) {
      char note[64];
      std::snprintf(note, sizeof note, "%.1f frames/s", static_cast<double>(k + 1) / std::max(wall.seconds(), 1e-9));
      bar.set_note(note);
      bar.update(k + 1);
    }
  }
  sink.finish();
  bar.finish();
  const double seconds = wall.seconds();
  const bool report = log::level() != log::Level::error;
  if (report)
    std::printf("rendered %llu frames (%dx%d) in %.1f s, %.1f frames/s\n", static_cast<unsigned long long>(total),
              spec.width, spec.height, seconds, seconds > 0 ? static_cast<double>(total) / seconds : 0.0);
  if (report && !frames_dir.empty()) std::printf("  frames      %s\n", (frames_dir / "frame_%06d.png").string().c_str());
  if (report && o.view.video) std::printf("  video       %s\n", o.view.video->string().c_str());
  if (!o.no_plots) {
    const std::filesystem::path plots_dir = frames_dir.empty() ? o.run_dir : frames_dir.parent_path();
    const render::RunPlotFiles plots = render::write_run_plots(o.run_dir, plots_dir.empty() ? "." : plots_dir, world->walls);
    if (report)
      for (const auto& p : plots.written) std::printf("  plot        %s\n", p.string().c_str());
  }
  return exit_ok;
}

}  // namespace throng::app
