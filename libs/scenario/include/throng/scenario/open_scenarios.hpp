#pragma once
// The open-space benchmark scenarios of the ClearPath paper (Guy et al.
// 2009, §6), laid out as RVO2's benchmarks lay them out: every
// agent has radius 0.5 m, the step is 0.1 s, and agents walk to their
// waypoints in order.

#include "throng/core/geometry.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/runtime/runtime_spec.hpp"
#include "throng/runtime/world.hpp"

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace throng::scenario {

struct OpenScenario {
  std::string name;
  std::vector<crowd::AgentParams> agents;
  // Per agent: waypoints visited in order; the last one is the final goal.
  std::vector<std::vector<Vec2>> goals;
  std::vector<Segment2> walls;
  double dt = 0.1;               // [s]
  std::size_t step_cap = 0;      // runs stop here even if some agents never arrive
  double free_flow_time_s = 0;   // longest path at preferred speed, nobody in the way [s]
};

inline constexpr double kOpenAgentRadius = 0.5;  // [m]
inline constexpr double kOpenDt = 0.1;           // [s]

// An agent of the benchmarks: radius 0.5 m, preferred speed = max speed =
// `speed`, and an acceleration that reaches any velocity of the max-speed
// disc within one step (RVO2 has no acceleration limit).
crowd::AgentParams open_agent(const Vec2& position, double speed, std::uint32_t group = 0);

// `agents` evenly on a circle of radius `circle_radius` [m], each heading for
// the antipodal point. Circle-1K: (1000, 200 m, 2.0 m/s).
OpenScenario make_circle(std::size_t agents, double circle_radius, double speed);
// Four blocks of columns × rows agents (`spacing` apart) centred at
// (±offset, ±offset), each agent heading for −p: four streams along the
// diagonals crossing in the middle. 4-Streams-2K: (25, 20, 1.5 m, 60 m, 1.5 m/s).
OpenScenario make_four_streams(std::size_t columns, std::size_t rows, double spacing, double offset, double speed);
// `agents` (10..100) in two columns 1.2 m apart in y at x = ∓20 m, the right
// column shifted by half a spacing so the opposing streams interleave; each
// walks to the other side and back, twice (waypoints), at 1.5 m/s.
OpenScenario make_back_and_forth(std::size_t agents);
// A centred grid, columns along x and rows along y, 1.2 m apart, 1.5 m/s,
// goal −p. Dense-10K: 100 × 100; Dense-100K: 400 × 250.
OpenScenario make_dense_grid(std::size_t columns, std::size_t rows);

// "circle-1k", "four-streams", "back-and-forth-80", "dense-10k", "dense-100k".
// make_open_scenario also accepts "back-and-forth-N" for N in 10..100.
std::span<const std::string_view> open_scenario_names();
// Throws std::invalid_argument, listing the names, when `name` is unknown.
OpenScenario make_open_scenario(std::string_view name);

// The scenario as the runtime takes it: every agent released at time 0 with
// its waypoints as point targets, standing at its last one, `parameters`
// with the scenario's dt; and its world, the walls alone.
runtime::RuntimeSpec open_runtime_spec(const OpenScenario& scenario, runtime::Parameters parameters);
runtime::World open_world(const OpenScenario& scenario);

}  // namespace throng::scenario
