// `throng run SCENE`: read the scene, prepare its world (bake or cache),
// step the crowd until the scene's stop condition, write the run directory.
#include "cli_support.hpp"
#include "commands.hpp"
#include "render_setup.hpp"
#include "run_picture.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/progress.hpp"
#include "throng/core/timer.hpp"
#include "throng/render/run_plots.hpp"
#include "throng/output/run_recorder.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_overrides.hpp"
#include "throng/scenario/scene_runtime.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/runtime/simulation.hpp"

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>

namespace throng::app {
namespace {

std::string timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", &utc);
  return text;
}

scenario::SceneOverrides overrides_of(const RunOptions& o) {
  scenario::SceneOverrides v;
  v.threads = o.threads;
  v.seed = o.seed;
  v.max_steps = o.max_steps;
  v.agents = o.agents;
  if (o.local_model) {
    try {
      v.local_model = crowd::parse_local_model(*o.local_model);
    } catch (const std::invalid_argument&) {
      throw UsageError{"--model: unknown local model '" + *o.local_model +
                       "' (clearpath1, clearpath2, orca, reactive)"};
    }
  }
  return v;
}

void print_summary(const runtime::Simulation& sim, const std::string& scene, const std::filesystem::path& dir,
                   double wall_s) {
  const runtime::RunCounts& c = sim.counts();
  const runtime::RunMetrics& m = sim.metrics();
  std::printf("%s: %zu agents spawned, %zu exited, %zu stuck, %zu remaining after %llu steps (%.1f s simulated)\n",
              scene.c_str(), c.spawned, c.exited, c.stuck, c.remaining,
              static_cast<unsigned long long>(sim.steps()), sim.time_s());
  if (sim.evacuation_time_s() >= 0) std::printf("  evacuation time   %.1f s\n", sim.evacuation_time_s());
  std::printf("  collisions        %zu pair-steps, %zu wall penetrations\n", m.collisions, m.wall_penetrations);
  std::printf("  mean speed        %.2f m/s\n", m.mean_speed_mps());
  std::printf("  wall time         %.2f s, %.0f steps/s\n", wall_s,
              wall_s > 0 ? static_cast<double>(sim.steps()) / wall_s : 0.0);
  std::printf("  run directory     %s\n", dir.string().c_str());
}

}  // namespace

int run_run(const RunOptions& o) {
  scenario::SceneSpec scene = scenario::read_scene(o.scene);
  scenario::apply_overrides(scene, overrides_of(o));
  std::unique_ptr<tbb::global_control> threads;
  if (scene.simulation.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(scene.simulation.threads));
  const std::filesystem::path dir = o.output ? *o.output : std::filesystem::path("runs") / (scene.name + "-" + timestamp());

  Stopwatch setup;
  scenario::WorldOptions world_options;
  if (o.cache_dir) world_options.cache_dir = *o.cache_dir;
  world_options.use_cache = !o.no_cache;
  world_options.status = [](const std::string& text) { log::info(text); };
  const std::unique_ptr<scenario::SceneWorld> world = scenario::prepare_world(scene, world_options);
  const std::unique_ptr<runtime::Simulation> simulation = scenario::make_simulation(scene, *world);
  runtime::Simulation& sim = *simulation;
  log::info("prepared " + std::to_string(sim.counts().to_spawn) + " agents in " + std::to_string(setup.seconds()) + " s");

  output::RunOutputOptions out;
  out.dir = dir;
  out.trajectories = scene.output.trajectories && !o.no_trajectories;
  out.csv = scene.output.csv || o.csv;
  out.sqlite = scene.output.sqlite || o.sqlite;
  out.time_series = scene.output.time_series;
  out.every = o.every ? *o.every : scene.output.every;
  if (out.every == 0) throw UsageError{"--every: must be at least 1"};
  out.density = !o.no_plots;
  output::RunRecorder recorder(sim, {scene.name, scene.file, world->navmesh_file}, out);
  sim.add_observer(recorder);

  // --frames: the crowd drawn as it moves, every render-every-th recorded frame.
  std::optional<mesh::TriangleMesh> model;
  std::unique_ptr<render::FrameSink> sink;
  std::unique_ptr<render::CrowdRenderer> renderer;
  std::uint64_t render_steps = 0;
  if (o.frames || o.view.video) {
    const scenario::RenderSpec spec = resolve_render_spec(scene, o.view);
    render_steps = out.every * spec.every;
    model = load_scene_model(scene);
    const std::filesystem::path frames_dir = o.frames ? (o.frames->empty() ? dir / "frames" : *o.frames) : "";
    sink = std::make_unique<render::FrameSink>(sink_options(
        frames_dir, o.view, spec.fps.value_or(real_time_fps(scene.simulation.dt * static_cast<double>(render_steps)))));
    // What a top camera shows: the walkable area, as trajectories.bin records it.
    Aabb2 bounds = world->bounds;
    for (const Polygon2& p : output::walkable_area(*world, sim.agents()).outer) bounds.add(p.bounds());
    renderer = std::make_unique<render::CrowdRenderer>(crowd_scene(scene, *world, model ? &*model : nullptr, bounds),
                                                       spec);
    renderer->render(sim.frame(), sim.agent_table(), *sink);
  }

  // Progress: agents done out of all when the run ends with the crowd,
  // steps out of the cap when it ends with the clock.
  const bool by_agents = scene.simulation.stop == scenario::StopCondition::all_exited && scene.simulation.max_steps == 0 &&
                         !scene.simulation.duration_s;
  std::size_t step_total = scene.simulation.max_steps;
  if (scene.simulation.duration_s) {
    const auto by_time = static_cast<std::size_t>(std::ceil(*scene.simulation.duration_s / scene.simulation.dt - 1e-9));
    step_total = step_total ? std::min(step_total, by_time) : by_time;
  }
  ProgressBar bar("run", by_agents ? sim.counts().to_spawn : step_total, by_agents ? "" : "steps");
  Stopwatch wall;
  while (!sim.finished()) {
    sim.step();  // the recorder observes it
    if (renderer && sim.steps() % render_steps == 0) renderer->render(sim.frame(), sim.agent_table(), *sink);
    if (bar.active()) {
      const double seconds = wall.seconds();
      char note[160];
      std::snprintf(note, sizeof note, "t=%.0fs %.0f steps/s %zu walking %zu stuck", sim.time_s(),
                    seconds > 0 ? static_cast<double>(sim.steps()) / seconds : 0.0, sim.counts().remaining,
                    sim.counts().stuck);
      bar.set_note(note);
      bar.update(by_agents ? sim.counts().exited : sim.steps());
    }
  }
  const double wall_s = wall.seconds();
  bar.finish();
  if (sink) sink->finish();
  const std::string summary = recorder.finish(wall_s);
  if (!o.no_plots) render::write_run_plots(recorder.series(), dir, world->walls);
  write_run_picture(sim, dir / "final.png");
  if (o.picture_box) {
    const Vec3 lo = parse_point("--picture-box", o.picture_box->substr(0, o.picture_box->find(';')));
    const Vec3 hi = parse_point("--picture-box", o.picture_box->substr(o.picture_box->find(';') + 1));
    Aabb2 view;
    view.add(Vec2(lo.x(), lo.y()));
    view.add(Vec2(hi.x(), hi.y()));
    write_run_picture(sim, dir / "final-detail.png", 1000, &view);
  }
  if (o.json)
    std::cout << summary;
  else if (log::level() != log::Level::error)
    print_summary(sim, scene.name, dir, wall_s);
  return exit_ok;
}

}  // namespace throng::app
