#include "throng/crowd/open_world.hpp"

#include "throng/core/timer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace throng::crowd {
namespace {

constexpr double kPerturbation = 1e-4;  // [m/s] RVO2's symmetry breaking

template <class Body>
void for_each_agent(std::size_t n, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
  });
}

}  // namespace

OpenWorld::OpenWorld(OpenScenario scenario, OpenWorldOptions options)
    : scenario_(std::move(scenario)), options_(options), walls_(scenario_.walls) {
  if (scenario_.goals.size() != scenario_.agents.size())
    throw std::invalid_argument("open world: one goal list per agent needed");
  if (std::any_of(scenario_.goals.begin(), scenario_.goals.end(), [](const auto& g) { return g.empty(); }))
    throw std::invalid_argument("open world: every agent needs at least one goal");
  if (!(scenario_.dt > 0) || !std::isfinite(scenario_.dt)) throw std::invalid_argument("open world: dt must be > 0");
  options_.avoidance.dt = scenario_.dt;
  const std::size_t n = scenario_.agents.size();
  perturbation_.reserve(n);
  for (const AgentParams& params : scenario_.agents) {
    const AgentId id = agents_.add(params);
    perturbation_.emplace_back(options_.seed, id.value);
  }
  waypoint_.assign(n, 0);
  advance_waypoints();  // an agent may start on its goal
}

StepReport OpenWorld::step() {
  StepReport report;
  set_preferred_velocities();
  {
    ScopedTimer timer(report.neighbours_s);
    find_neighbours();
  }
  {
    ScopedTimer timer(report.avoidance_s);
    solve_velocities(options_.model, agents_, neighbours_, walls_.empty() ? nullptr : &walls_, options_.avoidance,
                     new_velocity_, &report.avoidance);
  }
  {
    ScopedTimer timer(report.integration_s);
    integrate();
  }
  ++steps_;
  advance_waypoints();
  if (options_.count_collisions) report.collisions = count_collisions(agents_, walls_.empty() ? nullptr : &walls_);
  report.step = steps_;
  report.arrived = arrived_;
  return report;
}

// (goal − p)·min(1, v_pref/|goal − p|) plus ≤ 1e-4 m/s in a random direction;
// agents that arrived want to stand still.
void OpenWorld::set_preferred_velocities() {
  for_each_agent(agents_.size(), [&](std::size_t i) {
    const std::vector<Vec2>& goals = scenario_.goals[i];
    if (waypoint_[i] >= goals.size()) {
      // Arrived: settle on the goal point itself rather than wherever the
      // arrival disc was entered, so the neighbouring goals stay free.
      const Vec2 to_goal = goals.back() - Vec2(agents_.px[i], agents_.py[i]);
      const double distance = to_goal.norm();
      const double speed = std::min(agents_.preferred_speed[i], distance / scenario_.dt);  // no overshoot
      const Vec2 settle = distance > 0 ? Vec2(to_goal * (speed / distance)) : Vec2(0, 0);
      agents_.pref_vx[i] = settle.x();
      agents_.pref_vy[i] = settle.y();
      return;
    }
    const Vec2 to_goal = goals[waypoint_[i]] - Vec2(agents_.px[i], agents_.py[i]);
    const double distance = to_goal.norm();
    Vec2 pref = distance > 0 ? Vec2(to_goal * std::min(1.0, agents_.preferred_speed[i] / distance)) : Vec2(0, 0);
    Rng& rng = perturbation_[i];
    const double angle = rng.uniform(0, 2 * std::numbers::pi);
    const double size = rng.uniform(0, kPerturbation);
    pref += size * Vec2(std::cos(angle), std::sin(angle));
    agents_.pref_vx[i] = pref.x();
    agents_.pref_vy[i] = pref.y();
  });
}

void OpenWorld::find_neighbours() {
  if (options_.graph == NeighbourGraph::kdtree) {
    nearest_neighbours(agents_, options_.query, neighbours_);
  } else {
    delaunay_.update(agents_.px, agents_.py);
    delaunay_.neighbours(options_.graph == NeighbourGraph::delaunay ? 1 : 2, options_.query, neighbours_);
  }
  if (!walls_.empty()) filter_neighbours(agents_, walls_, options_.query, neighbours_);
}

void OpenWorld::integrate() {
  const double dt = scenario_.dt;
  for_each_agent(agents_.size(), [&](std::size_t i) {
    const Vec2& v = new_velocity_[i];
    agents_.px[i] += v.x() * dt;
    agents_.py[i] += v.y() * dt;
    agents_.vx[i] = v.x();
    agents_.vy[i] = v.y();
  });
}

// Reached: |p − waypoint| ≤ radius, then on to the next.
void OpenWorld::advance_waypoints() {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const std::vector<Vec2>& goals = scenario_.goals[i];
    if (waypoint_[i] >= goals.size()) continue;
    const Vec2 p(agents_.px[i], agents_.py[i]);
    while (waypoint_[i] < goals.size() && (goals[waypoint_[i]] - p).norm() <= agents_.radius[i]) ++waypoint_[i];
    if (waypoint_[i] == goals.size()) ++arrived_;
  }
}

}  // namespace throng::crowd
