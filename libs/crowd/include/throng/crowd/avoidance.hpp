#pragma once
// The local models behind one interface: given an agent, its neighbours
// (nearest first) and the walls near it, choose the new velocity. Every
// model reads only the current state, so agents are solved independently
// and in any order (the result never depends on the thread count).

#include "throng/core/geometry.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace throng::crowd {

class AgentState;
class WallIndex;

enum class LocalModel { clearpath1, clearpath2, orca, reactive };
std::string_view to_string(LocalModel model);
// Parses "clearpath1", "clearpath2", "orca", "reactive"; throws std::invalid_argument.
LocalModel parse_local_model(std::string_view name);

// The agent being solved. SI units.
struct SelfAgent {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Vec2 preferred_velocity = Vec2::Zero();
  double radius = 0.5;
  double max_speed = 2.0;
  double max_acceleration = 20.0;
};

// A neighbouring agent as the solver sees it.
struct Disc {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius = 0.5;
};

struct LocalProblem {
  SelfAgent self;
  std::span<const Disc> neighbours;  // nearest first
  std::span<const Segment2> walls;   // static, non-reciprocal obstacles
};

struct AvoidanceParams {
  double dt = 0.1;                  // simulation step [s]
  double time_horizon = 2.0;        // ΔT against agents [s]
  double wall_time_horizon = 1.0;   // ΔT against walls [s]
  int max_halvings = 6;             // ClearPath-1: ΔT /= 2 at most this often
  double wall_distance = 3.0;       // [m] walls farther than this are ignored
  // ClearPath: a gap [m] kept between bodies. Agents that end up exactly
  // touching on every side can only stand still (every move approaches
  // someone); a few centimetres keep the room that lets a jam swirl apart.
  double clearpath_margin = 0.05;
  // ClearPath: the gap [m] kept from walls. Smaller than between agents:
  // walls do not swirl, and a seat row or a door the navmesh admits for a
  // radius must stay passable (a 0.45 m row for 0.2 m agents).
  double clearpath_wall_margin = 0.01;
  // ClearPath-1 only: the clearance pass (clearance.hpp) removes the
  // conflicts that the agents' independent choices leave.
  bool enforce_clearance = true;
  // ClearPath: solve four agents at a time with the AVX2 kernel
  // (P-ClearPath) when the CPU has it; the same velocities, bit for bit.
  // False forces the scalar path (for comparisons).
  bool simd = true;
  // Per agent (slot), the walls worth looking at, as indices into the
  // WallIndex passed alongside (e.g. the walls of the agent's navmesh cell
  // and of the cells next to it); of those, the ones within wall_distance
  // are used. Null: every wall of the index within wall_distance. Lists
  // matter where walls are dense (seat rows): walls behind other walls cost
  // solver time and change nothing.
  const WallCandidates* wall_candidates = nullptr;
};

struct LocalResult {
  Vec2 velocity = Vec2::Zero();
  bool feasible = true;    // the model found a velocity meeting all its constraints
  int halvings = 0;        // ClearPath-1: times ΔT was halved
  int dropped = 0;         // neighbours dropped to meet the kinodynamic limits
};

struct AvoidanceStats {
  std::size_t solved = 0;       // agents whose preferred velocity was not kept
  std::size_t infeasible = 0;   // agents whose model found no feasible velocity
  std::size_t halvings = 0;
  std::size_t dropped = 0;
  std::size_t slowed = 0;       // clearance pass: agents slowed down
  std::size_t stopped = 0;      // clearance pass: agents stopped
};

// One agent, one model (the scalar reference path).
LocalResult solve_local(LocalModel model, const LocalProblem& problem, const AvoidanceParams& params);

// Every agent: new_velocity[i] for slot i. Parallel over agents (TBB);
// agents whose state is not finite keep velocity zero and are ignored by
// the others.
void solve_velocities(LocalModel model, const AgentState& agents, const NeighbourLists& neighbours,
                      const WallIndex* walls, const AvoidanceParams& params, std::vector<Vec2>& new_velocity,
                      AvoidanceStats* stats = nullptr);

}  // namespace throng::crowd
