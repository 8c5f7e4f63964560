// The behaviour metrics: hand-made motions through the accumulator, then a
// real run of the evacuation scene and its determinism across threads.
#include "throng/crowd/collisions.hpp"
#include "throng/scenario/scene.hpp"
#include "throng/scenario/scene_overrides.hpp"
#include "throng/scenario/scene_world.hpp"
#include "throng/runtime/simulation.hpp"
#include "throng/scenario/scene_runtime.hpp"

// The accumulator is the runtime's own (not installed): included from the source tree.
#include "../../libs/runtime/src/behaviour_metrics.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <unistd.h>

namespace throng::runtime {
namespace {

using namespace scenario;

using runtime::detail::BehaviourAccumulator;
using runtime::detail::LogHistogram;

constexpr double kDt = 0.1;

crowd::AgentState crowd_of(std::initializer_list<Vec2> positions, double radius = 0.25, double speed = 1.0) {
  crowd::AgentState agents;
  for (const Vec2& p : positions) agents.add({.position = p, .radius = radius, .preferred_speed = speed});
  return agents;
}

BehaviourAccumulator accumulator_for(const crowd::AgentState& agents, bool contacts = true) {
  BehaviourAccumulator::Options o;
  o.dt = kDt;
  o.contacts = contacts;
  o.density_box.add(Vec2(-5, -5));
  o.density_box.add(Vec2(5, 5));
  BehaviourAccumulator acc(o);
  for (std::size_t i = 0; i < agents.size(); ++i)
    acc.add_agent(agents.id[i].value, {.position = Vec2(agents.px[i], agents.py[i]), .radius = agents.radius[i],
                                       .preferred_speed = agents.preferred_speed[i]});
  return acc;
}

std::vector<std::uint8_t> all_walking(const crowd::AgentState& agents) {
  return std::vector<std::uint8_t>(agents.size(), 1);
}

TEST(LogHistogram, PercentilesOfAKnownSampleWithinABin) {
  LogHistogram h;
  EXPECT_EQ(h.percentile(0.5), 0);
  for (int v = 1; v <= 1000; ++v) h.add(v);
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.percentile(0.5), 500, 500 * 0.037);
  EXPECT_NEAR(h.percentile(0.95), 950, 950 * 0.037);
  EXPECT_NEAR(h.percentile(1.0), 1000, 1000 * 0.037);
  // Zeros sit in the first bin; values past the top in the last.
  LogHistogram z;
  for (int k = 0; k < 90; ++k) z.add(0);
  for (int k = 0; k < 10; ++k) z.add(2e6);
  EXPECT_LT(z.percentile(0.5), 1e-4);
  EXPECT_EQ(z.percentile(0.95), LogHistogram::kHigh);
  // Merging is adding counts.
  LogHistogram a, b;
  for (int v = 1; v <= 500; ++v) a.add(v);
  for (int v = 501; v <= 1000; ++v) b.add(v);
  a.merge(b);
  EXPECT_EQ(a.percentile(0.5), h.percentile(0.5));
}

TEST(SortedPercentile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(runtime::detail::sorted_percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(runtime::detail::sorted_percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(runtime::detail::sorted_percentile(v, 1), 4);
  EXPECT_DOUBLE_EQ(runtime::detail::sorted_percentile(v, 0.95), 3.85);
  EXPECT_EQ(runtime::detail::sorted_percentile({}, 0.5), 0);
}

TEST(LengthUntilWithin, StopsWhereTheTargetIsReached) {
  const std::vector<Vec2> line{{0, 0}, {4, 0}, {4, 3}};
  const auto to_end = [](const Vec2& q) { return (q - Vec2(4, 3)).norm(); };
  EXPECT_NEAR(runtime::detail::length_until_within(line, 0.5, to_end), 6.5, 1e-9);
  EXPECT_NEAR(runtime::detail::length_until_within(line, 0.0, to_end), 7.0, 1e-9);
  EXPECT_EQ(runtime::detail::length_until_within(line, 10, to_end), 0);
}

// Two agents cross twice: overlapping for 3 steps, apart, overlapping again.
TEST(BehaviourAccumulator, CountsEachOverlapStretchOnce) {
  crowd::AgentState agents = crowd_of({{0, 0}, {2, 0}});
  BehaviourAccumulator acc = accumulator_for(agents);
  const std::vector<double> gaps{2, 1, 0.45, 0.4, 0.45, 1, 2, 0.3, 2, 0.5};  // centre distance per step
  std::size_t pair_steps = 0;
  for (const double gap : gaps) {
    agents.px[1] = gap;
    const crowd::CollisionCount counted = crowd::count_collisions(agents, nullptr);
    pair_steps += counted.pairs;
    acc.observe_contacts(agents, nullptr, counted);
  }
  EXPECT_EQ(pair_steps, 4u);  // 0.45, 0.4, 0.45, 0.3 (0.5 only touches)
  const BehaviourMetrics m = acc.result();
  EXPECT_TRUE(m.contacts_measured);
  EXPECT_EQ(m.collision_episodes, 2u);
}

TEST(BehaviourAccumulator, CountsWallContactStretchesAndClearance) {
  crowd::AgentState agents = crowd_of({{0, 1}});
  const crowd::WallIndex walls({Segment2{Vec2(-5, 0), Vec2(5, 0)}});
  BehaviourAccumulator acc = accumulator_for(agents);
  for (const double y : {1.0, 0.2, 0.15, 0.5, 0.24, 3.0}) {
    agents.py[0] = y;
    const crowd::CollisionCount counted = crowd::count_collisions(agents, &walls);
    EXPECT_EQ(acc.observe_contacts(agents, &walls, counted), counted.wall_penetrations) << "y " << y;
  }
  const BehaviourMetrics m = acc.result();
  EXPECT_EQ(m.wall_contact_episodes, 2u);
  EXPECT_NEAR(m.max_wall_overlap_m, 0.10, 1e-12);
  ASSERT_TRUE(m.min_wall_clearance_m.has_value());
  EXPECT_NEAR(*m.min_wall_clearance_m, -0.10, 1e-12);
}

// One agent walks 10 m straight at its preferred speed and arrives.
TEST(BehaviourAccumulator, StraightWalkHasRatiosOfOne) {
  crowd::AgentState agents = crowd_of({{0, 0}}, 0.25, 1.0);
  agents.vx[0] = 1.0;  // already walking: no start from rest
  BehaviourAccumulator acc = accumulator_for(agents);
  acc.add_agent(0, {.position = Vec2(0, 0), .velocity = Vec2(1, 0), .radius = 0.25, .preferred_speed = 1.0});
  acc.set_leg(0, 0, 10.0);
  EXPECT_FALSE(acc.wants_leg(0, 0));
  EXPECT_TRUE(acc.wants_leg(0, 1));
  agents.pref_vx[0] = 1.0;
  for (int k = 0; k < 100; ++k) {
    agents.px[0] += kDt;
    acc.observe_motion(agents, all_walking(agents));
  }
  acc.arrived(0, 1, 10.0);
  const BehaviourMetrics m = acc.result();
  EXPECT_NEAR(m.walked_m, 10.0, 1e-9);
  EXPECT_EQ(m.path_length_ratio.count, 1u);
  EXPECT_NEAR(m.path_length_ratio.p50, 1.0, 1e-9);
  EXPECT_NEAR(m.path_length_ratio.mean, 1.0, 1e-9);
  EXPECT_NEAR(m.travel_time_ratio.p95, 1.0, 1e-9);
  ASSERT_TRUE(m.speed_ratio.has_value());
  EXPECT_NEAR(*m.speed_ratio, 1.0, 1e-12);
  EXPECT_EQ(m.speed_sign_flips, 0u);
  EXPECT_LT(m.acceleration_mps2.p95, 1e-3);
  EXPECT_LT(m.heading_rate_deg_s.p95, 1e-3);
  EXPECT_EQ(m.heading_rate_deg_s.count, 100u);
}

// An agent that keeps reversing along its desired direction oscillates;
// one that only trembles (|v| under 0.05 m/s along it) does not.
TEST(BehaviourAccumulator, ZigzagFlipsItsSpeedSign) {
  crowd::AgentState agents = crowd_of({{0, 0}, {0, 3}});
  BehaviourAccumulator acc = accumulator_for(agents);
  agents.pref_vx[0] = agents.pref_vx[1] = 1.0;
  for (int k = 0; k < 20; ++k) {
    const double sign = k % 2 ? -1.0 : 1.0;
    agents.vx[0] = 0.5 * sign;
    agents.vx[1] = 0.03 * sign;
    acc.observe_motion(agents, all_walking(agents));
  }
  const BehaviourMetrics m = acc.result();
  EXPECT_EQ(m.speed_sign_flips, 19u);
  EXPECT_NEAR(m.walked_m, 20 * (0.5 + 0.03) * kDt, 1e-9);
  EXPECT_NEAR(m.speed_sign_flips_per_m(), 19 / m.walked_m, 1e-12);
  EXPECT_NEAR(m.acceleration_mps2.p95, 10.0, 10.0 * 0.037);  // |Δv| = 1 m/s per 0.1 s
  EXPECT_EQ(m.path_length_ratio.count, 0u);  // nobody arrived
}

TEST(BehaviourAccumulator, DensityPeaksWhereAgentsGather) {
  // Seven agents within 1 m of the origin: 7 / π per m².
  crowd::AgentState agents = crowd_of({{0, 0}, {0.5, 0}, {-0.5, 0}, {0, 0.5}, {0, -0.5}, {0.3, 0.3}, {-0.3, -0.3}});
  BehaviourAccumulator acc = accumulator_for(agents);
  acc.sample_density(agents);
  for (std::size_t i = 0; i < agents.size(); ++i) agents.px[i] += 3;  // apart: the peak stays
  acc.sample_density(agents);
  const BehaviourMetrics m = acc.result();
  EXPECT_EQ(m.density_cell_m, 0.5);
  EXPECT_GT(m.density_peak_per_m2, 6 / std::numbers::pi - 1e-9);
  EXPECT_LE(m.density_peak_per_m2, 7 / std::numbers::pi + 1e-9);
  EXPECT_EQ(m.density_area_above_4_m2, 0);  // 7 / π ≈ 2.2 /m²
}

TEST(BehaviourAccumulator, NoContactsWhenNotMeasured) {
  crowd::AgentState agents = crowd_of({{0, 0}, {0.1, 0}});
  BehaviourAccumulator acc = accumulator_for(agents, false);
  acc.observe_contacts(agents, nullptr, crowd::count_collisions(agents, nullptr));
  acc.sample_density(agents);
  const BehaviourMetrics m = acc.result();
  EXPECT_FALSE(m.contacts_measured);
  EXPECT_EQ(m.collision_episodes, 0u);
  EXPECT_EQ(m.density_peak_per_m2, 0);
}

// The evacuation scene with 30 agents, run to the end.
BehaviourMetrics evacuate_30(int threads) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  SceneSpec scene = read_scene(std::filesystem::path(THRONG_SOURCE_DIR) / "scenes/evacuation.toml");
  SceneOverrides overrides;
  overrides.agents = 30;
  apply_overrides(scene, overrides);
  WorldOptions options;
  options.cache_dir = std::filesystem::temp_directory_path() / ("throng_behaviour_test_" + std::to_string(::getpid()));
  const auto world = prepare_world(scene, options);
  const std::unique_ptr<Simulation> simulation = make_simulation(scene, *world);
  Simulation& sim = *simulation;
  while (!sim.finished()) sim.step();
  EXPECT_EQ(sim.counts().exited, 30u);
  const BehaviourMetrics m = sim.behaviour_metrics();
  std::filesystem::remove_all(options.cache_dir);
  return m;
}

TEST(BehaviourMetricsRun, EvacuationOfThirtyIsCleanAndDirect) {
  const BehaviourMetrics m = evacuate_30(2);
  EXPECT_TRUE(m.contacts_measured);
  EXPECT_EQ(m.collision_episodes, 0u);
  EXPECT_EQ(m.wall_contact_episodes, 0u);
  EXPECT_EQ(m.path_length_ratio.count, 30u);
  EXPECT_GE(m.path_length_ratio.p50, 1.0);
  EXPECT_LE(m.path_length_ratio.p50, 1.5);
  EXPECT_GE(m.path_length_ratio.p95, m.path_length_ratio.p50);
  EXPECT_GE(m.travel_time_ratio.p50, 1.0);
  ASSERT_TRUE(m.speed_ratio.has_value());
  EXPECT_GT(*m.speed_ratio, 0);
  EXPECT_LE(*m.speed_ratio, 1.2);
  EXPECT_GT(m.walked_m, 30 * 5.0);
  ASSERT_TRUE(m.min_agent_clearance_m.has_value());
  EXPECT_GE(*m.min_agent_clearance_m, -1e-4);
  ASSERT_TRUE(m.min_wall_clearance_m.has_value());
  EXPECT_GE(*m.min_wall_clearance_m, -1e-4);
  EXPECT_GT(m.acceleration_mps2.count, 0u);
  EXPECT_GT(m.heading_rate_deg_s.count, 0u);
  EXPECT_GT(m.density_peak_per_m2, 0);
}

TEST(BehaviourMetricsRun, SameFiguresWithOneAndTwoThreads) {
  const BehaviourMetrics a = evacuate_30(1), b = evacuate_30(2);
  EXPECT_EQ(a.collision_episodes, b.collision_episodes);
  EXPECT_EQ(a.wall_contact_episodes, b.wall_contact_episodes);
  EXPECT_EQ(a.max_overlap_m, b.max_overlap_m);
  EXPECT_EQ(a.max_wall_overlap_m, b.max_wall_overlap_m);
  EXPECT_EQ(a.min_agent_clearance_m, b.min_agent_clearance_m);
  EXPECT_EQ(a.min_wall_clearance_m, b.min_wall_clearance_m);
  for (const auto& [x, y] : {std::pair{a.path_length_ratio, b.path_length_ratio}, {a.travel_time_ratio, b.travel_time_ratio},
                             {a.acceleration_mps2, b.acceleration_mps2}, {a.heading_rate_deg_s, b.heading_rate_deg_s}}) {
    EXPECT_EQ(x.p50, y.p50);
    EXPECT_EQ(x.p95, y.p95);
    EXPECT_EQ(x.mean, y.mean);
    EXPECT_EQ(x.count, y.count);
  }
  EXPECT_EQ(a.speed_ratio, b.speed_ratio);
  EXPECT_EQ(a.speed_sign_flips, b.speed_sign_flips);
  EXPECT_EQ(a.walked_m, b.walked_m);
  EXPECT_EQ(a.density_peak_per_m2, b.density_peak_per_m2);
  EXPECT_EQ(a.density_area_above_4_m2, b.density_area_above_4_m2);
}

}  // namespace
}  // namespace throng::runtime
