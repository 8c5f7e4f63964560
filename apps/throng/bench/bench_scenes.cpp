// `throng bench scenes|open|city|evac` and `throng bench --compare A B`:
// whole scenes (spawn, plan, neighbours, local model, integrate) for a fixed
// number of steps; steps/s from the median step, and microseconds per
// agent-step per phase.
#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/timer.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_overrides.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene_runtime.hpp"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sys/resource.h>

namespace throng::app {
namespace {

std::vector<std::filesystem::path> suite_scenes(const std::string& suite) {
  const std::filesystem::path dir = std::filesystem::path(THRONG_DEFAULT_SOURCE_DIR) / "scenes";
  std::vector<std::string> names;
  if (suite == "scenes") names = {"evac-1k", "stadium", "city-10k", "city-100k"};
  if (suite == "open") names = {"circle-1k", "four-streams", "back-and-forth-80", "dense-10k", "dense-100k"};
  if (suite == "city") names = {"city-10k", "city-100k", "city-250k"};
  if (suite == "evac") names = {"evac-500", "evac-1k"};
  std::vector<std::filesystem::path> out;
  for (const std::string& n : names) out.push_back(dir / (n + ".toml"));
  return out;
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

struct PhaseSamples {
  std::vector<double> total, spawning, planning, neighbours, local_model, integration;
  void add(const runtime::StepTimes& t) {
    total.push_back(t.total());
    spawning.push_back(t.spawning_s);
    planning.push_back(t.planning_s);
    neighbours.push_back(t.neighbours_s);
    local_model.push_back(t.avoidance_s);
    integration.push_back(t.integration_s);
  }
};

nlohmann::json bench_scene(const std::filesystem::path& file, int threads, int steps, const BenchOptions& o) {
  scenario::SceneSpec scene = scenario::read_scene(file);
  scenario::SceneOverrides overrides;
  overrides.threads = threads;
  scenario::apply_overrides(scene, overrides);
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  Stopwatch setup;
  scenario::WorldOptions world_options;
  if (o.cache_dir) world_options.cache_dir = *o.cache_dir;
  const std::unique_ptr<scenario::SceneWorld> world = scenario::prepare_world(scene, world_options);
  const std::unique_ptr<runtime::Simulation> simulation =
      scenario::make_simulation(scene, *world, {.count_collisions = false});
  runtime::Simulation& sim = *simulation;
  const double setup_s = setup.seconds();
  PhaseSamples samples;
  std::vector<double> agents;
  for (int s = 0; s < steps && !sim.finished(); ++s) {
    const runtime::StepReport report = sim.step();
    samples.add(report.times);
    agents.push_back(static_cast<double>(report.in_crowd));
  }
  const double mean_agents = std::max(1.0, mean(agents));
  const double step_s = median(samples.total);
  const auto us = [&](const std::vector<double>& v) { return 1e6 * median(v) / mean_agents; };
  nlohmann::json j;
  j["scene"] = scene.name;
  j["file"] = file.string();
  j["threads"] = threads;
  j["agents"] = sim.counts().to_spawn;
  j["mean_agents_in_crowd"] = mean_agents;
  j["steps"] = samples.total.size();
  j["setup_s"] = setup_s;
  j["median_step_ms"] = 1e3 * step_s;
  j["steps_per_s"] = step_s > 0 ? 1.0 / step_s : 0.0;
  j["us_per_agent_step"] = {{"total", us(samples.total)},        {"spawning", us(samples.spawning)},
                            {"planning", us(samples.planning)},  {"neighbours", us(samples.neighbours)},
                            {"local_model", us(samples.local_model)}, {"integration", us(samples.integration)}};
  j["peak_rss_mib"] = peak_rss_mib();
  return j;
}

void print_header() {
  std::printf("%-18s %3s %7s %6s %9s %9s %8s %8s %8s %8s %8s %8s\n", "scene", "thr", "agents", "steps", "ms/step",
              "steps/s", "us/a-st", "plan", "neigh", "local", "integr", "RSS MiB");
}

void print_row(const nlohmann::json& r) {
  const nlohmann::json& u = r["us_per_agent_step"];
  std::printf("%-18s %3d %7zu %6zu %9.3f %9.1f %8.3f %8.3f %8.3f %8.3f %8.3f %8.0f\n",
              r["scene"].get<std::string>().c_str(), r["threads"].get<int>(), r["agents"].get<std::size_t>(),
              r["steps"].get<std::size_t>(), r["median_step_ms"].get<double>(), r["steps_per_s"].get<double>(),
              u["total"].get<double>(), u["planning"].get<double>(), u["neighbours"].get<double>(),
              u["local_model"].get<double>(), u["integration"].get<double>(), r["peak_rss_mib"].get<double>());
  std::fflush(stdout);
}

nlohmann::json read_report(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read the report");
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object() || !j.contains("runs") || !j["runs"].is_array())
      throw InputError(path, "not a `throng bench scenes` report (no \"runs\" array)");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not JSON: ") + e.what());
  }
}

}  // namespace

int run_bench_scenes(const BenchOptions& o) {
  const std::vector<std::filesystem::path> files = o.scenes.empty() ? suite_scenes(o.suite) : o.scenes;
  const std::vector<int> thread_counts = o.threads.empty() ? std::vector<int>{2} : o.threads;
  const int steps = o.steps > 0 ? o.steps : 100;
  nlohmann::json runs = nlohmann::json::array();
  print_header();
  for (const std::filesystem::path& file : files)
    for (const int threads : thread_counts) {
      nlohmann::json r = bench_scene(file, threads, steps, o);
      print_row(r);
      runs.push_back(std::move(r));
    }
  if (o.json) {
    nlohmann::json report;
    report["suite"] = o.scenes.empty() ? o.suite : "files";
    report["steps"] = steps;
    report["note"] = "medians over steps; collisions not counted; whole step otherwise";
    report["runs"] = runs;
    write_text_file(*o.json, report.dump(2) + "\n");
  }
  return exit_ok;
}

int run_bench_compare(const BenchOptions& o) {
  if (o.compare.size() != 2) throw UsageError{"--compare needs two JSON reports"};
  const nlohmann::json a = read_report(o.compare[0]), b = read_report(o.compare[1]);
  std::map<std::pair<std::string, int>, nlohmann::json> before;
  for (const nlohmann::json& r : a["runs"]) before[{r["scene"].get<std::string>(), r["threads"].get<int>()}] = r;
  std::printf("B / A (B: %s, A: %s); speed-up = steps/s ratio, phases as time ratios (< 1: B faster)\n",
              o.compare[1].string().c_str(), o.compare[0].string().c_str());
  std::printf("%-18s %3s %10s %10s %10s %8s %8s %8s %8s\n", "scene", "thr", "A steps/s", "B steps/s", "speed-up",
              "plan", "neigh", "local", "integr");
  for (const nlohmann::json& r : b["runs"]) {
    const auto it = before.find({r["scene"].get<std::string>(), r["threads"].get<int>()});
    if (it == before.end()) continue;
    const nlohmann::json& old = it->second;
    const auto ratio = [&](const char* phase) {
      const double x = old["us_per_agent_step"][phase].get<double>();
      return x > 0 ? r["us_per_agent_step"][phase].get<double>() / x : 0.0;
    };
    const double sa = old["steps_per_s"].get<double>(), sb = r["steps_per_s"].get<double>();
    std::printf("%-18s %3d %10.1f %10.1f %10.2f %8.2f %8.2f %8.2f %8.2f\n", r["scene"].get<std::string>().c_str(),
                r["threads"].get<int>(), sa, sb, sa > 0 ? sb / sa : 0.0, ratio("planning"), ratio("neighbours"),
                ratio("local_model"), ratio("integration"));
  }
  return exit_ok;
}

}  // namespace throng::app
