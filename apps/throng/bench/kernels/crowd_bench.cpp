// Local avoidance, one agent at a time: ClearPath-1 scalar, ClearPath-1 on
// the SIMD lanes (P-ClearPath: a batch of agents, time per agent) and ORCA,
// on the same crowded neighbourhoods of N = 4, 8, 16 neighbours in which
// the preferred velocity is forbidden, so the search always runs.
// The private headers of the crowd library (the kernel's entry points).
#include "clearpath_detail.hpp"
#include "pclearpath.hpp"
#include "throng/core/rng.hpp"
#include "throng/crowd/clearpath.hpp"
#include "throng/crowd/orca.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

using namespace throng;
using namespace throng::crowd;

constexpr std::size_t kProblems = 256;  // distinct neighbourhoods per N, cycled
constexpr std::size_t kBatch = 64;      // agents per SIMD batch

struct Neighbourhood {
  SelfAgent self;
  std::vector<Disc> others;  // nearest first
};

// An agent walking at 1.3 m/s into a crowd: neighbours 1.1–3 m away, one
// of them ahead, all ambling; kept only when the preferred velocity is forbidden.
std::vector<Neighbourhood> crowded(std::size_t neighbours) {
  Rng rng(2009, neighbours);
  std::vector<Neighbourhood> out;
  const AvoidanceParams params;
  while (out.size() < kProblems) {
    Neighbourhood n;
    n.self = {{0, 0}, {1.2, rng.uniform(-0.2, 0.2)}, {1.3, 0}, 0.5, 1.5, 15.0};
    for (std::size_t k = 0; k < neighbours; ++k) {
      const double a = k == 0 ? rng.uniform(-0.3, 0.3) : rng.uniform(0, 2 * std::numbers::pi);
      const double d = rng.uniform(1.1, 3.0);
      n.others.push_back({{d * std::cos(a), d * std::sin(a)}, {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)}, 0.5});
    }
    std::sort(n.others.begin(), n.others.end(),
              [](const Disc& a, const Disc& b) { return a.position.norm() < b.position.norm(); });
    clearpath::AgentSolver solver;
    solver.start({n.self, n.others, {}}, params, true);
    const Vec2 start = clearpath::clamp_to_limits(solver.query(), solver.limits());
    if (clearpath::closest_allowed(solver.pieces(), solver.limits(), solver.query()) != start) out.push_back(n);
  }
  return out;
}

std::vector<LocalProblem> problems_of(const std::vector<Neighbourhood>& pool) {
  std::vector<LocalProblem> problems;
  for (const Neighbourhood& n : pool) problems.push_back({n.self, n.others, {}});
  return problems;
}

// Reports the time per agent solve ("per_agent", in seconds).
void set_per_agent(benchmark::State& state, std::size_t agents) {
  state.SetItemsProcessed(static_cast<std::int64_t>(agents));
  state.counters["per_agent"] =
      benchmark::Counter(static_cast<double>(agents), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ClearPath1Scalar(benchmark::State& state) {
  const auto pool = crowded(static_cast<std::size_t>(state.range(0)));
  const auto problems = problems_of(pool);
  const AvoidanceParams params;
  std::size_t i = 0, agents = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(clearpath_velocity(problems[i], params, true));
    i = (i + 1) % problems.size();
    ++agents;
  }
  set_per_agent(state, agents);
}

void BM_ClearPath1Simd(benchmark::State& state) {
  if (!clearpath::simd_available()) {
    state.SkipWithError("no AVX2");
    return;
  }
  const auto pool = crowded(static_cast<std::size_t>(state.range(0)));
  const auto problems = problems_of(pool);
  const AvoidanceParams params;
  std::vector<LocalResult> results(kBatch);
  std::size_t first = 0, agents = 0;
  for (auto _ : state) {
    clearpath::clearpath_batch(std::span(problems).subspan(first, kBatch), params, true, results);
    benchmark::DoNotOptimize(results.data());
    first = (first + kBatch) % problems.size();
    agents += kBatch;
  }
  set_per_agent(state, agents);
}

void BM_Orca(benchmark::State& state) {
  const auto pool = crowded(static_cast<std::size_t>(state.range(0)));
  const auto problems = problems_of(pool);
  const AvoidanceParams params;
  std::size_t i = 0, agents = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(orca_velocity(problems[i], params));
    i = (i + 1) % problems.size();
    ++agents;
  }
  set_per_agent(state, agents);
}

// The search alone (closest_allowed on the first attempt's pieces), scalar and on the lanes.
struct SearchPool {
  std::vector<clearpath::AgentSolver> solvers;
  std::vector<clearpath::LaneProblem> problems;
  explicit SearchPool(std::size_t neighbours) : solvers(kProblems) {
    const auto pool = crowded(neighbours);
    for (std::size_t i = 0; i < kProblems; ++i) {
      solvers[i].start({pool[i].self, pool[i].others, {}}, {}, true);
      problems.push_back({solvers[i].pieces(), solvers[i].limits(), solvers[i].query()});
    }
  }
};

void BM_SearchScalar(benchmark::State& state) {
  const SearchPool pool(static_cast<std::size_t>(state.range(0)));
  std::size_t i = 0, agents = 0;
  for (auto _ : state) {
    const clearpath::LaneProblem& p = pool.problems[i];
    benchmark::DoNotOptimize(clearpath::closest_allowed(p.pieces, p.limits, p.target));
    i = (i + 1) % pool.problems.size();
    ++agents;
  }
  set_per_agent(state, agents);
}

void BM_SearchSimd(benchmark::State& state) {
  if (!clearpath::simd_available()) {
    state.SkipWithError("no AVX2");
    return;
  }
  const SearchPool pool(static_cast<std::size_t>(state.range(0)));
  std::vector<std::optional<Vec2>> answers(kBatch);
  std::size_t first = 0, agents = 0;
  for (auto _ : state) {
    clearpath::closest_allowed_batch(std::span(pool.problems).subspan(first, kBatch), answers);
    benchmark::DoNotOptimize(answers.data());
    first = (first + kBatch) % pool.problems.size();
    agents += kBatch;
  }
  set_per_agent(state, agents);
}

BENCHMARK(BM_ClearPath1Scalar)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_ClearPath1Simd)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_Orca)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_SearchScalar)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_SearchSimd)->Arg(4)->Arg(8)->Arg(16);

}  // namespace

BENCHMARK_MAIN();
