// `throng bench bake`: times every bake stage on the scene models and the
// external meshes, and Recast's build of the same meshes (the separate
// throng-recast-bake program, so Recast is never linked into throng), in one
// run, side by side; medians over --repeat runs.
#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/navmesh/bake.hpp"
#include "throng/navmesh/measure.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

namespace throng::app {

namespace {

struct BenchModel {
  std::string name;
  std::filesystem::path path;
  int recast_tile_cells = 0;  // 0: one tile
};

std::vector<BenchModel> default_models() {
  const std::filesystem::path src = THRONG_DEFAULT_SOURCE_DIR, gen = THRONG_DEFAULT_GENERATED_ASSETS,
                              ext = THRONG_DEFAULT_EXTERNAL_ASSETS;
  // The city is too large for one Recast tile at 0.3 m (24-bit span index):
  // it is tiled at 76.8 m (256 cells of 0.3 m).
  return {{"building", src / "assets/building.glb", 0}, {"stadium", gen / "stadium.glb", 0},
          {"city", gen / "city.glb", 256},             {"nav_test", ext / "nav_test.obj", 0},
          {"dungeon", ext / "dungeon.obj", 0},         {"undulating", ext / "undulating.obj", 0}};
}

std::string run_capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  pclose(pipe);
  return out;
}

struct RecastRun {
  bool ok = false;
  double seconds = 0, area = 0, largest = 0;
  int polygons = 0;
  std::string failure;
};

RecastRun run_recast(const std::string& exe, const BenchModel& m, int repeat) {
  RecastRun run;
  std::vector<double> times;
  for (int i = 0; i < repeat; ++i) {
    std::string cmd = shell_quote(exe) + " " + shell_quote(m.path.string());
    if (m.recast_tile_cells) cmd += " --tile-cells " + std::to_string(m.recast_tile_cells);
    const std::string out = run_capture(cmd + " 2>/dev/null");
    const auto j = nlohmann::json::parse(out, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      run.failure = "no output";
      return run;
    }
    run.ok = j.value("ok", false);
    if (!run.ok) {
      run.failure = j.value("failed_step", "failed");
      return run;
    }
    times.push_back(j.value("seconds", 0.0));
    run.area = j.value("area_m2", 0.0), run.largest = j.value("largest_part_area_m2", 0.0);
    run.polygons = j.value("polygons", 0);
  }
  run.seconds = median(times);
  return run;
}

}  // namespace

int run_bench(const BenchOptions& o) {
  if (!o.compare.empty()) return run_bench_compare(o);
  if (o.suite == "render") return run_bench_render(o);
  if (o.suite == "scenes" || o.suite == "open" || o.suite == "city" || o.suite == "evac" || !o.scenes.empty())
    return run_bench_scenes(o);
  if (o.suite == "path") return run_bench_path(o);
  if (o.suite == "avoid") return run_bench_avoid(o);
  if (o.suite != "bake") throw UsageError{"bench: unknown suite '" + o.suite + "' (bake, path, avoid, scenes, open, city, evac, render)"};
  std::vector<BenchModel> models = default_models();
  if (!o.models.empty()) {
    models.clear();
    for (const auto& p : o.models) models.push_back({p.stem().string(), p, 0});
  }
  const bool recast = !o.no_recast && !o.recast_exe.empty() && std::filesystem::exists(o.recast_exe);
  if (!o.no_recast && !recast) log::warning("Recast baseline not found (", o.recast_exe, "): timing Throng only");

  nlohmann::json report = nlohmann::json::array();
  std::printf("%-11s %9s %9s %7s %7s %7s %11s %11s %7s\n", "model", "throng s", "recast s", "ratio", "cells", "polys",
              "area r=.6", "recast m2", "ratio");
  for (const BenchModel& m : models) {
    const mesh::TriangleMesh model = mesh::load_model(m.path);
    std::map<std::string, std::vector<double>> stage_times;
    std::vector<double> totals;
    navmesh::NavMesh nav;
    for (int i = 0; i < o.repeat; ++i) {
      navmesh::BakeContext context;
      Stopwatch watch;
      try {
        nav = navmesh::bake(model, o.params, context);
      } catch (const InputError& e) {
        throw InputError(m.path, e.message());
      }
      totals.push_back(watch.seconds());
      for (const auto& t : context.times()) stage_times[t.stage].push_back(t.seconds);
    }
    // The area comparison keeps regions as Recast does (its region_min of 8
    // x 8 cells of 0.3 m, no share of the largest), so both count the same
    // islands and roofs; only then are the two areas comparable.
    navmesh::BakeParams like_recast = o.params;
    like_recast.min_region_area = 8 * 8 * 0.3 * 0.3;
    like_recast.min_region_fraction = 0;
    navmesh::BakeContext quiet;
    const navmesh::NavMesh all_regions = navmesh::bake(model, like_recast, quiet);
    const double spacing = all_regions.counts.at("navigable_area_m2") > 50000 ? 0.3 : 0.1;
    const double eroded = navmesh::eroded_area(all_regions.cells, 0.6, spacing);
    nlohmann::json row = {{"model", m.name},
                          {"path", m.path.string()},
                          {"throng_seconds", median(totals)},
                          {"cells", nav.cells.cells.size()},
                          {"portals", nav.cells.portals.size()},
                          {"counts", nav.counts},
                          {"eroded_area_m2_r0.6_recast_regions", eroded}};
    for (const auto& [stage, times] : stage_times) row["stage_seconds"][stage] = median(times);
    RecastRun rc;
    if (recast) {
      rc = run_recast(o.recast_exe, m, o.repeat);
      row["recast"] = {{"ok", rc.ok},           {"seconds", rc.seconds}, {"polygons", rc.polygons},
                       {"area_m2", rc.area},    {"largest_part_area_m2", rc.largest},
                       {"tile_cells", m.recast_tile_cells}, {"failure", rc.failure}};
    }
    const double ratio = rc.ok && rc.seconds > 0 ? median(totals) / rc.seconds : 0;
    std::printf("%-11s %9.3f %9.3f %7.2f %7zu %7d %11.0f %11.0f %7.3f\n", m.name.c_str(), median(totals), rc.seconds,
                ratio, nav.cells.cells.size(), rc.polygons, eroded, rc.area, rc.ok && rc.area > 0 ? eroded / rc.area : 0.0);
    std::printf("            stages:");
    for (const auto& [stage, times] : stage_times) std::printf(" %s %.3f", stage.c_str(), median(times));
    std::printf("\n");
    std::fflush(stdout);
    report.push_back(row);
  }
  if (o.json) write_text_file(*o.json, report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return exit_ok;
}

}  // namespace throng::app
