#include "throng/validation/scene_trace.hpp"

#include "throng/scenario/scene_overrides.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene_runtime.hpp"

#include <algorithm>
#include <cmath>

namespace throng::validation {

PreparedScene prepare_scene(const std::filesystem::path& file, const std::filesystem::path& cache_dir) {
  PreparedScene p;
  p.spec = scenario::read_scene(file);
  scenario::WorldOptions options;
  options.cache_dir = cache_dir;
  p.world = scenario::prepare_world(p.spec, options);
  for (const scenario::GoalSpec& g : p.spec.goals)
    if (g.kind == scenario::GoalKind::exit) p.exit_names.push_back(g.name);
  return p;
}

SceneTrace run_trace(const PreparedScene& prepared, const TraceOptions& o) {
  scenario::SceneSpec spec = prepared.spec;
  scenario::SceneOverrides overrides;
  overrides.local_model = o.model;
  overrides.seed = o.seed;
  overrides.agents = o.agents;
  if (o.threads > 0) overrides.threads = o.threads;
  scenario::apply_overrides(spec, overrides);
  if (o.adjust) o.adjust(spec);
  const std::unique_ptr<runtime::Simulation> simulation = scenario::make_simulation(spec, *prepared.world);
  runtime::Simulation& sim = *simulation;

  SceneTrace t;
  t.scene = spec.name;
  t.model = o.model;
  t.seed = o.seed;
  t.dt = spec.simulation.dt;
  const auto record = [&] {
    const output::TrajectoryFrame f = sim.frame();
    for (const output::TrajectorySample& s : f.agents) {
      if (s.id >= t.tracks.size()) t.tracks.resize(s.id + 1);
      AgentTrack& track = t.tracks[s.id];
      track.time_s.push_back(f.time_s);
      track.position.emplace_back(s.x, s.y);
      track.velocity.emplace_back(s.vx, s.vy);
    }
  };
  record();
  while (!sim.finished()) {
    sim.step();
    record();
  }
  t.steps = sim.steps();
  t.end_time_s = sim.time_s();
  t.evacuation_time_s = sim.evacuation_time_s();
  t.spawned = sim.counts().spawned;
  t.exited = sim.counts().exited;
  t.stuck = sim.counts().stuck;
  t.collisions = sim.metrics().collisions;
  t.wall_penetrations = sim.metrics().wall_penetrations;
  t.agents = sim.agent_table();
  t.finished_at_goal = sim.finished_at_goal();
  if (t.tracks.size() < t.agents.size()) t.tracks.resize(t.agents.size());
  return t;
}

std::optional<double> crossing_time(const AgentTrack& track, const Segment2& gate) {
  const Vec2 d = gate.b - gate.a;
  const auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  for (std::size_t i = 1; i < track.position.size(); ++i) {
    const Vec2 p = track.position[i - 1], q = track.position[i];
    const double sp = cross(d, p - gate.a), sq = cross(d, q - gate.a);
    if ((sp > 0) == (sq > 0) || sp == sq) continue;
    const double s = sp / (sp - sq);  // where along p -> q the line is met
    const Vec2 at = p + s * (q - p);
    const double along = (at - gate.a).dot(d) / d.squaredNorm();
    if (along < 0 || along > 1) continue;
    return track.time_s[i - 1] + s * (track.time_s[i] - track.time_s[i - 1]);
  }
  return std::nullopt;
}

std::vector<double> crossing_times(const SceneTrace& trace, const Segment2& gate) {
  std::vector<double> times;
  for (const AgentTrack& track : trace.tracks)
    if (const auto t = crossing_time(track, gate)) times.push_back(*t);
  std::sort(times.begin(), times.end());
  return times;
}

double steady_flow(const std::vector<double>& t) {
  const std::size_t n = t.size();
  if (n < 4) return 0;
  const std::size_t k = std::max<std::size_t>(1, n / 10);
  const double span = t[n - 1 - k] - t[k];
  return span > 0 ? static_cast<double>(n - 1 - 2 * k) / span : 0;
}

}  // namespace throng::validation
