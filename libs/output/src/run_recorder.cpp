#include "throng/output/run_recorder.hpp"

#include "throng/core/error.hpp"
#include "throng/crowd/avoidance.hpp"
#include "throng/navmesh/cells.hpp"
#include "throng/runtime/world.hpp"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>

namespace throng::output {
namespace {

constexpr double kSeriesInterval = 1.0;  // [s] of simulated time per time-series row
constexpr double kOpenMargin = 5.0;      // [m] around an open scene's walls and agents
constexpr double kDensityCellM = 0.5;    // [m] side of a density map cell
constexpr std::size_t kMaxDensityCells = 16'000'000;  // the cell side doubles until the grid fits

// The wall edges of the cells, chained into loops. Cells are counter-
// clockwise, so the outer boundary of a region comes out counter-clockwise
// and its holes clockwise.
std::vector<Polygon2> wall_loops(const navmesh::CellMesh& mesh) {
  std::multimap<std::uint32_t, std::uint32_t> next;  // wall edge a -> b
  for (const navmesh::ConvexCell& cell : mesh.cells)
    for (std::size_t e = 0; e < cell.vertices.size(); ++e)
      if (cell.edge_portal[e] == navmesh::CellMesh::kNoPortal)
        next.emplace(cell.vertices[e], cell.vertices[(e + 1) % cell.vertices.size()]);
  std::vector<Polygon2> loops;
  while (!next.empty()) {
    const std::uint32_t start = next.begin()->first;
    Polygon2 loop;
    std::uint32_t at = start;
    while (true) {
      const auto it = next.find(at);
      if (it == next.end()) break;
      loop.vertices.push_back(mesh.vertices[at]);
      at = it->second;
      next.erase(it);
      if (at == start) break;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

std::string format_fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

nlohmann::ordered_json or_null(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

// A distribution: its figures are null when nothing was sampled.
nlohmann::ordered_json spread_json(const runtime::MetricSpread& s, const char* count_key) {
  const auto figure = [&](double v) { return s.count ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  return {{"p50", figure(s.p50)}, {"p95", figure(s.p95)}, {"mean", figure(s.mean)}, {count_key, s.count}};
}

// summary.json's "metrics" (docs/runtime.md "Behaviour metrics"); contact
// and density figures are null when the run did not measure them.
nlohmann::ordered_json behaviour_json(const runtime::BehaviourMetrics& m) {
  const auto measured = [&](nlohmann::ordered_json v) { return m.contacts_measured ? v : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json j;
  j["collision_episodes"] = measured(m.collision_episodes);
  j["wall_contact_episodes"] = measured(m.wall_contact_episodes);
  j["max_overlap_m"] = measured(m.max_overlap_m);
  j["max_wall_overlap_m"] = measured(m.max_wall_overlap_m);
  j["min_agent_clearance_m"] = or_null(m.min_agent_clearance_m);
  j["min_wall_clearance_m"] = or_null(m.min_wall_clearance_m);
  j["path_length_ratio"] = spread_json(m.path_length_ratio, "agents");
  j["travel_time_ratio"] = spread_json(m.travel_time_ratio, "agents");
  j["speed_ratio"] = or_null(m.speed_ratio);
  j["acceleration_mps2"] = spread_json(m.acceleration_mps2, "samples");
  j["heading_rate_deg_s"] = spread_json(m.heading_rate_deg_s, "samples");
  j["speed_sign_flips_per_m"] = m.speed_sign_flips_per_m();
  j["speed_sign_flips"] = m.speed_sign_flips;
  j["walked_m"] = m.walked_m;
  j["density"] = measured({{"peak_per_m2", m.density_peak_per_m2},
                           {"area_above_4_m2", m.density_area_above_4_m2},
                           {"cell_m", m.density_cell_m}});
  return j;
}

}  // namespace

WalkableArea walkable_area(const runtime::World& world, const crowd::AgentState& agents) {
  WalkableArea area;
  if (world.open()) {
    Aabb2 box = world.bounds;
    for (std::size_t i = 0; i < agents.size(); ++i) box.add(Vec2(agents.px[i], agents.py[i]));
    if (box.empty()) box.add(Vec2::Zero());
    const Vec2 margin(kOpenMargin, kOpenMargin);
    const Vec2 lo = box.min - margin, hi = box.max + margin;
    area.outer.push_back({{lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}});
    area.holes.emplace_back();
    return area;
  }
  std::vector<Polygon2> holes;
  for (Polygon2& loop : wall_loops(world.navmesh->cells)) {
    if (loop.signed_area() > 0)
      area.outer.push_back(std::move(loop));
    else
      holes.push_back(std::move(loop));
  }
  area.holes.resize(area.outer.size());
  for (Polygon2& hole : holes) {  // to the smallest outer loop holding it
    std::optional<std::size_t> best;
    for (std::size_t k = 0; k < area.outer.size(); ++k)
      if (runtime::in_area(area.outer[k], hole.vertices[0]) &&
          (!best || area.outer[k].area() < area.outer[*best].area()))
        best = k;
    if (best) area.holes[*best].push_back(std::move(hole));
  }
  return area;
}

struct RunRecorder::Impl {
  const runtime::Simulation& simulation;
  RunInfo info;
  RunOutputOptions options;
  std::unique_ptr<TrajectoryWriter> binary;
  std::unique_ptr<TrajectoryCsvWriter> csv;
  std::unique_ptr<TrajectorySqliteWriter> sqlite;
  std::ofstream over_time, exit_flow;
  std::vector<std::size_t> exits_before;
  double next_series_s = kSeriesInterval;
  double series_start_s = 0;
  runtime::StepTimes totals;
  std::size_t steps = 0;
  std::size_t paths = 0;
  crowd::AvoidanceStats avoidance;
  RunSeries series;

  Impl(const runtime::Simulation& s, RunInfo i, RunOutputOptions o)
      : simulation(s), info(std::move(i)), options(std::move(o)) {}

  std::ofstream open_text(const std::string& name) {
    std::ofstream out(options.dir / name);
    if (!out) throw InputError(options.dir / name, "cannot create the file");
    return out;
  }

  void write_frame() {
    if (!binary && !csv && !sqlite && !options.density) return;
    const TrajectoryFrame frame = simulation.frame();
    if (binary) binary->write(frame);
    if (csv) csv->write(frame);
    if (sqlite) sqlite->write(frame);
    if (options.density) {
      for (const TrajectorySample& s : frame.agents) series.density.count(s.x, s.y);
      series.density.end_frame();
      ++series.density_frames;
    }
  }

  bool is_exit(std::size_t goal) const { return simulation.world().goals[goal].kind == runtime::GoalKind::exit; }

  void write_series_row() {
    const runtime::RunCounts& c = simulation.counts();
    const double now = simulation.time_s();
    over_time << format_fixed(now, 2) << ',' << c.spawned << ',' << c.exited << ',' << c.stuck << ',' << c.remaining
              << '\n';
    series.over_time.push_back({std::stod(format_fixed(now, 2)), static_cast<double>(c.spawned),
                                static_cast<double>(c.exited), static_cast<double>(c.stuck),
                                static_cast<double>(c.remaining)});
    const std::vector<std::size_t>& at_goal = simulation.finished_at_goal();
    const double span = now - series_start_s;
    exit_flow << format_fixed(now, 2);
    std::vector<double> row{series.over_time.back()[0]};
    for (std::size_t g = 0; g < at_goal.size(); ++g) {
      if (!is_exit(g)) continue;
      const std::string flow = format_fixed(span > 0 ? static_cast<double>(at_goal[g] - exits_before[g]) / span : 0, 3);
      exit_flow << ',' << flow;
      row.push_back(std::stod(flow));
    }
    exit_flow << '\n';
    series.exit_flow.push_back(std::move(row));
    exits_before = at_goal;
    series_start_s = now;
  }

  nlohmann::ordered_json summary(double wall_time_s);

  void open_time_series() {
    over_time = open_text("agents_over_time.csv");
    over_time << "time_s,spawned,exited,stuck,remaining\n";
    exit_flow = open_text("exit_flow.csv");
    exit_flow << "time_s";
    for (const runtime::GoalSite& g : simulation.world().goals)
      if (g.kind == runtime::GoalKind::exit) {
        exit_flow << ',' << g.name;
        series.exit_names.push_back(g.name);
      }
    exit_flow << '\n';
    exits_before = simulation.finished_at_goal();
    write_series_row();
  }
};

RunRecorder::RunRecorder(const runtime::Simulation& simulation, RunInfo info, RunOutputOptions options)
    : impl_(std::make_unique<Impl>(simulation, std::move(info), std::move(options))) {
  Impl& r = *impl_;
  std::error_code ec;
  std::filesystem::create_directories(r.options.dir, ec);
  if (ec || !std::filesystem::is_directory(r.options.dir))
    throw InputError(r.options.dir, "cannot create the run directory" + (ec ? ": " + ec.message() : std::string()));
  TrajectoryHeader header;
  header.scene = r.info.scene;
  header.seed = simulation.parameters().seed;
  header.dt = simulation.parameters().dt;
  header.every = static_cast<std::uint32_t>(std::max<std::size_t>(1, r.options.every));
  const WalkableArea area = walkable_area(simulation.world(), simulation.agents());
  for (const Polygon2& p : area.outer) header.bounds.add(p.bounds());
  r.series.scene = r.info.scene;
  if (r.options.density) r.series.density = runtime::PeakDensityGrid(header.bounds, kDensityCellM, kMaxDensityCells);
  if (r.options.trajectories) r.binary = std::make_unique<TrajectoryWriter>(r.options.dir / "trajectories.bin", header);
  if (r.options.csv) r.csv = std::make_unique<TrajectoryCsvWriter>(r.options.dir / "trajectories.csv");
  if (r.options.sqlite)
    r.sqlite = std::make_unique<TrajectorySqliteWriter>(r.options.dir / "trajectories.sqlite", header, area);
  if (r.options.time_series) r.open_time_series();
  r.write_frame();
}

RunRecorder::~RunRecorder() = default;

const RunSeries& RunRecorder::series() const { return impl_->series; }

void RunRecorder::on_step(const runtime::Simulation&, const runtime::StepReport& report) {
  Impl& r = *impl_;
  ++r.steps;
  r.paths += report.paths_planned;
  r.totals.spawning_s += report.times.spawning_s;
  r.totals.planning_s += report.times.planning_s;
  r.totals.neighbours_s += report.times.neighbours_s;
  r.totals.avoidance_s += report.times.avoidance_s;
  r.totals.integration_s += report.times.integration_s;
  r.totals.metrics_s += report.times.metrics_s;
  r.avoidance.infeasible += report.avoidance.infeasible;
  r.avoidance.slowed += report.avoidance.slowed;
  r.avoidance.stopped += report.avoidance.stopped;
  if (report.step % std::max<std::size_t>(1, r.options.every) == 0) r.write_frame();
  if (r.options.time_series && report.time_s + 1e-9 >= r.next_series_s) {
    r.write_series_row();
    while (r.next_series_s <= report.time_s + 1e-9) r.next_series_s += kSeriesInterval;
  }
}
// summary.json's counts, times and figures (docs/runtime.md lists every key).
nlohmann::ordered_json RunRecorder::Impl::summary(double wall_time_s) {
  const runtime::Simulation& sim = simulation;
  const runtime::Parameters& parameters = sim.parameters();
  Impl& r = *this;
  const runtime::RunCounts& c = sim.counts();
  const runtime::RunMetrics& m = sim.metrics();
  nlohmann::ordered_json j;
  j["scene"] = r.info.scene;
  j["scene_file"] = r.info.scene_file.string();
  j["scene_path"] = std::filesystem::absolute(r.info.scene_file).lexically_normal().string();  // for `throng render`
  j["seed"] = parameters.seed;
  j["local_model"] = std::string(crowd::to_string(parameters.local_model));
  j["threads"] = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  j["agents_to_spawn"] = c.to_spawn;
  j["agents_spawned"] = c.spawned;
  j["agents_exited"] = c.exited;
  j["agents_stuck"] = c.stuck;
  j["agents_remaining"] = c.remaining;
  j["steps"] = sim.steps();
  j["dt_s"] = parameters.dt;
  j["sim_time_s"] = sim.time_s();
  j["wall_time_s"] = wall_time_s;
  j["steps_per_s"] = wall_time_s > 0 ? static_cast<double>(sim.steps()) / wall_time_s : 0.0;
  if (sim.evacuation_time_s() >= 0)
    j["evacuation_time_s"] = sim.evacuation_time_s();
  else
    j["evacuation_time_s"] = nullptr;
  j["collisions"] = m.collisions;
  j["wall_penetrations"] = m.wall_penetrations;
  j["max_penetration_m"] = m.max_penetration_m;
  if (m.min_clearance_m < 1e299)
    j["min_clearance_m"] = m.min_clearance_m;
  else
    j["min_clearance_m"] = nullptr;
  j["mean_speed_mps"] = m.mean_speed_mps();
  j["metrics"] = behaviour_json(sim.behaviour_metrics());
  nlohmann::ordered_json exits = nlohmann::ordered_json::object();
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::object();
  for (std::size_t g = 0; g < sim.world().goals.size(); ++g) {
    const runtime::GoalSite& site = sim.world().goals[g];
    (site.kind == runtime::GoalKind::exit ? exits : waypoints)[site.name] = sim.finished_at_goal()[g];
  }
  j["exits"] = exits;
  if (!waypoints.empty()) j["finished_at_waypoints"] = waypoints;
  j["finished_at_destinations"] = sim.finished_at_points();
  nlohmann::ordered_json stuck = nlohmann::ordered_json::array();
  for (const auto& [id, p] : sim.stuck_agents()) stuck.push_back({{"id", id}, {"x", p.x()}, {"y", p.y()}});
  j["stuck_agents"] = stuck;
  const double recorded = std::max<double>(1, static_cast<double>(r.steps));
  j["ms_per_step"] = {{"spawning", 1e3 * r.totals.spawning_s / recorded},
                      {"planning", 1e3 * r.totals.planning_s / recorded},
                      {"neighbours", 1e3 * r.totals.neighbours_s / recorded},
                      {"local_model", 1e3 * r.totals.avoidance_s / recorded},
                      {"integration", 1e3 * r.totals.integration_s / recorded},
                      {"metrics", 1e3 * r.totals.metrics_s / recorded}};
  j["paths_planned"] = r.paths;
  j["infeasible_agent_steps"] = r.avoidance.infeasible;
  j["clearance_slowed_agent_steps"] = r.avoidance.slowed;
  j["navmesh"] = r.info.navmesh_file.string();
  return j;
}

std::string RunRecorder::finish(double wall_time_s) {
  Impl& r = *impl_;
  const runtime::Simulation& sim = r.simulation;
  if (r.options.time_series && sim.time_s() > r.series_start_s + 1e-9) r.write_series_row();
  TrajectoryFooter footer;
  footer.agents = sim.agent_table();
  for (const runtime::GoalSite& g : sim.world().goals) footer.exit_names.push_back(g.name);
  if (r.binary) r.binary->finish(footer);
  if (r.csv) r.csv->finish();
  if (r.sqlite) r.sqlite->finish();
  if (r.options.time_series) {
    r.over_time.close();
    r.exit_flow.close();
    if (!r.over_time || !r.exit_flow) throw InputError(r.options.dir, "could not write the time series");
  }

  if (sim.evacuation_time_s() >= 0) r.series.evacuation_time_s = sim.evacuation_time_s();
  const std::string text = r.summary(wall_time_s).dump(2) + "\n";
  std::ofstream out(r.options.dir / "summary.json");
  out << text;
  out.close();
  if (!out) throw InputError(r.options.dir / "summary.json", "could not write the summary");
  return text;
}

}  // namespace throng::output
