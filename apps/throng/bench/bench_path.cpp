// `throng bench path`: smoothed path lengths and query times against
// Recast/Detour on the same models. Random reachable pairs are drawn on
// Throng's navigable area (at least 0.65 m from every wall), planned with the
// hierarchical planner and string-pulled for an agent radius of 0.6 m
// (Recast's), and the same pairs are answered by findPath + findStraightPath
// in the separate throng-detour-path program, so that Detour is never linked
// into throng.
#include "cli_support.hpp"
#include "commands.hpp"

#include "throng/core/error.hpp"
#include "throng/core/log.hpp"
#include "throng/core/rng.hpp"
#include "throng/core/timer.hpp"
#include "throng/navmesh/bake.hpp"
#include "throng/navmesh/measure.hpp"
#include "throng/planning/cell_locator.hpp"
#include "throng/planning/corridor.hpp"
#include "throng/planning/flat_astar.hpp"
#include "throng/planning/hierarchical_astar.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace throng::app {

namespace {

constexpr double kRadius = 0.6;          // [m] the Recast baseline's agent radius (recast_build.hpp)
constexpr double kWallClearance = 0.65;  // [m] sampled points keep this from every wall
constexpr double kMinPairDistance = 1;   // [m] shorter pairs say nothing about lengths
constexpr std::size_t kWantedPairs = 1000, kMaxDraws = 50000;
constexpr std::uint64_t kSeed = 20261213;

struct PathModel {
  std::string name;
  std::filesystem::path path;
  int recast_tile_cells = 0;  // 0: one tile
};

std::vector<PathModel> default_models() {
  const std::filesystem::path gen = THRONG_DEFAULT_GENERATED_ASSETS, ext = THRONG_DEFAULT_EXTERNAL_ASSETS;
  // The city is tiled for Recast as in `throng bench bake` (256 cells of 0.3 m).
  return {{"city", gen / "city.glb", 256},
          {"nav_test", ext / "nav_test.obj", 0},
          {"dungeon", ext / "dungeon.obj", 0},
          {"undulating", ext / "undulating.obj", 0}};
}

std::vector<std::string> run_lines(const std::string& command) {
  std::vector<std::string> lines;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return lines;
  std::string line;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) {
    line += buffer.data();
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      lines.push_back(std::move(line));
      line.clear();
    }
  }
  if (!line.empty()) lines.push_back(line);
  pclose(pipe);
  return lines;
}

double segment_distance(const Vec2& p, const Segment2& s) {
  const Vec2 d = s.direction();
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (s.a + t * d)).norm();
}

// Bucket grids over 2D items (wall segments, model triangles) by their
// bounds: bucket (ix, iy) lists the items whose bounds overlap it.
class BucketGrid {
 public:
  BucketGrid() = default;
  BucketGrid(const std::vector<Aabb2>& items, double bucket) : bucket_(bucket) {
    for (const Aabb2& b : items) bounds_.add(b.min), bounds_.add(b.max);
    if (items.empty()) return;
    nx_ = static_cast<std::size_t>((bounds_.max.x() - bounds_.min.x()) / bucket_) + 1;
    ny_ = static_cast<std::size_t>((bounds_.max.y() - bounds_.min.y()) / bucket_) + 1;
    buckets_.resize(nx_ * ny_);
    for (std::uint32_t i = 0; i < items.size(); ++i) {
      const auto [x0, y0] = index(items[i].min);
      const auto [x1, y1] = index(items[i].max);
      for (std::size_t y = y0; y <= y1; ++y)
        for (std::size_t x = x0; x <= x1; ++x) buckets_[y * nx_ + x].push_back(i);
    }
  }
  // Calls f(item) for every item in the buckets that the box around p of half side r overlaps (an item may come
  // more than once).
  template <typename F>
  void visit(const Vec2& p, double r, F&& f) const {
    if (buckets_.empty()) return;
    const auto [x0, y0] = index(p - Vec2(r, r));
    const auto [x1, y1] = index(p + Vec2(r, r));
    for (std::size_t y = y0; y <= y1; ++y)
      for (std::size_t x = x0; x <= x1; ++x)
        for (std::uint32_t i : buckets_[y * nx_ + x]) f(i);
  }

 private:
  std::pair<std::size_t, std::size_t> index(const Vec2& p) const {
    auto clamp_index = [&](double v, double lo, std::size_t n) {
      const double i = std::floor((v - lo) / bucket_);
      return static_cast<std::size_t>(std::clamp(i, 0.0, static_cast<double>(n - 1)));
    };
    return {clamp_index(p.x(), bounds_.min.x(), nx_), clamp_index(p.y(), bounds_.min.y(), ny_)};
  }

  double bucket_ = 1;
  Aabb2 bounds_;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

// The walls of one level, for the clearance test of sampled points.
struct LevelWalls {
  std::vector<Segment2> walls;
  BucketGrid grid;

  bool clear(const Vec2& p, double r) const {
    bool ok = true;
    grid.visit(p, r, [&](std::uint32_t i) { ok = ok && segment_distance(p, walls[i]) >= r; });
    return ok;
  }
};

std::vector<LevelWalls> level_walls(const navmesh::CellMesh& cells) {
  std::vector<std::vector<navmesh::ConvexCell>> by_level(cells.level_heights.size());
  for (const navmesh::ConvexCell& c : cells.cells) by_level[c.level].push_back(c);
  std::vector<LevelWalls> levels(by_level.size());
  for (std::uint32_t level = 0; level < levels.size(); ++level) {
    if (by_level[level].empty()) continue;  // a level left without navigable cells
    navmesh::CellMesh one;
    one.vertices = cells.vertices;
    one.cells = std::move(by_level[level]);
    LevelWalls& w = levels[level];
    w.walls = navmesh::wall_segments(one);
    std::vector<Aabb2> boxes;
    boxes.reserve(w.walls.size());
    for (const Segment2& s : w.walls) {
      Aabb2 b;
      b.add(s.a), b.add(s.b);
      boxes.push_back(b);
    }
    w.grid = BucketGrid(boxes, 2.0);
  }
  return levels;
}

// Heights of the model's walkable surfaces under a point, to place the pairs
// on the floor in 3D for Detour (Throng's cells are 2D, per level, and keep
// no heights).
class FloorHeights {
 public:
  FloorHeights(const mesh::TriangleMesh& model, double max_slope_deg) : model_(model) {
    const double min_nz = std::cos(max_slope_deg * std::acos(-1.0) / 180) - 1e-6;
    std::vector<Aabb2> boxes;
    for (std::uint32_t t = 0; t < model.triangle_count(); ++t) {
      if (model.normal(t).z() < min_nz) continue;
      Aabb2 b;
      for (auto v : model.triangles[t]) b.add(model.positions[v].head<2>().cast<double>());
      walkable_.push_back(t);
      boxes.push_back(b);
    }
    Aabb2 all;
    for (const Aabb2& b : boxes) all.add(b.min), all.add(b.max);
    const double extent = boxes.empty() ? 1 : std::max(all.max.x() - all.min.x(), all.max.y() - all.min.y());
    grid_ = BucketGrid(boxes, std::max(1.0, extent / 512));
  }

  // The height of the one walkable surface under p; none where there is no
  // surface or where floors are stacked (under a ramp, a bridge, a roof),
  // since a 3D point there could mean either floor to Detour.
  std::optional<double> at(const Vec2& p) const {
    std::optional<double> found;
    bool stacked = false;
    grid_.visit(p, 0, [&](std::uint32_t i) {
      const auto& tri = model_.triangles[walkable_[i]];
      const Vec3 a = model_.positions[tri[0]].cast<double>(), b = model_.positions[tri[1]].cast<double>(),
                 c = model_.positions[tri[2]].cast<double>();
      const double area = cross(Vec2(b.head<2>() - a.head<2>()), Vec2(c.head<2>() - a.head<2>()));
      if (std::abs(area) < 1e-12) return;
      const double u = cross(Vec2(c.head<2>() - b.head<2>()), Vec2(p - b.head<2>())) / area;
      const double v = cross(Vec2(a.head<2>() - c.head<2>()), Vec2(p - c.head<2>())) / area;
      const double w = 1 - u - v;
      if (u < -1e-9 || v < -1e-9 || w < -1e-9) return;
      const double z = u * a.z() + v * b.z() + w * c.z();
      if (found && std::abs(*found - z) > 1e-3) stacked = true;  // not the same surface seen from two triangles
      found = z;
    });
    if (stacked) return std::nullopt;
    return found;
  }

 private:
  const mesh::TriangleMesh& model_;
  std::vector<std::uint32_t> walkable_;
  BucketGrid grid_;
};

// Uniform points on the cells: a cell by area, a triangle of its fan by area, a point in it.
class AreaSampler {
 public:
  explicit AreaSampler(const navmesh::CellMesh& cells) : cells_(cells) {
    double total = 0;
    for (const auto& c : cells.cells) cumulative_.push_back(total += c.area);
  }
  std::pair<std::uint32_t, Vec2> draw(Rng& rng) const {
    const double pick = rng.uniform(0, cumulative_.back());
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), pick);
    const auto cell = static_cast<std::uint32_t>(
        std::min<std::ptrdiff_t>(it - cumulative_.begin(), static_cast<std::ptrdiff_t>(cumulative_.size()) - 1));
    const auto& c = cells_.cells[cell];
    const auto& v = cells_.vertices;
    const Vec2 o = v[c.vertices[0]];
    std::vector<double> fan;
    double total = 0;
    for (std::size_t i = 1; i + 1 < c.vertices.size(); ++i)
      fan.push_back(total += std::abs(cross(v[c.vertices[i]] - o, v[c.vertices[i + 1]] - o)));
    std::size_t t = 0;
    const double pick_fan = rng.uniform(0, total);
    while (t + 1 < fan.size() && fan[t] <= pick_fan) ++t;
    double r1 = rng.uniform(), r2 = rng.uniform();
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    return {cell, o + r1 * (v[c.vertices[t + 1]] - o) + r2 * (v[c.vertices[t + 2]] - o)};
  }

 private:
  const navmesh::CellMesh& cells_;
  std::vector<double> cumulative_;
};

struct Pair {
  Vec3 from, to;  // on the floor (z from the model)
  planning::PathRequest request;
  double ours = 0, ours_us = 0, flat = 0, flat_us = 0;
  std::size_t ours_portals = 0;
};

nlohmann::json pair_json(const Pair& p) {
  return {{"from", {p.from.x(), p.from.y(), p.from.z()}},
          {"to", {p.to.x(), p.to.y(), p.to.z()}},
          {"ours_m", p.ours},
          {"flat_m", p.flat}};
}

struct Stats {
  std::size_t n = 0;
  double mean = 0, median = 0, max = 0, min = 0;
  std::size_t argmax = 0, argmin = 0;  // indices into the pairs
};

Stats ratio_stats(const std::vector<double>& ratios, const std::vector<std::size_t>& index) {
  Stats s;
  s.n = ratios.size();
  if (ratios.empty()) return s;
  s.mean = mean(ratios);
  s.median = median(ratios);
  const auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
  s.min = *lo, s.max = *hi;
  s.argmin = index[static_cast<std::size_t>(lo - ratios.begin())];
  s.argmax = index[static_cast<std::size_t>(hi - ratios.begin())];
  return s;
}

nlohmann::json stats_json(const Stats& s) {
  return {{"pairs", s.n}, {"mean", s.mean}, {"median", s.median}, {"max", s.max}, {"min", s.min}};
}

}  // namespace

int run_bench_path(const BenchOptions& o) {
  std::vector<PathModel> models = default_models();
  if (!o.models.empty()) {
    models.clear();
    for (const auto& p : o.models) models.push_back({p.stem().string(), p, 0});
  }
  const std::string detour_exe = THRONG_DETOUR_PATH_EXE;
  const bool detour = !o.no_recast && !detour_exe.empty() && std::filesystem::exists(detour_exe);
  if (!o.no_recast && !detour) log::warning("Detour baseline not found (", detour_exe, "): timing Throng only");

  nlohmann::json report = nlohmann::json::array();
  std::printf("%-11s %6s %6s %8s %8s %8s %8s %8s %9s %9s %9s\n", "model", "pairs", "draws", "dt-full", "mean", "median",
              "max", "min", "ours us", "detour us", "flat/dt");
  for (const PathModel& m : models) {
    const mesh::TriangleMesh model = mesh::load_model(m.path);
    navmesh::BakeContext context;
    navmesh::NavMesh nav;
    try {
      nav = navmesh::bake(model, o.params, context);
    } catch (const InputError& e) {
      throw InputError(m.path, e.message());
    }
    const planning::CellLocator locator(nav);
    planning::HierarchicalPlanner planner(nav);
    planning::FlatPlanner flat(nav);
    const std::vector<LevelWalls> walls = level_walls(nav.cells);
    const FloorHeights floor(model, o.params.max_slope_deg);
    const AreaSampler sampler(nav.cells);

    // Draw pairs until enough are reachable for radius 0.6.
    Rng rng(kSeed);
    std::vector<Pair> pairs;
    std::size_t draws = 0;
    auto draw_point = [&](Vec3& out, std::uint32_t& cell) {
      const auto [sampled, p] = sampler.draw(rng);
      const std::uint32_t level = nav.cells.cells[sampled].level;
      if (!walls[level].clear(p, kWallClearance)) return false;
      const double level_height = nav.cells.level_heights[level];
      cell = locator.locate(Vec3(p.x(), p.y(), level_height));
      if (cell == planning::kNoCell || nav.cells.cells[cell].level != level) return false;
      const std::optional<double> z = floor.at(p);
      if (!z) return false;
      out = Vec3(p.x(), p.y(), *z);
      return true;
    };
    while (pairs.size() < kWantedPairs && draws < kMaxDraws) {
      ++draws;
      Pair pair;
      std::uint32_t a = 0, b = 0;
      if (!draw_point(pair.from, a) || !draw_point(pair.to, b)) continue;
      if ((pair.to.head<2>() - pair.from.head<2>()).norm() < kMinPairDistance) continue;
      pair.request.start = pair.from.head<2>();
      pair.request.goal = pair.to.head<2>();
      pair.request.start_cell = a;
      pair.request.goal_cell = b;
      pair.request.radius = kRadius;
      if (!planner.find_path(pair.request).found) continue;
      pairs.push_back(pair);
    }
    if (pairs.size() < kWantedPairs)
      log::warning(m.name, ": only ", pairs.size(), " reachable pairs in ", draws, " draws");

    // Ours: hierarchical find_path + corridor + string_pull, median of --repeat runs; flat A* once, for reference.
    for (Pair& p : pairs) {
      std::vector<double> times;
      for (int r = 0; r < o.repeat; ++r) {
        Stopwatch watch;
        const planning::PathResult result = planner.find_path(p.request);
        const planning::Corridor corridor = planning::make_corridor(nav, result);
        const std::vector<Vec2> points = planning::string_pull(corridor, kRadius);
        times.push_back(watch.seconds() * 1e6);
        p.ours = planning::polyline_length(points);
        p.ours_portals = corridor.portals.size();
      }
      p.ours_us = median(times);
      Stopwatch watch;
      const planning::PathResult result = flat.find_path(p.request);
      const std::vector<Vec2> points = planning::string_pull(planning::make_corridor(nav, result), kRadius);
      p.flat_us = watch.seconds() * 1e6;
      p.flat = result.found ? planning::polyline_length(points) : 0;
    }
    std::vector<double> ours_us, flat_us;
    std::size_t hierarchical_longer = 0;  // than the flat optimum's smoothed path, by more than 1 mm
    for (const Pair& p : pairs) {
      ours_us.push_back(p.ours_us), flat_us.push_back(p.flat_us);
      if (p.ours > p.flat + 1e-3) ++hierarchical_longer;
    }

    nlohmann::json row = {{"model", m.name},
                          {"path", m.path.string()},
                          {"radius_m", kRadius},
                          {"wall_clearance_m", kWallClearance},
                          {"pairs", pairs.size()},
                          {"draws", draws},
                          {"cells", nav.cells.cells.size()},
                          {"ours_us_mean", mean(ours_us)},
                          {"ours_us_median", median(ours_us)},
                          {"flat_us_mean", mean(flat_us)},
                          {"pairs_hierarchical_longer_than_flat", hierarchical_longer}};

    // Detour on the same pairs, in one run of throng-detour-path.
    std::vector<nlohmann::json> answers;
    if (detour && !pairs.empty()) {
      const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                         ("throng-bench-path-" + std::to_string(getpid()) + "-" + m.name + ".txt");
      {
        std::ofstream out(file);
        if (!out) throw InputError(file, "cannot create file");
        char line[256];
        for (const Pair& p : pairs) {
          std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.6f %.6f\n", p.from.x(), p.from.y(), p.from.z(),
                        p.to.x(), p.to.y(), p.to.z());
          out << line;
        }
      }
      std::string cmd = shell_quote(detour_exe) + " " + shell_quote(m.path.string()) + " --pairs " +
                        shell_quote(file.string()) + " --agent-radius " + std::to_string(kRadius) + " --repeat " +
                        std::to_string(o.repeat);
      if (m.recast_tile_cells) cmd += " --tile-cells " + std::to_string(m.recast_tile_cells);
      for (const std::string& line : run_lines(cmd + " 2>/dev/null")) {
        auto j = nlohmann::json::parse(line, nullptr, false);
        if (!j.is_discarded() && j.is_object()) answers.push_back(std::move(j));
      }
      std::filesystem::remove(file);
      if (answers.size() != pairs.size()) {
        log::warning(m.name, ": throng-detour-path answered ", answers.size(), " of ", pairs.size(), " pairs");
        answers.clear();
      }
    }

    Stats all, unsnapped, flat_stats;
    std::size_t complete = 0, found = 0, snapped = 0, longer = 0, shorter = 0;
    std::vector<double> detour_us, detour_locate_us;
    if (!answers.empty()) {
      std::vector<double> ratios, ratios_unsnapped, flat_ratios;
      std::vector<std::size_t> index, index_unsnapped;
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const nlohmann::json& a = answers[i];
        detour_locate_us.push_back(a.value("locate_us", 0.0));
        if (!a.value("found", false)) continue;
        ++found;
        detour_us.push_back(a.value("time_us", 0.0));
        if (!a.value("complete", false)) continue;
        const double length = a.value("length_m", 0.0);
        if (!(length > 0)) continue;
        ++complete;
        const double ratio = pairs[i].ours / length;
        ratios.push_back(ratio);
        index.push_back(i);
        if (pairs[i].flat > 0) flat_ratios.push_back(pairs[i].flat / length);
        if (ratio > 1.01) ++longer;
        if (ratio < 0.99) ++shorter;
        const bool on_recast = a.value("start_snap_m", 0.0) <= 0.05 && a.value("goal_snap_m", 0.0) <= 0.05 &&
                               std::abs(a.value("start_dz_m", 0.0)) <= 1.5 &&
                               std::abs(a.value("goal_dz_m", 0.0)) <= 1.5;
        if (!on_recast) {
          ++snapped;
          continue;
        }
        ratios_unsnapped.push_back(ratio);
        index_unsnapped.push_back(i);
      }
      all = ratio_stats(ratios, index);
      unsnapped = ratio_stats(ratios_unsnapped, index_unsnapped);
      flat_stats = ratio_stats(flat_ratios, std::vector<std::size_t>(flat_ratios.size(), 0));
      auto example = [&](std::size_t i) {
        nlohmann::json e = pair_json(pairs[i]);
        e["detour_m"] = answers[i]["length_m"];
        e["ratio"] = pairs[i].ours / answers[i]["length_m"].get<double>();
        return e;
      };
      row["detour"] = {{"found", found},
                       {"complete", complete},
                       {"us_mean", mean(detour_us)},
                       {"us_median", median(detour_us)},
                       {"locate_us_mean", mean(detour_locate_us)},
                       {"tile_cells", m.recast_tile_cells},
                       {"ratio_ours_over_detour", stats_json(all)},
                       {"ratio_on_pairs_inside_recast_area", stats_json(unsnapped)},
                       {"ratio_flat_over_detour", stats_json(flat_stats)},
                       {"pairs_snapped_over_5cm_or_1.5m_in_height", snapped},
                       {"pairs_ours_longer_1pct", longer},
                       {"pairs_ours_shorter_1pct", shorter}};
      // Every pair: from, to, our length, flat A*'s, Detour's (null unless complete), Detour's moves of the ends.
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Pair& p = pairs[i];
        const nlohmann::json& a = answers[i];
        list.push_back({p.from.x(), p.from.y(), p.from.z(), p.to.x(), p.to.y(), p.to.z(), p.ours, p.flat,
                        a.value("complete", false) ? nlohmann::json(a.value("length_m", 0.0)) : nlohmann::json(),
                        a.value("start_snap_m", 0.0), a.value("goal_snap_m", 0.0), a.value("start_dz_m", 0.0),
                        a.value("goal_dz_m", 0.0)});
      }
      row["pairs_list_columns"] = {"x0",
                                   "y0",
                                   "z0",
                                   "x1",
                                   "y1",
                                   "z1",
                                   "ours_m",
                                   "flat_m",
                                   "detour_m",
                                   "detour_start_snap_m",
                                   "detour_goal_snap_m",
                                   "detour_start_dz_m",
                                   "detour_goal_dz_m"};
      row["pairs_list"] = std::move(list);
      if (all.n) {
        row["detour"]["longest_ours_vs_detour"] = example(all.argmax);
        row["detour"]["shortest_ours_vs_detour"] = example(all.argmin);
      }
    }
    std::printf("%-11s %6zu %6zu %8zu %8.4f %8.4f %8.4f %8.4f %9.1f %9.1f %9.4f\n", m.name.c_str(), pairs.size(), draws,
                complete, all.mean, all.median, all.max, all.min, mean(ours_us), mean(detour_us), flat_stats.mean);
    if (all.n)
      std::printf(
          "            ours >1%% longer %zu, >1%% shorter %zu; %zu pairs moved >5 cm (or >1.5 m in height) by Detour; "
          "without them mean %.4f max %.4f min %.4f; flat A* %.0f us, "
          "hierarchical longer than flat on %zu pairs\n",
          longer, shorter, snapped, unsnapped.mean, unsnapped.max, unsnapped.min, mean(flat_us), hierarchical_longer);
    std::fflush(stdout);
    report.push_back(row);
  }
  if (o.json) write_text_file(*o.json, report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return exit_ok;
}

}  // namespace throng::app
