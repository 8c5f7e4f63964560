#include "throng/scenario/open_scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

namespace throng::scenario {
namespace {

// ---- Scenarios ----------------------------------------------------------

void expect_benchmark_agents(const OpenScenario& s) {
  ASSERT_EQ(s.goals.size(), s.agents.size());
  EXPECT_DOUBLE_EQ(s.dt, 0.1);
  EXPECT_GT(s.free_flow_time_s, 0);
  EXPECT_GE(s.step_cap, static_cast<std::size_t>(3 * s.free_flow_time_s / s.dt));
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.agents[i].radius, 0.5);
    EXPECT_DOUBLE_EQ(s.agents[i].max_speed, s.agents[i].preferred_speed);
    EXPECT_FALSE(s.goals[i].empty());
  }
}

double nearest_spacing(const OpenScenario& s, std::size_t i) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < s.agents.size(); ++j)
    if (j != i) best = std::min(best, (s.agents[j].position - s.agents[i].position).norm());
  return best;
}

TEST(OpenScenarios, CircleAgentsOnTheCircleWithAntipodalGoals) {
  const OpenScenario s = make_open_scenario("circle-1k");
  EXPECT_EQ(s.name, "circle-1k");
  ASSERT_EQ(s.agents.size(), 1000u);
  expect_benchmark_agents(s);
  Vec2 centroid = Vec2::Zero();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const Vec2& p = s.agents[i].position;
    EXPECT_NEAR(p.norm(), 200.0, 1e-9);
    ASSERT_EQ(s.goals[i].size(), 1u);
    EXPECT_NEAR((s.goals[i][0] + p).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.agents[i].preferred_speed, 2.0);
    centroid += p;
  }
  EXPECT_NEAR(centroid.norm(), 0.0, 1e-8);
  const double chord = 2 * 200.0 * std::sin(std::numbers::pi / 1000);
  EXPECT_NEAR(nearest_spacing(s, 0), chord, 1e-9);
  EXPECT_NEAR(nearest_spacing(s, 517), chord, 1e-9);
  EXPECT_NEAR(s.free_flow_time_s, 200.0, 1e-9);  // 400 m at 2 m/s
}

TEST(OpenScenarios, FourStreamsBlocks) {
  const OpenScenario s = make_open_scenario("four-streams");
  ASSERT_EQ(s.agents.size(), 2000u);
  expect_benchmark_agents(s);
  std::map<std::uint32_t, std::vector<Vec2>> blocks;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    blocks[s.agents[i].group].push_back(s.agents[i].position);
    EXPECT_DOUBLE_EQ(s.agents[i].preferred_speed, 1.5);
    ASSERT_EQ(s.goals[i].size(), 1u);
    EXPECT_EQ(s.goals[i][0], -s.agents[i].position);
  }
  ASSERT_EQ(blocks.size(), 4u);
  std::set<std::pair<int, int>> quadrants;
  for (const auto& [group, points] : blocks) {
    ASSERT_EQ(points.size(), 500u);
    Vec2 centre = Vec2::Zero();
    std::set<double> xs, ys;
    for (const Vec2& p : points) {
      centre += p;
      xs.insert(p.x());
      ys.insert(p.y());
    }
    centre /= 500.0;
    EXPECT_NEAR(std::abs(centre.x()), 60.0, 1e-9);
    EXPECT_NEAR(std::abs(centre.y()), 60.0, 1e-9);
    quadrants.insert({centre.x() > 0, centre.y() > 0});
    EXPECT_EQ(xs.size(), 25u);
    EXPECT_EQ(ys.size(), 20u);
    EXPECT_NEAR(*xs.rbegin() - *xs.begin(), 24 * 1.5, 1e-9);
    EXPECT_NEAR(*ys.rbegin() - *ys.begin(), 19 * 1.5, 1e-9);
  }
  EXPECT_EQ(quadrants.size(), 4u);
  EXPECT_NEAR(nearest_spacing(s, 0), 1.5, 1e-9);
}

TEST(OpenScenarios, DenseGridSpacing) {
  const OpenScenario s = make_open_scenario("dense-10k");
  ASSERT_EQ(s.agents.size(), 10000u);
  expect_benchmark_agents(s);
  Aabb2 box;
  Vec2 centroid = Vec2::Zero();
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    box.add(s.agents[i].position);
    centroid += s.agents[i].position;
    EXPECT_EQ(s.goals[i][0], -s.agents[i].position);
  }
  EXPECT_NEAR(centroid.norm() / 1e4, 0.0, 1e-9);
  EXPECT_NEAR(box.max.x(), 59.4, 1e-9);
  EXPECT_NEAR(box.min.y(), -59.4, 1e-9);
  for (std::size_t i : {0u, 1u, 101u, 5050u, 9999u}) EXPECT_NEAR(nearest_spacing(s, i), 1.2, 1e-9);

  const OpenScenario big = make_open_scenario("dense-100k");
  ASSERT_EQ(big.agents.size(), 100000u);
  Aabb2 big_box;
  for (const crowd::AgentParams& a : big.agents) big_box.add(a.position);
  EXPECT_NEAR(big_box.max.x(), 399 * 0.6, 1e-9);  // 400 columns along x
  EXPECT_NEAR(big_box.max.y(), 249 * 0.6, 1e-9);  // 250 rows along y
  EXPECT_NEAR(big_box.min.x(), -399 * 0.6, 1e-9);
}

TEST(OpenScenarios, BackAndForthColumnsInterleaveAndWalkTwice) {
  for (std::size_t n : {10u, 37u, 80u, 100u}) {
    const OpenScenario s = make_open_scenario("back-and-forth-" + std::to_string(n));
    ASSERT_EQ(s.agents.size(), n);
    expect_benchmark_agents(s);
    std::vector<double> left_y, right_y;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p = s.agents[i].position;
      ASSERT_EQ(s.goals[i].size(), 4u);
      EXPECT_EQ(s.goals[i][0], Vec2(-p.x(), p.y()));
      EXPECT_EQ(s.goals[i][1], p);
      EXPECT_EQ(s.goals[i][2], Vec2(-p.x(), p.y()));
      EXPECT_EQ(s.goals[i][3], p);  // the last is the final goal: back home
      EXPECT_DOUBLE_EQ(std::abs(p.x()), 20.0);
      (p.x() < 0 ? left_y : right_y).push_back(p.y());
    }
    EXPECT_EQ(left_y.size(), n - n / 2);
    EXPECT_EQ(right_y.size(), n / 2);
    std::sort(left_y.begin(), left_y.end());
    for (std::size_t k = 1; k < left_y.size(); ++k) EXPECT_NEAR(left_y[k] - left_y[k - 1], 1.2, 1e-9);
    // Every right-hand agent faces the middle of a gap of the left column.
    for (double y : right_y) {
      const auto above = std::upper_bound(left_y.begin(), left_y.end(), y);
      ASSERT_NE(above, left_y.begin());
      if (above != left_y.end()) {
        EXPECT_NEAR(*above - y, 0.6, 1e-9);
      }
      EXPECT_NEAR(y - *std::prev(above), 0.6, 1e-9);
    }
    EXPECT_NEAR(s.free_flow_time_s, 4 * 40.0 / 1.5, 1e-9);
  }
}

TEST(OpenScenarios, EveryListedNameBuilds) {
  ASSERT_EQ(open_scenario_names().size(), 5u);
  for (std::string_view name : open_scenario_names()) {
    const OpenScenario s = make_open_scenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.agents.empty());
    EXPECT_TRUE(s.walls.empty());
  }
}

TEST(OpenScenarios, UnknownNameListsTheKnownOnes) {
  for (const char* bad : {"circle", "back-and-forth-9", "back-and-forth-101", "back-and-forth-", "back-and-forth-2x",
                          "dense-1k", ""}) {
    try {
      make_open_scenario(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      for (std::string_view name : open_scenario_names()) EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
  EXPECT_THROW(make_back_and_forth(8), std::invalid_argument);
}

}  // namespace
}  // namespace throng::scenario
