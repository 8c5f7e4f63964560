#include "behaviour_metrics.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <numbers>

namespace throng::runtime::detail {
namespace {

constexpr double kTurnSpeed = 0.1;      // [m/s] slower, a heading is noise (heading rate skips the step)
constexpr double kFlipSpeed = 0.05;     // [m/s] a velocity component this small has no sign
constexpr double kDesiredSpeed = 0.01;  // [m/s] below, the preferred velocity is only the
                                        // symmetry-breaking perturbation: no direction to flip along
// [m] beyond the radius: farther walls give no clearance (searching 0.5 m
// cost 2 % of the evacuation's run time).
constexpr double kWallClearanceSearch = 0.25;
constexpr double kCellM = 0.5;          // [m] density cell, as the density map (libs/render/src/run_plots.cpp)
constexpr double kCountRadiusM = PeakDensityGrid::kCountRadiusM;
constexpr double kHighDensity = PeakDensityGrid::kHighDensity;
constexpr std::size_t kMaxCells = 8'000'000;  // the cell side doubles until the grid fits (16 B per cell)
constexpr std::size_t kGrain = 512;

// std::hypot guards against overflow that speeds never reach, at several
// times the cost: this runs per agent-step.
double norm(double x, double y) { return std::sqrt(x * x + y * y); }

bool measurable(const crowd::AgentState& a, std::size_t i) {
  return std::isfinite(a.px[i]) && std::isfinite(a.py[i]) && std::isfinite(a.radius[i]) && a.radius[i] > 0;
}

MetricSpread spread_of(std::vector<double> values, double sum) {
  MetricSpread s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.p50 = sorted_percentile(values, 0.5);
  s.p95 = sorted_percentile(values, 0.95);
  s.mean = sum / static_cast<double>(values.size());
  s.count = values.size();
  return s;
}

}  // namespace

void LogHistogram::add(double value) {
  if (std::isnan(value)) return;
  std::size_t bin = 0;
  if (value >= kHigh) {
    bin = kBins - 1;
  } else if (value >= kLow) {
    const auto k = static_cast<std::size_t>(std::floor(std::log10(value / kLow) * kPerDecade));
    bin = std::min<std::size_t>(k + 1, kBins - 2);
  }
  ++bins_[bin];
  ++count_;
}

void LogHistogram::merge(const LogHistogram& other) {
  for (std::size_t b = 0; b < kBins; ++b) bins_[b] += other.bins_[b];
  count_ += other.count_;
}

double LogHistogram::percentile(double q) const {
  if (count_ == 0) return 0;
  const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
  std::uint64_t below = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    if (bins_[b] == 0) continue;
    if (static_cast<double>(below + bins_[b]) >= rank || b == kBins - 1) {
      const double f = std::clamp((rank - static_cast<double>(below)) / static_cast<double>(bins_[b]), 0.0, 1.0);
      if (b == 0) return f * kLow;
      if (b == kBins - 1) return kHigh;
      const double lo = kLow * std::pow(10.0, static_cast<double>(b - 1) / kPerDecade);
      return lo * std::pow(10.0, f / kPerDecade);
    }
    below += bins_[b];
  }
  return kHigh;
}

double sorted_percentile(std::span<const double> values, double q) {
  if (values.empty()) return 0;
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(at));
  if (k + 1 >= values.size()) return values.back();
  return values[k] + (at - static_cast<double>(k)) * (values[k + 1] - values[k]);
}

BehaviourAccumulator::BehaviourAccumulator(const Options& options) : options_(options) {
  if (!options_.contacts) return;
  Aabb2 box = options_.density_box;
  if (box.empty()) box.add(Vec2::Zero());
  box.min -= Vec2(kCountRadiusM, kCountRadiusM);  // an agent at the edge counts in the cells around it
  box.max += Vec2(kCountRadiusM, kCountRadiusM);
  density_ = PeakDensityGrid(box, kCellM, kMaxCells);
}

void BehaviourAccumulator::add_agent(std::uint32_t id, const crowd::AgentParams& params) {
  if (tracks_.size() <= id) tracks_.resize(id + 1);
  Track& t = tracks_[id];
  t.preferred_speed = params.preferred_speed;
  t.vx = params.velocity.x();
  t.vy = params.velocity.y();
}

void BehaviourAccumulator::set_leg(std::uint32_t id, std::size_t leg, double length_m) {
  Track& t = tracks_[id];
  if (leg < t.legs) return;
  t.legs = static_cast<std::uint32_t>(leg + 1);
  t.shortest_m += length_m;
}

void BehaviourAccumulator::arrived(std::uint32_t id, std::size_t legs, double travel_s) {
  Track& t = tracks_[id];
  t.arrived = t.legs == legs;  // a leg never planned leaves the shortest length unknown
  t.travel_s = travel_s;
}

void BehaviourAccumulator::observe_motion(const crowd::AgentState& a, std::span<const std::uint8_t> walking) {
  const double dt = options_.dt;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, a.size(), kGrain), [&](const tbb::blocked_range<std::size_t>& range) {
    Tally& tally = tallies_.local();
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!walking[i]) continue;
      Track& t = tracks_[a.id[i].value];
      const double vx = a.vx[i], vy = a.vy[i];
      const double speed = norm(vx, vy), before = norm(t.vx, t.vy);
      t.walked_m += speed * dt;
      if (t.preferred_speed > 0) t.speed_ratio_sum += speed / t.preferred_speed;
      ++t.speed_samples;
      const double acceleration = norm(vx - t.vx, vy - t.vy) / dt;
      t.acceleration_sum += acceleration;
      tally.acceleration.add(acceleration);
      if (speed > kTurnSpeed && before > kTurnSpeed) {
        const double turn = std::abs(std::atan2(t.vx * vy - t.vy * vx, t.vx * vx + t.vy * vy));
        const double rate = turn * (180 / std::numbers::pi) / dt;
        t.heading_rate_sum += rate;
        ++t.heading_samples;
        tally.heading_rate.add(rate);
      }
      const double desired = norm(a.pref_vx[i], a.pref_vy[i]);
      if (desired > kDesiredSpeed) {
        const double along = (vx * a.pref_vx[i] + vy * a.pref_vy[i]) / desired;
        const std::int8_t sign = along > kFlipSpeed ? 1 : along < -kFlipSpeed ? -1 : 0;
        if (sign != 0) {
          if (t.last_sign != 0 && sign != t.last_sign) ++t.flips;
          t.last_sign = sign;
        }
      }
      t.vx = vx;
      t.vy = vy;
    }
  });
}

std::vector<std::uint64_t> BehaviourAccumulator::overlapping_pairs(const crowd::AgentState& a) const {
  // Sweep along x: only called on steps where count_collisions saw an
  // overlap, which a working local model makes rare.
  std::vector<std::uint32_t> order;
  order.reserve(a.size());
  double max_radius = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (measurable(a, i)) {
      order.push_back(static_cast<std::uint32_t>(i));
      max_radius = std::max(max_radius, a.radius[i]);
    }
  std::sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) {
    return a.px[i] < a.px[j] || (a.px[i] == a.px[j] && i < j);
  });
  std::vector<std::uint64_t> pairs;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t i = order[k];
    for (std::size_t m = k + 1; m < order.size() && a.px[order[m]] - a.px[i] < a.radius[i] + max_radius; ++m) {
      const std::uint32_t j = order[m];
      const double d = std::hypot(a.px[j] - a.px[i], a.py[j] - a.py[i]);
      if (!(d < a.radius[i] + a.radius[j] - options_.tolerance)) continue;
      const std::uint64_t lo = std::min(a.id[i].value, a.id[j].value), hi = std::max(a.id[i].value, a.id[j].value);
      pairs.push_back(lo << 32 | hi);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::size_t BehaviourAccumulator::observe_contacts(const crowd::AgentState& a, const crowd::WallIndex* walls,
                                                   const crowd::CollisionCount& counted) {
  if (!options_.contacts) return 0;
  if (counted.pairs > 0) {
    std::vector<std::uint64_t> now = overlapping_pairs(a);
    // A pair overlapping now and not at the last step starts an episode.
    std::size_t k = 0;
    for (const std::uint64_t p : now) {
      while (k < pairs_before_.size() && pairs_before_[k] < p) ++k;
      if (k == pairs_before_.size() || pairs_before_[k] != p) ++pair_episodes_;
    }
    pairs_before_ = std::move(now);
  } else {
    pairs_before_.clear();
  }
  if (!walls || walls->empty()) return 0;
  const double tolerance = options_.tolerance;
  const WallPass pass = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, a.size(), kGrain), WallPass{},
      [&](const tbb::blocked_range<std::size_t>& range, WallPass acc) {
        std::vector<std::uint32_t> near;
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          if (!measurable(a, i)) continue;
          Track& t = tracks_[a.id[i].value];
          const Vec2 p(a.px[i], a.py[i]);
          const double r = a.radius[i];
          near.clear();
          walls->near(p, r + kWallClearanceSearch, near);
          double d = std::numeric_limits<double>::infinity();
          for (const std::uint32_t w : near) d = std::min(d, walls->walls()[w].distance(p));
          if (!near.empty()) acc.min_clearance_m = std::min(acc.min_clearance_m, d - r);
          const bool contact = r - tolerance > 0 && d < r - tolerance;  // as count_collisions' wall penetrations
          if (contact) {
            ++acc.contacts;
            acc.max_overlap_m = std::max(acc.max_overlap_m, r - d);
            if (!t.wall_contact) ++acc.episodes;
          }
          t.wall_contact = contact;
        }
        return acc;
      },
      [](WallPass x, const WallPass& y) {  // exact: the same in any grouping
        x.contacts += y.contacts;
        x.episodes += y.episodes;
        x.max_overlap_m = std::max(x.max_overlap_m, y.max_overlap_m);
        x.min_clearance_m = std::min(x.min_clearance_m, y.min_clearance_m);
        return x;
      });
  wall_episodes_ += pass.episodes;
  max_wall_overlap_m_ = std::max(max_wall_overlap_m_, pass.max_overlap_m);
  min_wall_clearance_m_ = std::min(min_wall_clearance_m_, pass.min_clearance_m);
  return pass.contacts;
}

void BehaviourAccumulator::sample_density(const crowd::AgentState& a) {
  if (!options_.contacts) return;
  for (std::size_t i = 0; i < a.size(); ++i) density_.count(a.px[i], a.py[i]);
  density_.end_frame();
}

BehaviourMetrics BehaviourAccumulator::result() const {
  BehaviourMetrics m;
  m.contacts_measured = options_.contacts;
  Tally total;
  for (const Tally& t : tallies_) {  // exact: any order gives the same counts
    total.acceleration.merge(t.acceleration);
    total.heading_rate.merge(t.heading_rate);
  }
  if (options_.contacts) {
    m.collision_episodes = pair_episodes_;
    m.wall_contact_episodes = wall_episodes_;
    m.max_wall_overlap_m = max_wall_overlap_m_;
    if (std::isfinite(min_wall_clearance_m_)) m.min_wall_clearance_m = min_wall_clearance_m_;
  }

  // Per-agent sums in id order: the same floating-point sums every run.
  std::vector<double> path_ratios, time_ratios;
  double path_sum = 0, time_sum = 0, speed_ratio_sum = 0, acceleration_sum = 0, heading_sum = 0;
  std::uint64_t speed_samples = 0, motion_samples = 0, heading_samples = 0;
  for (const Track& t : tracks_) {
    m.walked_m += t.walked_m;
    m.speed_sign_flips += t.flips;
    acceleration_sum += t.acceleration_sum;
    motion_samples += t.speed_samples;
    heading_sum += t.heading_rate_sum;
    heading_samples += t.heading_samples;
    if (t.preferred_speed > 0) {
      speed_ratio_sum += t.speed_ratio_sum;
      speed_samples += t.speed_samples;
    }
    if (!t.arrived || !(t.shortest_m >= 0.01)) continue;  // spawned on its goal: no ratio
    path_ratios.push_back(t.walked_m / t.shortest_m);
    path_sum += path_ratios.back();
    if (t.preferred_speed > 0) {
      time_ratios.push_back(t.travel_s / (t.shortest_m / t.preferred_speed));
      time_sum += time_ratios.back();
    }
  }
  m.path_length_ratio = spread_of(std::move(path_ratios), path_sum);
  m.travel_time_ratio = spread_of(std::move(time_ratios), time_sum);
  if (speed_samples > 0) m.speed_ratio = speed_ratio_sum / static_cast<double>(speed_samples);
  const auto from_histogram = [](const LogHistogram& h, double sum, std::uint64_t samples) {
    MetricSpread s;
    if (h.count() == 0) return s;
    s.p50 = h.percentile(0.5);
    s.p95 = h.percentile(0.95);
    s.mean = sum / static_cast<double>(samples);
    s.count = h.count();
    return s;
  };
  m.acceleration_mps2 = from_histogram(total.acceleration, acceleration_sum, motion_samples);
  m.heading_rate_deg_s = from_histogram(total.heading_rate, heading_sum, heading_samples);

  m.density_cell_m = density_.cell_m();
  m.density_peak_per_m2 = density_.peak_per_m2();
  m.density_area_above_4_m2 = density_.area_above_m2(kHighDensity);
  return m;
}

}  // namespace throng::runtime::detail
