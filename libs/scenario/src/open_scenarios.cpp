#include "throng/scenario/open_scenarios.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace throng::scenario {
namespace {

constexpr double kGridSpacing = 1.2;     // [m] Dense and Back&Forth
constexpr double kWalkingSpeed = 1.5;    // [m/s]
constexpr double kBackAndForthX = 20.0;  // [m] the columns' |x|
constexpr std::size_t kMinBackAndForth = 10, kMaxBackAndForth = 100;
constexpr std::string_view kBackAndForthPrefix = "back-and-forth-";

// Free-flow time from the path lengths; the cap leaves room for congestion
// (4× rather than 3×, so RVO2's 99 % arrival on 4-Streams, step 6,185, fits).
void finish(OpenScenario& s) {
  double longest = 0;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    double length = 0;
    Vec2 from = s.agents[i].position;
    for (const Vec2& to : s.goals[i]) {
      length += (to - from).norm();
      from = to;
    }
    if (s.agents[i].preferred_speed > 0) longest = std::max(longest, length / s.agents[i].preferred_speed);
  }
  s.free_flow_time_s = longest;
  s.step_cap = 4 * static_cast<std::size_t>(std::ceil(longest / s.dt)) + 600;
}

void add_agent(OpenScenario& s, const Vec2& p, double speed, std::vector<Vec2> goals, std::uint32_t group = 0) {
  s.agents.push_back(open_agent(p, speed, group));
  s.goals.push_back(std::move(goals));
}

// Offset of index i in a centred row of n items `spacing` apart.
double centred(std::size_t i, std::size_t n, double spacing) {
  return (static_cast<double>(i) - static_cast<double>(n - 1) / 2) * spacing;
}

constexpr std::array<std::string_view, 5> kNames = {"circle-1k", "four-streams", "back-and-forth-80", "dense-10k",
                                                    "dense-100k"};

}  // namespace

crowd::AgentParams open_agent(const Vec2& position, double speed, std::uint32_t group) {
  crowd::AgentParams a;
  a.position = position;
  a.radius = kOpenAgentRadius;
  a.preferred_speed = speed;
  a.max_speed = speed;
  a.max_acceleration = std::max(2 * speed / kOpenDt, 1.0);  // a full reversal within one step
  a.group = group;
  return a;
}

OpenScenario make_circle(std::size_t agents, double circle_radius, double speed) {
  OpenScenario s;
  s.name = "circle-" + std::to_string(agents);
  for (std::size_t i = 0; i < agents; ++i) {
    const double angle = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(agents);
    const Vec2 p = circle_radius * Vec2(std::cos(angle), std::sin(angle));
    add_agent(s, p, speed, {-p});
  }
  finish(s);
  return s;
}

OpenScenario make_four_streams(std::size_t columns, std::size_t rows, double spacing, double offset, double speed) {
  OpenScenario s;
  s.name = "four-streams";
  const std::array<Vec2, 4> centres = {Vec2(offset, offset), Vec2(-offset, offset), Vec2(-offset, -offset),
                                       Vec2(offset, -offset)};
  for (std::uint32_t block = 0; block < centres.size(); ++block)
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < columns; ++c) {
        const Vec2 p = centres[block] + Vec2(centred(c, columns, spacing), centred(r, rows, spacing));
        add_agent(s, p, speed, {-p}, block);
      }
  finish(s);
  return s;
}

OpenScenario make_back_and_forth(std::size_t agents) {
  if (agents < kMinBackAndForth || agents > kMaxBackAndForth)
    throw std::invalid_argument("back-and-forth: agent count must be in 10..100, got " + std::to_string(agents));
  OpenScenario s;
  s.name = std::string(kBackAndForthPrefix) + std::to_string(agents);
  const std::size_t left = agents - agents / 2, right = agents / 2;
  for (std::size_t k = 0; k < left; ++k) {
    const double y = centred(k, left, kGridSpacing);
    const Vec2 home(-kBackAndForthX, y), away(kBackAndForthX, y);
    add_agent(s, home, kWalkingSpeed, {away, home, away, home}, 0);
  }
  // On the left column's rows shifted half a spacing up: each right-hand
  // agent aims at a gap of the left column.
  for (std::size_t k = 0; k < right; ++k) {
    const double y = centred(k, left, kGridSpacing) + kGridSpacing / 2;
    const Vec2 home(kBackAndForthX, y), away(-kBackAndForthX, y);
    add_agent(s, home, kWalkingSpeed, {away, home, away, home}, 1);
  }
  finish(s);
  return s;
}

OpenScenario make_dense_grid(std::size_t columns, std::size_t rows) {
  OpenScenario s;
  s.name = "dense-" + std::to_string(columns) + "x" + std::to_string(rows);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) {
      const Vec2 p(centred(c, columns, kGridSpacing), centred(r, rows, kGridSpacing));
      add_agent(s, p, kWalkingSpeed, {-p});
    }
  finish(s);
  return s;
}

std::span<const std::string_view> open_scenario_names() { return kNames; }

OpenScenario make_open_scenario(std::string_view name) {
  OpenScenario s;
  if (name == "circle-1k") {
    s = make_circle(1000, 200.0, 2.0);
  } else if (name == "four-streams") {
    s = make_four_streams(25, 20, 1.5, 60.0, kWalkingSpeed);
  } else if (name == "dense-10k") {
    s = make_dense_grid(100, 100);
  } else if (name == "dense-100k") {
    s = make_dense_grid(400, 250);
  } else if (name.starts_with(kBackAndForthPrefix)) {
    const std::string_view digits = name.substr(kBackAndForthPrefix.size());
    std::size_t n = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (error == std::errc() && end == digits.data() + digits.size() && !digits.empty() && n >= kMinBackAndForth &&
        n <= kMaxBackAndForth)
      s = make_back_and_forth(n);
  }
  if (s.agents.empty()) {
    std::string list;
    for (std::string_view known : kNames) list += std::string(list.empty() ? "" : ", ") + std::string(known);
    throw std::invalid_argument("unknown open scenario '" + std::string(name) + "'; known: " + list +
                                " (back-and-forth-N for N in 10..100)");
  }
  s.name = std::string(name);
  return s;
}

runtime::RuntimeSpec open_runtime_spec(const OpenScenario& scenario, runtime::Parameters parameters) {
  runtime::RuntimeSpec spec;
  parameters.dt = scenario.dt;
  parameters.on_exit = runtime::OnExit::stand;
  spec.parameters = parameters;
  spec.spawners.resize(1);
  for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
    runtime::AgentToRelease a;
    a.params = scenario.agents[i];
    for (const Vec2& goal : scenario.goals.at(i)) a.targets.push_back({goal, -1, planning::kNoCell});
    if (a.targets.empty()) throw std::invalid_argument("open scenario: every agent needs at least one goal");
    spec.agents.push_back(std::move(a));
  }
  return spec;
}

runtime::World open_world(const OpenScenario& scenario) {
  runtime::World world;
  world.walls = scenario.walls;
  for (const Segment2& w : world.walls) {
    world.bounds.add(w.a);
    world.bounds.add(w.b);
  }
  return world;
}

}  // namespace throng::scenario
