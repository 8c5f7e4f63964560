// `throng bench avoid`: the local models on the ClearPath paper's open
// scenarios, run by the runtime with RVO2's benchmark rule for preferred
// velocities and no speed-density cap, side by side in one run: per-step time (median, with the
// neighbour / avoidance / integration breakdown) for each thread count, and
// the collisions each model lets through.
#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/progress.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/open_scenarios.hpp"
#include "throng/render/canvas.hpp"
#include "throng/render/colormap.hpp"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace throng::app {
namespace {

struct AvoidRun {
  std::string scenario, model, graph;
  int threads = 1;
  std::size_t agents = 0, steps = 0, arrived = 0;
  bool all_arrived = false;
  double arrival_time_s = -1;  // when the last agent arrived, -1 if not all did
  double step_ms = 0, neighbours_ms = 0, avoidance_ms = 0, integration_ms = 0;  // medians
  std::size_t collision_pair_steps = 0, max_pairs = 0, wall_penetrations = 0;
  double max_penetration_m = 0;
  std::size_t infeasible = 0, slowed = 0;
};

// Every agent's path, sampled every few steps, coloured by the agent's
// starting angle around the crowd's centre (so streams and swirls show),
// with the final positions as discs.
class TrajectoryPicture {
 public:
  explicit TrajectoryPicture(std::size_t every) : every_(every) {}
  void sample(const crowd::AgentState& agents, std::size_t step) {
    if (step % every_ != 0) return;
    if (paths_.empty()) {
      paths_.resize(agents.size());
      Vec2 centre = Vec2::Zero();
      for (std::size_t i = 0; i < agents.size(); ++i) centre += Vec2(agents.px[i], agents.py[i]);
      centre /= std::max<double>(1, static_cast<double>(agents.size()));
      for (std::size_t i = 0; i < agents.size(); ++i)
        hue_.push_back((std::atan2(agents.py[i] - centre.y(), agents.px[i] - centre.x()) + 3.141592653589793) /
                       (2 * 3.141592653589793));
    }
    for (std::size_t i = 0; i < agents.size() && i < paths_.size(); ++i) {
      paths_[i].emplace_back(agents.px[i], agents.py[i]);
    }
  }
  void write(const std::filesystem::path& path, double radius) const {
    Aabb2 box;
    for (const auto& p : paths_)
      for (const Vec2& q : p) box.add(q);
    if (box.empty()) return;
    render::Canvas canvas(box, 1000, {255, 255, 255, 255}, 12, 2);
    const double width = std::max(0.6, 0.3 * radius / canvas.metres_per_pixel());
    for (std::size_t i = 0; i < paths_.size(); ++i) {
      const render::Rgba c = render::viridis(hue_[i]);
      const render::Rgba faint{c[0], c[1], c[2], 90};
      for (std::size_t k = 1; k < paths_[i].size(); ++k) canvas.line(paths_[i][k - 1], paths_[i][k], width, faint);
    }
    for (std::size_t i = 0; i < paths_.size(); ++i)
      if (!paths_[i].empty())
        canvas.disc(paths_[i].back(), std::max(1.0, radius / canvas.metres_per_pixel()), render::viridis(hue_[i]));
    render::write_png(canvas.finish(), path);
  }

 private:
  std::size_t every_;
  std::vector<std::vector<Vec2>> paths_;
  std::vector<double> hue_;
};

AvoidRun run_one(const std::string& scenario_name, crowd::LocalModel model, crowd::NeighbourGraph graph, int threads,
                 std::size_t steps, bool full, bool collisions, bool simd,
                 const std::optional<std::filesystem::path>& png) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const scenario::OpenScenario scenario = scenario::make_open_scenario(scenario_name);
  const std::size_t cap = full ? scenario.step_cap : std::min(steps, scenario.step_cap);
  runtime::Parameters parameters;
  parameters.local_model = model;
  parameters.neighbour_graph = graph;
  parameters.density_speed = false;
  parameters.keep_right = false;
  parameters.preferred_velocity = runtime::PreferredVelocityRule::benchmark;
  const runtime::World world_geometry = scenario::open_world(scenario);
  runtime::Simulation sim(scenario::open_runtime_spec(scenario, parameters), world_geometry,
                            {.count_collisions = collisions, .simd = simd});
  const auto all_arrived = [&] { return sim.counts().exited == sim.counts().to_spawn; };

  AvoidRun run;
  run.scenario = scenario_name;
  run.model = std::string(crowd::to_string(model));
  run.graph = std::string(crowd::to_string(graph));
  run.threads = threads;
  run.agents = sim.agents().size();
  std::vector<double> total, neighbours, avoidance, integration;
  ProgressBar bar(scenario_name + " " + run.model + " " + std::to_string(threads) + "t", cap, "steps");
  const std::size_t warmup = std::min<std::size_t>(20, cap / 10);
  TrajectoryPicture picture(std::max<std::size_t>(1, cap / 400));
  if (png) picture.sample(sim.agents(), 0);
  while (sim.steps() < cap && !(full && all_arrived())) {
    const runtime::StepReport r = sim.step();
    if (png) picture.sample(sim.agents(), sim.steps());
    if (r.step > warmup) {
      const runtime::StepTimes& times = r.times;
      neighbours.push_back(times.neighbours_s * 1e3);
      avoidance.push_back(times.avoidance_s * 1e3);
      integration.push_back(times.integration_s * 1e3);
      total.push_back((times.neighbours_s + times.avoidance_s + times.integration_s) * 1e3);
    }
    run.collision_pair_steps += r.collisions.pairs;
    run.max_pairs = std::max(run.max_pairs, r.collisions.pairs);
    run.max_penetration_m = std::max(run.max_penetration_m, r.collisions.max_penetration_m);
    run.wall_penetrations += r.collisions.wall_penetrations;
    run.infeasible += r.avoidance.infeasible;
    run.slowed += r.avoidance.slowed;
    if (all_arrived() && run.arrival_time_s < 0) run.arrival_time_s = sim.time_s();
    bar.update(sim.steps());
  }
  bar.finish();
  run.steps = sim.steps();
  run.arrived = sim.counts().exited;
  run.all_arrived = all_arrived();
  run.step_ms = median(total);
  run.neighbours_ms = median(neighbours);
  run.avoidance_ms = median(avoidance);
  run.integration_ms = median(integration);
  if (png) {
    const double radius = sim.agents().empty() ? 0.5 : sim.agents().radius[0];
    picture.write(*png / (scenario_name + "-" + run.model + "-" + run.graph + "-" + std::to_string(threads) + "t.png"), radius);
  }
  return run;
}

nlohmann::json to_json(const AvoidRun& r) {
  return {{"scenario", r.scenario},
          {"model", r.model},
          {"graph", r.graph},
          {"threads", r.threads},
          {"agents", r.agents},
          {"steps", r.steps},
          {"arrived", r.arrived},
          {"all_arrived", r.all_arrived},
          {"arrival_time_s", r.arrival_time_s < 0 ? nlohmann::json() : nlohmann::json(r.arrival_time_s)},
          {"step_ms_median", r.step_ms},
          {"steps_per_s", r.step_ms > 0 ? 1e3 / r.step_ms : 0.0},
          {"us_per_agent_step", r.agents ? r.step_ms * 1e3 / static_cast<double>(r.agents) : 0.0},
          {"neighbours_ms_median", r.neighbours_ms},
          {"avoidance_ms_median", r.avoidance_ms},
          {"integration_ms_median", r.integration_ms},
          {"collision_pair_steps", r.collision_pair_steps},
          {"collisions_per_step", r.steps ? static_cast<double>(r.collision_pair_steps) / static_cast<double>(r.steps) : 0.0},
          {"max_colliding_pairs", r.max_pairs},
          {"max_penetration_m", r.max_penetration_m},
          {"wall_penetrations", r.wall_penetrations},
          {"infeasible_solves", r.infeasible},
          {"clearance_slowed", r.slowed}};
}

}  // namespace

int run_bench_avoid(const BenchOptions& o) {
  std::vector<std::string> scenarios = o.scenarios;
  if (scenarios.empty())
    for (std::string_view s : scenario::open_scenario_names()) scenarios.emplace_back(s);
  std::vector<crowd::LocalModel> models;
  try {
    for (const std::string& m : o.local_models) models.push_back(crowd::parse_local_model(m));
    for (const std::string& s : scenarios) scenario::make_open_scenario(s);  // fail before any long run
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
  if (models.empty())
    models = {crowd::LocalModel::clearpath1, crowd::LocalModel::clearpath2, crowd::LocalModel::orca,
              crowd::LocalModel::reactive};
  crowd::NeighbourGraph graph;
  try {
    graph = crowd::parse_neighbour_graph(o.graph);
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
  if (o.png_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*o.png_dir, ec);
    if (ec || !std::filesystem::is_directory(*o.png_dir))
      throw InputError(o.png_dir->string(), "cannot create the picture directory");
  }
  std::vector<int> threads = o.threads.empty() ? std::vector<int>{1, 2} : o.threads;

  nlohmann::json report = nlohmann::json::array();
  std::printf("%-18s %-10s %3s %7s %6s %9s %8s %8s %8s %8s %9s %9s %8s %9s\n", "scenario", "model", "thr", "agents",
              "steps", "ms/step", "steps/s", "us/agent", "neigh ms", "avoid ms", "arrived", "arrive s", "coll/st",
              "max pen m");
  for (const std::string& s : scenarios)
    for (crowd::LocalModel m : models)
      for (int t : threads) {
        // Dense-100K: the first 50 steps, as the peers were measured.
        const std::size_t steps = o.steps > 0 ? static_cast<std::size_t>(o.steps) : (s == "dense-100k" ? 50 : 200);
        const AvoidRun r = run_one(s, m, graph, t, steps, o.full, !o.no_collisions, !o.scalar, o.png_dir);
        char arrive_text[32] = "-";
        if (r.arrival_time_s >= 0) std::snprintf(arrive_text, sizeof arrive_text, "%.1f", r.arrival_time_s);
        const std::string arrive = arrive_text;
        std::printf("%-18s %-10s %3d %7zu %6zu %9.3f %8.1f %8.3f %8.3f %8.3f %9zu %9s %8.2f %9.4f\n", r.scenario.c_str(),
                    r.model.c_str(), r.threads, r.agents, r.steps, r.step_ms, r.step_ms > 0 ? 1e3 / r.step_ms : 0.0,
                    r.agents ? r.step_ms * 1e3 / static_cast<double>(r.agents) : 0.0, r.neighbours_ms, r.avoidance_ms,
                    r.arrived, arrive.c_str(),
                    r.steps ? static_cast<double>(r.collision_pair_steps) / static_cast<double>(r.steps) : 0.0,
                    r.max_penetration_m);
        std::fflush(stdout);
        report.push_back(to_json(r));
      }
  if (o.json) write_text_file(*o.json, report.dump(2) + "\n");
  return exit_ok;
}

}  // namespace throng::app
