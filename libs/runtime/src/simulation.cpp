#include "throng/runtime/simulation.hpp"

#include "systems.hpp"

#include "throng/core/timer.hpp"

#include <algorithm>

namespace throng::runtime {

using namespace detail;

namespace {

std::unique_ptr<BehaviourAccumulator> make_behaviour(const RuntimeSpec& spec, const World& world, bool contacts) {
  BehaviourAccumulator::Options options;
  options.dt = spec.parameters.dt;
  options.contacts = contacts;
  options.density_box = world.bounds;
  for (const AgentToRelease& a : spec.agents) {
    options.density_box.add(a.params.position);
    for (const Target& t : a.targets) options.density_box.add(t.point);
  }
  return std::make_unique<BehaviourAccumulator>(options);
}

}  // namespace

// The systems in step order, and the state they share. The exit choice is
// built before the release system takes the agents to release.
struct Simulation::Pipeline {
  RuntimeSpec spec;
  std::shared_ptr<GoalFields> fields;
  SimulationOptions options;
  CrowdState crowd;
  ExitChoiceSystem exit_choice;
  ReleaseSystem release;
  PathPlanningSystem planning;
  NeighbourSystem neighbours;
  LocalModelSystem local_model;
  PreferredVelocitySystem preferred_velocity;
  IntegrationSystem integration;
  GoalSystem goals;
  StuckSystem stuck;
  ExitSystem exits;
  MetricsSystem metrics;
  std::vector<StepObserver*> observers;

  Pipeline(RuntimeSpec s, const World& world, SimulationOptions o, std::shared_ptr<GoalFields> f)
      : spec(std::move(s)),
        fields(f ? std::move(f) : std::make_shared<GoalFields>(world)),
        options(o),
        crowd(spec, world, *fields),
        exit_choice(crowd),
        release(take_agents(world)),
        planning(world),
        neighbours(spec.parameters),
        local_model(spec.parameters),
        preferred_velocity(local_model.params().clearpath_wall_margin),
        metrics(o.count_collisions) {
    local_model.set_simd(o.simd);
  }

  // The ledger is sized from the agents before they move into the release system.
  std::vector<AgentToRelease> take_agents(const World& world) {
    Ledger& ledger = crowd.ledger;
    ledger.counts.to_spawn = spec.agents.size();
    ledger.behaviour = make_behaviour(spec, world, options.count_collisions);
    ledger.finished_at_goal.assign(world.goals.size(), 0);
    return std::move(spec.agents);
  }

  StepReport step();
};

StepReport Simulation::Pipeline::step() {
  StepReport report;
  StepTimes& t = report.times;
  {
    ScopedTimer timer(t.spawning_s);
    if (crowd.steps > 0) release.run(crowd);
  }
  {
    ScopedTimer timer(t.planning_s);
    exit_choice.run(crowd);
    report.paths_planned = planning.run(crowd);
    preferred_velocity.run(crowd);
  }
  {
    ScopedTimer timer(t.neighbours_s);
    neighbours.run(crowd);
  }
  {
    ScopedTimer timer(t.avoidance_s);
    report.avoidance = local_model.run(crowd, neighbours.wall_candidates());
  }
  {
    ScopedTimer timer(t.integration_s);
    integration.run(crowd);
    goals.run(crowd);
    stuck.run(crowd);
  }
  {
    ScopedTimer timer(t.metrics_s);
    metrics.observe_motion(crowd);
  }
  {
    ScopedTimer timer(t.integration_s);
    ++crowd.steps;
    report.exited_now = crowd.step.finished.size();
    exits.run(crowd, neighbours);
  }
  {
    ScopedTimer timer(t.metrics_s);
    report.collisions = metrics.run(crowd);
  }
  report.step = crowd.steps;
  report.time_s = crowd.time();
  report.in_crowd = crowd.agents.size();
  return report;
}

Simulation::Simulation(RuntimeSpec spec, const World& world, SimulationOptions options,
                       std::shared_ptr<GoalFields> fields)
    : pipeline_(std::make_unique<Pipeline>(std::move(spec), world, options, std::move(fields))) {
  CrowdState& crowd = pipeline_->crowd;
  pipeline_->release.run(crowd);
  MetricsSystem::sample_density(crowd);
  MetricsSystem::recount(crowd);
}

Simulation::~Simulation() = default;

void Simulation::add_observer(StepObserver& observer) { pipeline_->observers.push_back(&observer); }

StepReport Simulation::step() {
  const StepReport report = pipeline_->step();
  for (StepObserver* observer : pipeline_->observers) observer->on_step(*this, report);
  return report;
}

bool Simulation::finished() const {
  const CrowdState& crowd = pipeline_->crowd;
  const Parameters& p = crowd.parameters();
  if (p.max_steps > 0 && crowd.steps >= p.max_steps) return true;
  if (p.duration_s && crowd.time() >= *p.duration_s - 1e-9) return true;
  if (p.stop == StopCondition::all_exited) return pipeline_->release.all_released() && crowd.ledger.counts.remaining == 0;
  return false;
}

std::uint64_t Simulation::steps() const { return pipeline_->crowd.steps; }
double Simulation::time_s() const { return pipeline_->crowd.time(); }
const RunCounts& Simulation::counts() const { return pipeline_->crowd.ledger.counts; }
const RunMetrics& Simulation::metrics() const { return pipeline_->crowd.ledger.metrics; }

BehaviourMetrics Simulation::behaviour_metrics() const {
  const Ledger& ledger = pipeline_->crowd.ledger;
  BehaviourMetrics m = ledger.behaviour->result();
  if (m.contacts_measured) {  // agent–agent depth and clearance: RunMetrics keeps them already
    m.max_overlap_m = ledger.metrics.max_penetration_m;
    if (ledger.metrics.min_clearance_m < 1e299) m.min_agent_clearance_m = ledger.metrics.min_clearance_m;
  }
  return m;
}

double Simulation::evacuation_time_s() const {
  const Ledger& ledger = pipeline_->crowd.ledger;
  if (ledger.counts.to_spawn == 0 || ledger.counts.exited < ledger.counts.to_spawn) return -1;
  return ledger.last_exit_s;
}

const std::vector<std::size_t>& Simulation::finished_at_goal() const { return pipeline_->crowd.ledger.finished_at_goal; }
std::size_t Simulation::finished_at_points() const { return pipeline_->crowd.ledger.finished_at_points; }
const crowd::AgentState& Simulation::agents() const { return pipeline_->crowd.agents; }
const Parameters& Simulation::parameters() const { return pipeline_->crowd.parameters(); }
const World& Simulation::world() const { return pipeline_->crowd.world; }

TrajectoryFrame Simulation::frame() const {
  const CrowdState& crowd = pipeline_->crowd;
  const crowd::AgentState& agents = crowd.agents;
  TrajectoryFrame f;
  f.step = crowd.steps;
  f.frame = crowd.steps / std::max<std::size_t>(1, crowd.spec.density_every);
  f.time_s = crowd.time();
  f.agents.resize(agents.size());
  const auto z = static_cast<float>(crowd.world.floor_z);
  for (std::size_t i = 0; i < agents.size(); ++i)
    f.agents[i] = {agents.id[i].value,                static_cast<float>(agents.px[i]), static_cast<float>(agents.py[i]), z,
                   static_cast<float>(agents.vx[i]), static_cast<float>(agents.vy[i])};
  std::sort(f.agents.begin(), f.agents.end(),
            [](const TrajectorySample& a, const TrajectorySample& b) { return a.id < b.id; });
  return f;
}

std::vector<TrajectoryAgent> Simulation::agent_table() const {
  const CrowdState& crowd = pipeline_->crowd;
  std::vector<TrajectoryAgent> table = crowd.ledger.table;
  for (std::size_t i = 0; i < crowd.agents.size(); ++i) {
    TrajectoryAgent& row = table[crowd.agents.id[i].value];
    if (row.fate == AgentFate::exited) continue;
    row.fate = crowd.walkers[i].stuck ? AgentFate::stuck : AgentFate::remaining;
    row.end_step = crowd.steps;
  }
  return table;
}

std::vector<std::pair<std::uint32_t, Vec2>> Simulation::stuck_agents() const {
  const CrowdState& crowd = pipeline_->crowd;
  std::vector<std::pair<std::uint32_t, Vec2>> out;
  for (std::size_t i = 0; i < crowd.agents.size(); ++i)
    if (crowd.walkers[i].walking() && crowd.walkers[i].stuck)
      out.emplace_back(crowd.agents.id[i].value, Vec2(crowd.agents.px[i], crowd.agents.py[i]));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

}  // namespace throng::runtime
