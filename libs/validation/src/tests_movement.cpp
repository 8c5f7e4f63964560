// RiMEA 3.0 tests 1 (corridor speed), 6 (corner) and 7 (demographics).
#include "throng/validation/scene_trace.hpp"
#include "throng/validation/statistics.hpp"
#include "throng/validation/validation.hpp"

#include "test_support.hpp"

#include <algorithm>
#include <cmath>

namespace throng::validation {

namespace {

TestResult start(const char* id, const char* title, crowd::LocalModel m, const char* criterion) {
  TestResult r;
  r.id = id;
  r.title = title;
  r.model = model_name(m);
  r.criterion = criterion;
  return r;
}

Segment2 gate(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y1}}; }

// How deep a disc of radius r at p reaches into the box (0 when clear).
double depth_into_box(const Vec2& p, double r, const Aabb2& box) {
  const Vec2 nearest = p.cwiseMax(box.min).cwiseMin(box.max);
  const double d = (p - nearest).norm();
  if (box.contains(p)) {
    const double inside = std::min({p.x() - box.min.x(), box.max.x() - p.x(), p.y() - box.min.y(), box.max.y() - p.y()});
    return r + inside;
  }
  return std::max(0.0, r - d);
}

}  // namespace

TestResult test_corridor_speed(Context& c, crowd::LocalModel m) {
  TestResult r = start("rimea-1", "corridor speed", m, "26 s <= t <= 34 s over the 40 m (ideal 30.1 s); |t - 40/v0| <= v0/(2a) + dt");
  const PreparedScene& scene = c.scene("rimea-01-corridor.toml");
  const double a = scene.spec.profiles.front().max_acceleration;
  bool pass = true;
  std::vector<double> times, errors;
  SceneTrace first;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    SceneTrace t = run_seed(c, "rimea-01-corridor.toml", m, static_cast<std::uint64_t>(seed));
    const auto t0 = crossing_time(t.tracks.at(0), gate(1, 0, 1, 2));
    const auto t1 = crossing_time(t.tracks.at(0), gate(41, 0, 41, 2));
    const double v0 = t.agents.at(0).preferred_speed;
    const double time = t0 && t1 ? *t1 - *t0 : 1e9;
    const double error = std::abs(time - 40 / v0);
    times.push_back(time);
    errors.push_back(error);
    pass = pass && time >= 26 && time <= 34 && error <= v0 / (2 * a) + t.dt;
    if (seed == 1) first = std::move(t);
  }
  r.pass = pass;
  r.per_seed["time_s"] = times;
  r.figures["time_s_median"] = median(times);
  r.figures["error_s_max"] = *std::max_element(errors.begin(), errors.end());
  r.measured = "t = " + fixed(median(times), 2) + " s (median; " + fixed(*std::min_element(times.begin(), times.end()), 2) +
               "-" + fixed(*std::max_element(times.begin(), times.end()), 2) + "), |t - 40/v0| <= " +
               fixed(r.figures["error_s_max"], 2) + " s";

  render::XyChart chart;
  chart.title = "RiMEA 1: speed along the corridor (" + r.model + ", seed 1)";
  chart.x.title = "x [m]";
  chart.y.title = "speed [m/s]";
  chart.y.min = 0;
  chart.y.max = 1.6;
  render::Series s = make_series("speed");
  const AgentTrack& track = first.tracks.at(0);
  for (std::size_t i = 0; i < track.position.size(); ++i) s.points.emplace_back(track.position[i].x(), track.velocity[i].norm());
  chart.series.push_back(s);
  chart.lines.push_back({render::Orientation::horizontal, 1.33, "preferred 1.33 m/s"});
  chart.bands.push_back({render::Orientation::vertical, 1, 41, "measured section"});
  r.plots.push_back(c.plot_path("rimea-1-" + r.model + ".png"));
  render::write_png(render::draw_xy_chart(chart), c.options().out_dir / r.plots.back());
  return r;
}

TestResult test_corner(Context& c, crowd::LocalModel m) {
  TestResult r = start("rimea-6", "corner", m,
                       "all 20 arrive; no centre and no body inside the wall block x in [0,10], y in [2,12]");
  Aabb2 block;
  block.add(Vec2(0, 2));
  block.add(Vec2(10, 12));
  bool pass = true;
  std::vector<double> out, centres_inside, depth;
  SceneTrace first;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    SceneTrace t = run_seed(c, "rimea-06-corner.toml", m, static_cast<std::uint64_t>(seed));
    std::size_t inside = 0;
    double deepest = 0;
    for (std::size_t id = 0; id < t.tracks.size(); ++id) {
      const double radius = id < t.agents.size() ? t.agents[id].radius : 0.25;
      for (const Vec2& p : t.tracks[id].position) {
        if (p.x() > block.min.x() && p.x() < block.max.x() && p.y() > block.min.y() && p.y() < block.max.y()) ++inside;
        deepest = std::max(deepest, depth_into_box(p, radius, block));
      }
    }
    out.push_back(static_cast<double>(t.exited));
    centres_inside.push_back(static_cast<double>(inside));
    depth.push_back(deepest);
    // 1 mm: the integration's rounding; a body grazing the corner by more fails.
    pass = pass && t.all_out() && inside == 0 && deepest <= 1e-3;
    if (seed == 1) first = std::move(t);
  }
  r.pass = pass;
  r.per_seed["arrived"] = out;
  r.per_seed["centre_samples_inside"] = centres_inside;
  r.per_seed["max_body_depth_m"] = depth;
  r.figures["max_body_depth_m"] = *std::max_element(depth.begin(), depth.end());
  r.figures["min_arrived"] = *std::min_element(out.begin(), out.end());
  r.measured = fixed(r.figures["min_arrived"], 0) + "/20 arrived (worst seed), centres inside: " +
               fixed(*std::max_element(centres_inside.begin(), centres_inside.end()), 0) +
               ", deepest body reach into the block " + fixed(1000 * r.figures["max_body_depth_m"], 1) + " mm";

  render::XyChart chart;
  chart.title = "RiMEA 6: trajectories round the corner (" + r.model + ", seed 1)";
  chart.x.title = "x [m]";
  chart.y.title = "y [m]";
  chart.x.min = -0.5, chart.x.max = 12.5, chart.y.min = -0.5, chart.y.max = 12.5;
  chart.frame.width = chart.frame.height = 720;
  for (auto wall : {make_series("walls", {{0, 0}, {12, 0}, {12, 12}}), make_series("", {{0, 2}, {10, 2}, {10, 12}})}) {
    wall.colour = render::Rgba{40, 40, 40, 255};
    wall.width_px = 3;
    chart.series.push_back(std::move(wall));
  }
  for (const AgentTrack& track : first.tracks) {
    render::Series s;
    s.colour = render::Rgba{31, 119, 180, 140};
    s.width_px = 1.2;
    for (const Vec2& p : track.position) s.points.push_back(p);
    chart.series.push_back(std::move(s));
  }
  r.plots.push_back(c.plot_path("rimea-6-" + r.model + ".png"));
  render::write_png(render::draw_xy_chart(chart), c.options().out_dir / r.plots.back());
  return r;
}

TestResult test_demographics(Context& c, crowd::LocalModel m) {
  TestResult r = start("rimea-7", "demographics", m,
                       "drawn walking speeds (medians over seeds): mean and SD within 0.05 of the assigned; KS test p > 0.05");
  const PreparedScene& scene = c.scene("rimea-07-demographics.toml");
  const scenario::Distribution& d = scene.spec.profiles.front().preferred_speed;
  std::vector<double> means, sds, ps, realised;
  std::vector<double> all;
  for (int seed = 1; seed <= c.options().seeds; ++seed) {
    const SceneTrace t = run_seed(c, "rimea-07-demographics.toml", m, static_cast<std::uint64_t>(seed));
    std::vector<double> speeds;
    for (const output::TrajectoryAgent& a : t.agents) speeds.push_back(a.preferred_speed);
    // What they walked: each agent's median speed once under way.
    for (const AgentTrack& track : t.tracks) {
      std::vector<double> v;
      for (const Vec2& vel : track.velocity)
        if (vel.norm() > 0.1) v.push_back(vel.norm());
      if (!v.empty()) realised.push_back(median(v));
    }
    const KsResult ks = ks_test_normal(speeds, d.mean, d.sd);
    means.push_back(mean(speeds));
    sds.push_back(sample_sd(speeds));
    ps.push_back(ks.p_value);
    all.insert(all.end(), speeds.begin(), speeds.end());
  }
  // Judged on the medians over seeds: at the 5 % level a KS test rejects a
  // true distribution in one seed of twenty, so "every seed" would fail a
  // faithful sampler about every other 10-seed run.
  r.pass = std::abs(median(means) - d.mean) <= 0.05 && std::abs(median(sds) - d.sd) <= 0.05 && median(ps) > 0.05;
  r.per_seed["mean_mps"] = means;
  r.per_seed["sd_mps"] = sds;
  r.per_seed["ks_p"] = ps;
  r.figures["mean_mps_median"] = median(means);
  r.figures["sd_mps_median"] = median(sds);
  r.figures["ks_p_min"] = *std::min_element(ps.begin(), ps.end());
  r.figures["ks_p_median"] = median(ps);
  r.figures["realised_walking_speed_median"] = median(realised);
  r.measured = "mean " + fixed(median(means), 3) + ", SD " + fixed(median(sds), 3) + " (assigned " + fixed(d.mean, 2) +
               ", " + fixed(d.sd, 2) + "), KS p " + fixed(r.figures["ks_p_median"], 2) + " (lowest seed " +
               fixed(r.figures["ks_p_min"], 2) + "); walked " +
               fixed(median(realised), 2) + " m/s (median)";

  // The empirical distribution of every seed's draws against the assigned normal.
  std::sort(all.begin(), all.end());
  render::XyChart chart;
  chart.title = "RiMEA 7: drawn walking speeds (" + std::to_string(all.size()) + " agents, " +
                std::to_string(c.options().seeds) + " seeds)";
  chart.x.title = "walking speed [m/s]";
  chart.y.title = "cumulative share";
  chart.y.min = 0;
  chart.y.max = 1;
  render::Series ecdf = make_series("drawn");
  for (std::size_t i = 0; i < all.size(); ++i)
    ecdf.points.emplace_back(all[i], (static_cast<double>(i) + 1) / static_cast<double>(all.size()));
  render::Series cdf = make_series("N(" + fixed(d.mean, 2) + ", " + fixed(d.sd, 2) + ")");
  cdf.dashed = true;
  for (int i = 0; i <= 100; ++i) {
    const double x = all.front() + (all.back() - all.front()) * i / 100.0;
    cdf.points.emplace_back(x, normal_cdf(x, d.mean, d.sd));
  }
  chart.series = {ecdf, cdf};
  chart.legend_corner = render::Corner::bottom_right;
  r.plots.push_back(c.plot_path("rimea-7-" + r.model + ".png"));
  render::write_png(render::draw_xy_chart(chart), c.options().out_dir / r.plots.back());

  // What they walked: each agent's median speed once under way, against what it was given.
  render::Histogram walked = render::make_histogram(realised, 0.4, 2.0, 32);
  walked.title = "RiMEA 7: walked speeds in the corridor (" + r.model + ")";
  walked.subtitle = "each agent's median speed while moving, " + std::to_string(c.options().seeds) +
                    " seeds; drawn walking speeds N(" + fixed(d.mean, 2) + ", " + fixed(d.sd, 2) + ")";
  walked.x.title = "speed [m/s]";
  walked.y.title = "agents";
  walked.lines.push_back({render::Orientation::vertical, d.mean, "assigned mean"});
  r.plots.push_back(c.plot_path("rimea-7-walked-" + r.model + ".png"));
  render::write_png(render::draw_histogram(walked), c.options().out_dir / r.plots.back());
  return r;
}

}  // namespace throng::validation
