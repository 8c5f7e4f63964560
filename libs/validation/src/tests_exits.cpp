// RiMEA 3.0 tests 10 (exit allocation), 11 (exit choice) and 12 (bottleneck).
#include "throng/validation/scene_trace.hpp"
#include "throng/validation/statistics.hpp"
#include "throng/validation/validation.hpp"

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace throng::validation {

namespace {

// N-t curves: how many have passed by each time, one series per name.
std::vector<render::Series> crossings_over_time(const std::vector<std::pair<std::string, std::vector<double>>>& gates) {
  std::vector<render::Series> out;
  for (const auto& [name, times] : gates) {
    render::Series s = make_series(name, {{0, 0}});
    for (std::size_t i = 0; i < times.size(); ++i) s.points.emplace_back(times[i], static_cast<double>(i + 1));
    out.push_back(std::move(s));
  }
  return out;
}

// Agents out through each exit as time goes: one N-t series per exit.
std::vector<render::Series> exits_over_time(const SceneTrace& t, const std::vector<std::string>& exit_names) {
  std::vector<std::pair<std::string, std::vector<double>>> exits;
  for (const std::string& name : exit_names) exits.emplace_back(name, std::vector<double>{});
  for (const output::TrajectoryAgent& a : t.agents)
    if (a.fate == output::AgentFate::exited && a.exit >= 0 && static_cast<std::size_t>(a.exit) < exits.size())
      exits[static_cast<std::size_t>(a.exit)].second.push_back(static_cast<double>(a.end_step) * t.dt);
  for (auto& [name, times] : exits) std::sort(times.begin(), times.end());
  return crossings_over_time(exits);
}

void write_chart(Context& c, TestResult& r, render::XyChart chart, const std::string& name) {
  r.plots.push_back(c.plot_path(name));
  render::write_png(render::draw_xy_chart(chart), c.options().out_dir / r.plots.back());
}

}  // namespace

TestResult test_exit_allocation(Context& c, crowd::LocalModel m) {
  TestResult r;
  r.id = "rimea-10";
  r.title = "exit allocation";
  r.model = model_name(m);
  r.criterion = "100 % of the agents leave by their assigned exit";
  const PreparedScene& scene = c.scene("rimea-10-exit-allocation.toml");
  // Agents carry their spawner's group; each spawner names its exit.
  std::map<std::uint32_t, std::string> assigned;
  for (const scenario::SpawnerSpec& s : scene.spec.spawners) assigned[s.group] = s.goal.assigned_exit;
  std::vector<double> share;
  bool pass = true;
  SceneTrace first;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    SceneTrace t = run_seed(c, "rimea-10-exit-allocation.toml", m, static_cast<std::uint64_t>(seed));
    std::size_t right = 0;
    for (const output::TrajectoryAgent& a : t.agents)
      if (a.fate == output::AgentFate::exited && a.exit >= 0 &&
          scene.exit_names[static_cast<std::size_t>(a.exit)] == assigned[a.group])
        ++right;
    share.push_back(t.agents.empty() ? 0 : 100.0 * static_cast<double>(right) / static_cast<double>(t.agents.size()));
    pass = pass && right == t.agents.size() && !t.agents.empty();
    if (seed == 1) first = std::move(t);
  }
  r.pass = pass;
  r.per_seed["assigned_exit_percent"] = share;
  r.figures["assigned_exit_percent_min"] = *std::min_element(share.begin(), share.end());
  r.measured = fixed(r.figures["assigned_exit_percent_min"], 1) + " % by the assigned exit (worst seed)";
  render::XyChart chart;
  chart.title = "RiMEA 10: agents out by exit (" + r.model + ", seed 1)";
  chart.x.title = "time [s]";
  chart.y.title = "agents out";
  chart.series = exits_over_time(first, scene.exit_names);
  chart.legend_corner = render::Corner::bottom_right;
  write_chart(c, r, chart, "rimea-10-" + r.model + ".png");
  return r;
}

TestResult test_exit_choice(Context& c, crowd::LocalModel m) {
  TestResult r;
  r.id = "rimea-11";
  r.title = "exit choice";
  r.model = model_name(m);
  r.criterion = "most leave by the nearer exit, some by the farther: N1 > N2 > 0 (medians)";
  const PreparedScene& scene = c.scene("rimea-11-exit-choice.toml");
  // The nearer exit is the one closer to the crowd on the left: the smaller x.
  std::size_t near = 0, far = 1;
  {
    std::vector<std::pair<double, std::size_t>> by_x;
    std::size_t e = 0;
    for (const scenario::GoalSite& g : scene.world->goals)
      if (g.kind == scenario::GoalKind::exit) by_x.emplace_back(g.target.x(), e++);
    std::sort(by_x.begin(), by_x.end());
    if (by_x.size() >= 2) near = by_x[0].second, far = by_x[1].second;
  }
  std::vector<double> n1, n2, times;
  SceneTrace first;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    SceneTrace t = run_seed(c, "rimea-11-exit-choice.toml", m, static_cast<std::uint64_t>(seed));
    std::size_t a = 0, b = 0;
    for (const output::TrajectoryAgent& agent : t.agents) {
      if (agent.fate != output::AgentFate::exited) continue;
      if (agent.exit == static_cast<std::int32_t>(near)) ++a;
      if (agent.exit == static_cast<std::int32_t>(far)) ++b;
    }
    n1.push_back(static_cast<double>(a));
    n2.push_back(static_cast<double>(b));
    times.push_back(t.evacuation_time_s);
    if (seed == 1) first = std::move(t);
  }
  r.per_seed["n_near"] = n1;
  r.per_seed["n_far"] = n2;
  r.per_seed["evacuation_time_s"] = times;
  r.figures["n_near_median"] = median(n1);
  r.figures["n_far_median"] = median(n2);
  r.figures["evacuation_time_s_median"] = median(times);
  r.pass = median(n1) > median(n2) && median(n2) > 0;
  r.measured = "N1 = " + fixed(median(n1), 0) + ", N2 = " + fixed(median(n2), 0) + " (medians), out in " +
               fixed(median(times), 1) + " s";
  render::XyChart chart;
  chart.title = "RiMEA 11: agents out by exit (" + r.model + ", seed 1)";
  chart.x.title = "time [s]";
  chart.y.title = "agents out";
  chart.series = exits_over_time(first, scene.exit_names);
  chart.legend_corner = render::Corner::top_left;
  write_chart(c, r, chart, "rimea-11-" + r.model + ".png");
  return r;
}

TestResult test_bottleneck(Context& c, crowd::LocalModel m) {
  TestResult r;
  r.id = "rimea-12";
  r.title = "bottleneck";
  r.model = model_name(m);
  r.criterion = "congestion before the corridor only: flow into the corridor >= flow out of room 2 - 0.05 /s";
  // Agents leave when their body touches the exit marker in the doorway at
  // x = 25, before their centre gets there: room 2's outflow is counted 1 m
  // before the exit wall, across the whole room.
  const Segment2 into{{10, 4.5}, {10, 5.5}}, out_of{{24, 0}, {24, 10}};
  std::vector<double> j_in, j_out, times;
  bool pass = true;
  SceneTrace first;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    SceneTrace t = run_seed(c, "rimea-12-bottleneck.toml", m, static_cast<std::uint64_t>(seed));
    j_in.push_back(steady_flow(crossing_times(t, into)));
    j_out.push_back(steady_flow(crossing_times(t, out_of)));
    times.push_back(t.evacuation_time_s);
    pass = pass && t.all_out();
    if (seed == 1) first = std::move(t);
  }
  r.per_seed["flow_into_corridor_per_s"] = j_in;
  r.per_seed["flow_out_of_room_2_per_s"] = j_out;
  r.figures["flow_into_corridor_per_s"] = median(j_in);
  r.figures["flow_out_of_room_2_per_s"] = median(j_out);
  r.pass = pass && median(j_in) >= median(j_out) - 0.05;
  r.measured = "into the corridor " + fixed(median(j_in), 2) + " /s, out of room 2 " + fixed(median(j_out), 2) +
               " /s (medians), out in " + fixed(median(times), 1) + " s";
  render::XyChart chart;
  chart.title = "RiMEA 12: N-t at the corridor's entrance and the last exit (" + r.model + ", seed 1)";
  chart.x.title = "time [s]";
  chart.y.title = "agents through";
  chart.series = crossings_over_time(
      {{"into the corridor (x = 10)", crossing_times(first, into)}, {"out of room 2 (x = 24)", crossing_times(first, out_of)}});
  chart.legend_corner = render::Corner::bottom_right;
  write_chart(c, r, chart, "rimea-12-" + r.model + ".png");
  return r;
}

}  // namespace throng::validation
