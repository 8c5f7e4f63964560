// Kinetic Delaunay repair vs. a full CGAL rebuild, per simulation step.
//
// Dense-100K: 400 x 250 agents on a 1.2 m grid with up to 0.1 m of jitter,
// each walking 0.15 m per step toward its mirror image through the crowd's
// centre (and back once there), so the crowd contracts and the middle
// crosses itself. Dense-10K is the same on 100 x 100. Every benchmark starts
// after kWarmUpSteps steps and runs a fixed number of steps, so repetitions
// see the same motion (the rebuild the first 10 of the kinetic update's 40).
//
// Run: delaunay_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "throng/core/rng.hpp"
#include "throng/crowd/kinetic_delaunay.hpp"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace {

using throng::crowd::KineticDelaunay;

constexpr double kSpacing = 1.2;  // [m]
constexpr double kJitter = 0.1;   // [m]
constexpr double kStep = 0.15;    // [m] per simulation step
constexpr int kWarmUpSteps = 20;

class MirrorWalk {
 public:
  MirrorWalk(std::size_t columns, std::size_t rows) {
    throng::Rng rng(42);
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < columns; ++c) {
        x_.push_back(static_cast<double>(c) * kSpacing + rng.uniform(-kJitter, kJitter));
        y_.push_back(static_cast<double>(r) * kSpacing + rng.uniform(-kJitter, kJitter));
      }
    }
    const double cx = static_cast<double>(columns - 1) * kSpacing / 2,
                 cy = static_cast<double>(rows - 1) * kSpacing / 2;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      home_x_.push_back(x_[i]);
      home_y_.push_back(y_[i]);
      goal_x_.push_back(2 * cx - x_[i]);
      goal_y_.push_back(2 * cy - y_[i]);
    }
  }

  void step() {
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double dx = goal_x_[i] - x_[i], dy = goal_y_[i] - y_[i];
      const double length = std::hypot(dx, dy);
      if (length <= kStep) {
        x_[i] = goal_x_[i];
        y_[i] = goal_y_[i];
        std::swap(goal_x_[i], home_x_[i]);
        std::swap(goal_y_[i], home_y_[i]);
      } else {
        x_[i] += kStep * dx / length;
        y_[i] += kStep * dy / length;
      }
    }
  }

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_, y_, home_x_, home_y_, goal_x_, goal_y_;
};

struct Setup {
  MirrorWalk walk;
  KineticDelaunay graph;

  Setup(std::size_t columns, std::size_t rows) : walk(columns, rows) {
    graph.update(walk.x(), walk.y());
    for (int s = 0; s < kWarmUpSteps; ++s) {
      walk.step();
      graph.update(walk.x(), walk.y());
    }
  }
};

std::size_t columns_of(const benchmark::State& state) { return static_cast<std::size_t>(state.range(0)); }
std::size_t rows_of(const benchmark::State& state) { return static_cast<std::size_t>(state.range(1)); }
std::size_t threads_of(const benchmark::State& state) { return static_cast<std::size_t>(state.range(2)); }

void run_steps(benchmark::State& state, bool rebuild) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, threads_of(state));
  Setup setup(columns_of(state), rows_of(state));
  const throng::crowd::DelaunayStats before = setup.graph.stats();
  for (auto _ : state) {
    state.PauseTiming();
    setup.walk.step();
    if (rebuild) setup.graph.invalidate();
    state.ResumeTiming();
    setup.graph.update(setup.walk.x(), setup.walk.y());
  }
  const throng::crowd::DelaunayStats& after = setup.graph.stats();
  const auto per_step = [&](std::size_t count) {
    return benchmark::Counter(static_cast<double>(count), benchmark::Counter::kAvgIterations);
  };
  state.counters["flips"] = per_step(after.flips - before.flips);
  state.counters["deferred"] = per_step(after.deferred_moves - before.deferred_moves);
  state.counters["rebuilds"] = per_step(after.rebuilds - before.rebuilds);
  state.counters["agents"] = static_cast<double>(setup.walk.x().size());
}

void BM_KineticRepair(benchmark::State& state) { run_steps(state, false); }
void BM_CgalRebuild(benchmark::State& state) { run_steps(state, true); }

void BM_Neighbours(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, threads_of(state));
  Setup setup(columns_of(state), rows_of(state));
  const auto rings = static_cast<std::size_t>(state.range(3));
  throng::crowd::NeighbourLists lists;
  for (auto _ : state) {
    setup.graph.neighbours(rings, throng::crowd::NeighbourQuery{}, lists);
    benchmark::DoNotOptimize(lists.slots.data());
  }
  state.counters["per_agent"] = static_cast<double>(lists.slots.size()) / static_cast<double>(lists.agent_count());
}

struct Crowd {
  const char* name;
  std::int64_t columns, rows;
};
constexpr Crowd kCrowds[] = {{"Dense-100K", 400, 250}, {"Dense-10K", 100, 100}};

// Kinetic repair and CGAL rebuild registered next to each other, for every
// crowd and thread count; then the neighbour lists.
void register_benchmarks() {
  for (const Crowd& crowd : kCrowds) {
    for (const std::int64_t threads : {1, 2}) {
      const std::string name = crowd.name;
      benchmark::RegisterBenchmark((name + "/kinetic_update").c_str(), BM_KineticRepair)
          ->Args({crowd.columns, crowd.rows, threads})
          ->ArgNames({"cols", "rows", "threads"})
          ->Unit(benchmark::kMillisecond)
          ->Iterations(40);
      benchmark::RegisterBenchmark((name + "/cgal_rebuild").c_str(), BM_CgalRebuild)
          ->Args({crowd.columns, crowd.rows, threads})
          ->ArgNames({"cols", "rows", "threads"})
          ->Unit(benchmark::kMillisecond)
          ->Iterations(10);
    }
  }
  for (const Crowd& crowd : kCrowds) {
    for (const std::int64_t threads : {1, 2}) {
      for (const std::int64_t rings : {1, 2}) {
        benchmark::RegisterBenchmark((std::string(crowd.name) + "/neighbours").c_str(), BM_Neighbours)
            ->Args({crowd.columns, crowd.rows, threads, rings})
            ->ArgNames({"cols", "rows", "threads", "rings"})
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
