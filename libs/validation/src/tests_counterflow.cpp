// Counterflow in a corridor, after the NIST / ISO 20414 counterflow
// verification: 150 people cross a 2 m wide, 20 m long corridor between two
// rooms, a fraction of them the other way. Pass: no deadlock (everyone out in
// every seed, within the scene's step cap) and the mean time through the
// corridor rising with the fraction against.
#include "throng/validation/scene_trace.hpp"
#include "throng/validation/statistics.hpp"
#include "throng/validation/validation.hpp"

#include "test_support.hpp"

#include "throng/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace throng::validation {

namespace {

constexpr const char* kScene = "counterflow.toml";
constexpr std::size_t kPeople = 150;
constexpr double kFractions[] = {0.0, 0.1, 0.3, 0.5};  // of the people, walking west
constexpr double kRiseTolerance = 0.05;  // travel times may dip this much between fractions (seed noise)

// The scene with `against` of its people in the westbound spawner (none: the
// spawner is left out) and the rest eastbound.
void split(scenario::SceneSpec& spec, std::size_t against) {
  auto named = [&](const char* name) {
    return std::find_if(spec.spawners.begin(), spec.spawners.end(),
                        [&](const scenario::SpawnerSpec& s) { return s.name == name; });
  };
  const auto east = named("eastbound"), west = named("westbound");
  if (east == spec.spawners.end() || west == spec.spawners.end())
    throw InputError(spec.file, "counterflow: the scene needs spawners \"eastbound\" and \"westbound\"");
  east->count = kPeople - against;
  west->count = against;
  for (const auto& s : {east, west})
    if (const std::string why = scenario::capacity_problem(*s, s->count, scenario::smallest_radius(spec, *s)); !why.empty())
      throw InputError(spec.file, "counterflow: spawner \"" + s->name + "\": " + why, s->line);
  if (against == 0) spec.spawners.erase(west);
}

// The corridor's two mouths: its time is the walk between them, whichever
// way (the rooms' queues at the mouths, which shrink as the people split
// between the rooms, are left out).
const Segment2 kWestMouth{{8, 3}, {8, 5}}, kEastMouth{{28, 3}, {28, 5}};

double mean_corridor_s(const SceneTrace& t) {
  double sum = 0;
  std::size_t n = 0;
  for (const AgentTrack& track : t.tracks) {
    const std::optional<double> west = crossing_time(track, kWestMouth), east = crossing_time(track, kEastMouth);
    if (!west || !east) continue;
    sum += std::abs(*east - *west);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0;
}

}  // namespace

TestResult test_counterflow(Context& c, crowd::LocalModel m) {
  TestResult r;
  r.id = "counterflow";
  r.title = "counterflow";
  r.model = model_name(m);
  r.criterion = "fractions 0, 0.1, 0.3, 0.5 against in a 2 m corridor: everyone out in every seed (no deadlock), "
                "the mean time through the corridor rising with the fraction";
  render::XyChart chart;
  chart.title = "Counterflow in a 2 m corridor, 150 people (" + r.model + ")";
  chart.subtitle = "median over " + std::to_string(c.options().seeds) + " seeds of the mean time from mouth to mouth";
  chart.x.title = "fraction walking against the main flow";
  chart.y.title = "mean time through the corridor [s]";
  chart.x.min = 0, chart.x.max = 0.55, chart.y.min = 0;
  render::Series series = make_series("time through the corridor", {}, render::SeriesStyle::line_and_points);
  bool everyone_out = true, rising = true;
  double last = 0, worst_out = 100;
  std::size_t overlaps = 0;
  std::string text;
  for (const double f : kFractions) {
    const auto against = static_cast<std::size_t>(std::lround(f * static_cast<double>(kPeople)));
    std::vector<double> travel, out;
    for (int seed = 1; seed <= c.options().seeds; ++seed) {
      c.progress(std::string(kScene) + " " + fixed(f, 1) + " against " + r.model + " seed " + std::to_string(seed));
      TraceOptions o{m, static_cast<std::uint64_t>(seed), std::nullopt, c.options().threads, {}};
      o.adjust = [&](scenario::SceneSpec& spec) { split(spec, against); };
      const SceneTrace t = run_trace(c.scene(kScene), o);
      everyone_out = everyone_out && t.all_out();
      out.push_back(t.spawned ? 100.0 * static_cast<double>(t.exited) / static_cast<double>(t.spawned) : 0);
      travel.push_back(mean_corridor_s(t));
      overlaps += t.collisions + t.wall_penetrations;
    }
    const double value = median(travel);
    rising = rising && value >= last * (1 - kRiseTolerance);
    last = value;
    worst_out = std::min(worst_out, *std::min_element(out.begin(), out.end()));
    r.per_seed["travel_s_" + fixed(f, 1)] = travel;
    r.per_seed["out_percent_" + fixed(f, 1)] = out;
    r.figures["travel_s_" + fixed(f, 1)] = value;
    series.points.emplace_back(f, value);
    text += (text.empty() ? "" : ", ") + fixed(f, 1) + ": " + fixed(value, 1) + " s";
  }
  r.figures["out_percent_min"] = worst_out;
  r.figures["overlap_steps"] = static_cast<double>(overlaps);
  r.pass = everyone_out && rising;
  r.measured = "corridor " + text + "; worst seed " + fixed(worst_out, 0) + " % out; " + std::to_string(overlaps) +
               " overlapping pair- and wall-steps";
  chart.series.push_back(series);
  r.plots.push_back(c.plot_path("counterflow-" + r.model + ".png"));
  render::write_png(render::draw_xy_chart(chart), c.options().out_dir / r.plots.back());
  return r;
}

}  // namespace throng::validation
