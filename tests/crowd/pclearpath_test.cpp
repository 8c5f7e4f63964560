// P-ClearPath: the AVX2 kernel and the batch driver give the scalar
// ClearPath's velocities bit for bit, whatever the lanes, the grouping or
// the thread count.
#include "clearpath_detail.hpp"
#include "pclearpath.hpp"
#include "throng/core/rng.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/clearpath.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace throng::crowd {
namespace {

using clearpath::LaneProblem;
using clearpath::Piece;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

#define REQUIRE_AVX2() \
  if (!clearpath::simd_available()) GTEST_SKIP() << "no AVX2 on this CPU"

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

::testing::AssertionResult same_answer(const std::optional<Vec2>& simd, const std::optional<Vec2>& scalar) {
  if (simd.has_value() != scalar.has_value())
    return ::testing::AssertionFailure() << "found by " << (simd ? "SIMD" : "scalar") << " only";
  if (simd && !(same_bits(simd->x(), scalar->x()) && same_bits(simd->y(), scalar->y())))
    return ::testing::AssertionFailure() << "SIMD (" << simd->x() << ", " << simd->y() << ") vs scalar ("
                                         << scalar->x() << ", " << scalar->y() << "), off by "
                                         << (*simd - *scalar).norm() << " m/s";
  return ::testing::AssertionSuccess();
}

// --- Random neighbourhoods -------------------------------------------------

struct Neighbourhood {
  SelfAgent self;
  std::vector<Disc> others;  // nearest first
  std::vector<Segment2> walls;
};

// A crowded neighbourhood (neighbours 1–3.5 m away, some overlapping, the
// preferred velocity usually forbidden) with `agents` neighbours and `walls` walls.
Neighbourhood crowded(Rng& rng, int agents, int walls) {
  Neighbourhood n;
  const double heading = rng.uniform(0, 2 * std::numbers::pi);
  n.self = {{0, 0},
            {rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2)},
            Vec2(std::cos(heading), std::sin(heading)) * rng.uniform(0.5, 2.0),
            rng.uniform(0.3, 0.5),
            rng.uniform(1.5, 2.0),
            rng.below(3) == 0 ? rng.uniform(0.5, 3.0) : 50.0};
  for (int k = 0; k < agents; ++k) {
    const double a = rng.uniform(0, 2 * std::numbers::pi), d = rng.uniform(0.7, 3.5);
    n.others.push_back({{d * std::cos(a), d * std::sin(a)}, {rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)},
                        rng.uniform(0.3, 0.5)});
  }
  std::sort(n.others.begin(), n.others.end(),
            [](const Disc& a, const Disc& b) { return a.position.norm() < b.position.norm(); });
  for (int k = 0; k < walls; ++k) {
    const Vec2 c(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5));
    const Vec2 e(rng.uniform(-2, 2), rng.uniform(-2, 2));
    n.walls.push_back({c - e, c + e});
  }
  return n;
}

// A problem of clearpath_velocity's: the first attempt, or (answering
// "nothing allowed" a few times) one of its relaxations.
struct Problem {
  std::vector<Piece> pieces;
  clearpath::VelocityLimits limits;
  Vec2 target;
};

Problem problem_of(const Neighbourhood& n, bool consistent_side, Rng& rng) {
  clearpath::AgentSolver solver;
  EXPECT_TRUE(solver.start({n.self, n.others, n.walls}, {}, consistent_side));
  for (auto relax = rng.below(8); relax > 4 && !solver.done(); --relax) solver.answer(std::nullopt);
  if (solver.done()) return {};
  return {std::vector<Piece>(solver.pieces().begin(), solver.pieces().end()), solver.limits(), solver.query()};
}

struct Tally {
  int problems = 0, searched = 0, found = 0;
};

// closest_allowed_batch (on the problems with the same piece count
// together, as the driver batches them) against closest_allowed.
void expect_batch_matches_scalar(const std::vector<Problem>& problems, Tally& tally, const char* what) {
  std::vector<std::optional<Vec2>> simd(problems.size());
  for (std::size_t count = 0; count <= 24; ++count) {
    std::vector<LaneProblem> lanes;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < problems.size(); ++i)
      if (problems[i].pieces.size() == count) {
        lanes.push_back({problems[i].pieces, problems[i].limits, problems[i].target});
        index.push_back(i);
      }
    std::vector<std::optional<Vec2>> answers(lanes.size());
    clearpath::closest_allowed_batch(lanes, answers);
    for (std::size_t k = 0; k < index.size(); ++k) simd[index[k]] = answers[k];
  }
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Problem& p = problems[i];
    const auto scalar = clearpath::closest_allowed(p.pieces, p.limits, p.target);
    EXPECT_TRUE(same_answer(simd[i], scalar)) << what << ", problem " << i << " of " << problems.size() << ", "
                                              << p.pieces.size() << " pieces";
    ++tally.problems;
    const Vec2 start = clearpath::clamp_to_limits(p.target, p.limits);
    if (!scalar || *scalar != start) ++tally.searched;
    if (scalar) ++tally.found;
  }
}

TEST(PClearPathKernel, MatchesTheScalarSearchForEveryNeighbourCount) {
  REQUIRE_AVX2();
  Rng rng(2009, 4);
  Tally tally;
  for (int count = 0; count <= 20; ++count)
    for (bool cp1 : {true, false})
      for (int round = 0; round < 8; ++round) {
        // 4k + r problems, so partly filled lanes are exercised too.
        const int size = 4 * static_cast<int>(rng.below(4)) + static_cast<int>(rng.below(4)) + 1;
        std::vector<Problem> problems;
        for (int k = 0; k < size; ++k) {
          const int walls = count == 0 ? 0 : static_cast<int>(rng.below(static_cast<std::uint64_t>(std::min(count, 3)) + 1));
          problems.push_back(problem_of(crowded(rng, count - walls, walls), cp1, rng));
        }
        expect_batch_matches_scalar(problems, tally, cp1 ? "cp1" : "cp2");
      }
  EXPECT_GT(tally.problems, 2500);
  EXPECT_GT(tally.searched, tally.problems / 2);             // the search ran
  EXPECT_GT(tally.searched - (tally.problems - tally.found), 1000);  // and found something
  EXPECT_GT(tally.problems - tally.found, 50);                // and sometimes nothing
}

// Degenerate neighbours, each problem padded to a common piece count.
TEST(PClearPathKernel, MatchesTheScalarSearchOnDegenerateNeighbours) {
  REQUIRE_AVX2();
  Rng rng(77, 0);
  const SelfAgent self{{0, 0}, {1, 0}, {1.5, 0.1}, 0.5, 2.0, 50.0};
  const double R = 1.0 + AvoidanceParams{}.clearpath_margin;
  const std::vector<std::vector<Disc>> cases{
      {{{2, 0.1}, {0, 0}, 0.5}, {{2, 0.1}, {0, 0}, 0.5}, {{2, 0.1}, {0, 0}, 0.5}},        // duplicates
      {{{R, 0}, {0, 0}, 0.5}, {{0, R}, {0, 0}, 0.5}, {{-R, 0}, {0, 0}, 0.5}},             // touching
      {{{R + 1e-15, 0}, {0, 0}, 0.5}, {{R - 1e-15, 0}, {0, 0}, 0.5}, {{0, -R}, {0, 0}, 0.5}},
      {{{0, 0}, {0, 0}, 0.5}, {{0, 0}, {1, 0}, 0.5}, {{1.5, 0}, {-1, 0}, 0.5}},           // coincident with self
      {{{1.5, 0.5}, {0, 0}, 0.5}, {{1.5, 0.5}, {0, 0}, 0.5}, {{1.5, 0.5}, {1, 0}, 0.5}},  // coincident others
      {{{1.2, 0}, {-1, 0}, 0.5}, {{-1.2, 0}, {1, 0}, 0.5}, {{0, 1.2}, {0, -1}, 0.5}},     // boxed in
      {{{kNan, 0}, {0, 0}, 0.5}, {{2, 0}, {kNan, 0}, 0.5}, {{2, 0}, {0, 0}, kNan}},       // NaN (unfiltered)
      {{{1e300, 0}, {0, 0}, 0.5}, {{3, 0}, {1e300, 0}, 0.5}, {{2, 0}, {0, 0}, 1e300}},    // overflow
  };
  Tally tally;
  for (bool cp1 : {true, false}) {
    clearpath::PieceOptions options;
    options.consistent_side = cp1;
    options.margin = AvoidanceParams{}.clearpath_margin;
    std::vector<Problem> problems;
    for (const auto& discs : cases)
      for (int variant = 0; variant < 5; ++variant) {
        Problem p;
        for (const Disc& d : discs) p.pieces.push_back(clearpath::agent_piece(self, d, options));
        p.limits = {2.0, self.velocity, variant < 3 ? 5.0 : 0.3, variant != 4};
        p.target = variant == 0 ? self.preferred_velocity : Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2));
        problems.push_back(std::move(p));
      }
    expect_batch_matches_scalar(problems, tally, cp1 ? "cp1" : "cp2");
  }
  EXPECT_GT(tally.searched, 20);
}

// --- Whole crowds ------------------------------------------------------------

struct Crowd {
  AgentState agents;
  WallIndex walls;
  NeighbourLists lists;
};

// A packed random crowd with walls and a few non-finite agents.
Crowd random_crowd(std::uint64_t seed, std::size_t size) {
  Rng rng(seed, 0);
  Crowd crowd;
  std::vector<Segment2> walls;
  for (int k = 0; k < 12; ++k) {
    const Vec2 c(rng.uniform(-12, 12), rng.uniform(-12, 12)), e(rng.uniform(-3, 3), rng.uniform(-3, 3));
    walls.push_back({c - e, c + e});
  }
  crowd.walls = WallIndex(walls);
  for (std::size_t i = 0; i < size; ++i) {
    AgentParams a;
    a.position = {rng.uniform(-15, 15), rng.uniform(-15, 15)};
    a.velocity = {rng.uniform(-1.3, 1.3), rng.uniform(-1.3, 1.3)};
    a.radius = rng.uniform(0.25, 0.5);
    a.max_acceleration = rng.below(2) == 0 ? 1.0 : 20.0;
    crowd.agents.add(a);
  }
  for (std::size_t i = 0; i < size; ++i) {
    const double angle = rng.uniform(0, 2 * std::numbers::pi);
    crowd.agents.pref_vx[i] = 1.3 * std::cos(angle);
    crowd.agents.pref_vy[i] = 1.3 * std::sin(angle);
  }
  crowd.agents.px[7] = kNan;
  crowd.agents.vy[19] = std::numeric_limits<double>::infinity();
  crowd.agents.pref_vx[23] = kNan;
  nearest_neighbours(crowd.agents, {20, 6.0}, crowd.lists);
  filter_neighbours(crowd.agents, crowd.walls, {20, 6.0}, crowd.lists);
  return crowd;
}

void expect_same_vectors(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(same_bits(a[i].x(), b[i].x()) && same_bits(a[i].y(), b[i].y())) && differing++ < 5)
      ADD_FAILURE() << what << ": agent " << i << " (" << a[i].transpose() << ") vs (" << b[i].transpose() << ")";
  EXPECT_EQ(differing, 0) << what;
}

TEST(PClearPathCrowd, BatchedVelocitiesAreSolveLocalsBitForBit) {
  REQUIRE_AVX2();
  for (LocalModel model : {LocalModel::clearpath1, LocalModel::clearpath2})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Crowd crowd = random_crowd(seed, 400);
      AvoidanceParams params;
      std::vector<Vec2> simd, scalar;
      AvoidanceStats simd_stats, scalar_stats;
      solve_velocities(model, crowd.agents, crowd.lists, &crowd.walls, params, simd, &simd_stats);
      params.simd = false;
      solve_velocities(model, crowd.agents, crowd.lists, &crowd.walls, params, scalar, &scalar_stats);
      expect_same_vectors(simd, scalar, model == LocalModel::clearpath1 ? "cp1" : "cp2");
      EXPECT_EQ(simd_stats.solved, scalar_stats.solved);
      EXPECT_EQ(simd_stats.infeasible, scalar_stats.infeasible);
      EXPECT_EQ(simd_stats.halvings, scalar_stats.halvings);
      EXPECT_EQ(simd_stats.dropped, scalar_stats.dropped);
      EXPECT_GT(scalar_stats.solved, 150u);  // the search ran for many agents
      if (model == LocalModel::clearpath1) {
        EXPECT_GT(scalar_stats.halvings, 0u);  // and so did the rare paths
      }
      // Skipped agents stand still.
      EXPECT_EQ(simd[7], Vec2::Zero());
      EXPECT_EQ(simd[19], Vec2::Zero());
    }
}

TEST(PClearPathCrowd, BatchedVelocitiesDoNotDependOnTheThreadCount) {
  REQUIRE_AVX2();
  const Crowd crowd = random_crowd(5, 1000);
  std::vector<Vec2> one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    solve_velocities(LocalModel::clearpath1, crowd.agents, crowd.lists, &crowd.walls, {}, one);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    solve_velocities(LocalModel::clearpath1, crowd.agents, crowd.lists, &crowd.walls, {}, two);
  }
  expect_same_vectors(one, two, "1 vs 2 threads");
}

}  // namespace
}  // namespace throng::crowd
