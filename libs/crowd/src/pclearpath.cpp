// P-ClearPath's batch driver (Guy et al. 2009, §4): agents grouped by
// piece count into tasks of a few dozen, run by TBB with dynamic
// partitioning. In a task every agent runs clearpath_velocity's own state
// machine (AgentSolver); its closest_allowed problems are answered in
// rounds, batched by piece count: test the targets, pack the problems where
// they are forbidden four to a register (gather the pieces into lanes), run
// the line search, scatter the answers. The kernel is the scalar search lane
// for lane and every decision is AgentSolver's, so each agent gets exactly
// solve_local's velocity.

#include "pclearpath.hpp"

#include "agent_problem.hpp"

#include "clearpath_detail.hpp"
#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/clearpath.hpp"
#include "throng/crowd/walls.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace throng::crowd::clearpath {
namespace {

constexpr std::size_t kTaskAgents = 32;  // §4: tasks of a few dozen agents
constexpr int kSkipped = -1;             // a non-finite agent: velocity zero, invisible to the others

// --- The gather of solve_velocities (avoidance.cpp), agent by agent. ---

struct Crowd {
  const AgentState& agents;
  const NeighbourLists& lists;
  const WallIndex* walls;
  const AvoidanceParams& params;
  std::vector<char> finite;  // detail::finite_agent, per slot
};

using detail::ProblemScratch;

LocalProblem problem_of(const Crowd& crowd, std::size_t i, ProblemScratch& scratch) {
  return detail::gather_problem(crowd.agents, crowd.finite, crowd.lists, crowd.walls, crowd.params, i, scratch);
}

// The pieces of agent i's first attempt: its finite neighbours and walls
// (for the grouping only: each round batches by the actual count).
int piece_count(const Crowd& crowd, std::size_t i, std::vector<std::uint32_t>& wall_ids) {
  if (!crowd.finite[i]) return kSkipped;
  int count = 0;
  if (i < crowd.lists.agent_count())
    for (std::uint32_t j : crowd.lists.of(i))
      if (j < crowd.agents.size() && crowd.finite[j]) ++count;
  if (crowd.walls && !crowd.walls->empty()) {
    detail::near_walls(crowd.agents, *crowd.walls, crowd.params, i, wall_ids);
    for (std::uint32_t w : wall_ids) {
      const Segment2& s = crowd.walls->walls()[w];
      if (s.a.allFinite() && s.b.allFinite()) ++count;
    }
  }
  return count;
}

// --- Grouping (§4: agents with the same number of neighbours share lanes). ---

struct Task {
  std::size_t begin, end;  // into the grouped order
};

// Agents stably sorted by piece count (a counting sort), cut into tasks
// of at most kTaskAgents agents of one count.
void group_by_pieces(const std::vector<int>& counts, std::vector<std::uint32_t>& order, std::vector<Task>& tasks) {
  const int most = counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
  std::vector<std::size_t> start(static_cast<std::size_t>(std::max(most, 0)) + 2, 0);
  for (int c : counts)
    if (c != kSkipped) ++start[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  order.assign(start.back(), 0);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] != kSkipped) order[next[static_cast<std::size_t>(counts[i])]++] = static_cast<std::uint32_t>(i);
  tasks.clear();
  for (std::size_t c = 0; c + 1 < start.size(); ++c)
    for (std::size_t b = start[c]; b < start[c + 1]; b += kTaskAgents)
      tasks.push_back({b, std::min(b + kTaskAgents, start[c + 1])});
}

// --- The lanes (§4: gather, pack, scatter). ---

// Structure-of-arrays storage behind a LaneBatch, and the pack lists.
struct LaneData {
  std::vector<double> planes, lane_planes;
  std::vector<int> plane_count;
  std::vector<std::size_t> to_search;  // problem indices
  LaneBatch batch;
};

using Lanes = std::array<std::size_t, kSimdLanes>;  // lane → problem index

// Lanes for the problems picked[first, first + 4), the last one repeated
// when fewer remain (its duplicate answers are ignored).
Lanes lanes_from(const std::vector<std::size_t>& picked, std::size_t first) {
  Lanes lanes{};
  for (std::size_t l = 0; l < kSimdLanes; ++l) lanes[l] = picked[std::min(first + l, picked.size() - 1)];
  return lanes;
}

// The lanes' pieces, a piece's unused planes padded with its plane 0.
void gather_pieces(std::span<const LaneProblem> problems, const Lanes& lanes, LaneData& data) {
  const std::size_t n = problems[lanes[0]].pieces.size();
  data.planes.resize(n * 3 * 4 * kSimdLanes);
  data.lane_planes.resize(n * kSimdLanes);
  data.plane_count.assign(n, 1);
  for (std::size_t l = 0; l < kSimdLanes; ++l) {
    const std::span<const Piece> pieces = problems[lanes[l]].pieces;
    for (std::size_t j = 0; j < n; ++j) {
      const Piece& piece = pieces[j];
      data.plane_count[j] = std::max(data.plane_count[j], piece.count);
      data.lane_planes[j * kSimdLanes + l] = piece.count;
      for (int k = 0; k < 3; ++k) {
        const HalfPlane& h = piece.planes[static_cast<std::size_t>(k < piece.count ? k : 0)];
        double* p = data.planes.data() + (3 * j + static_cast<std::size_t>(k)) * 4 * kSimdLanes + l;
        p[0 * kSimdLanes] = h.point.x();
        p[1 * kSimdLanes] = h.point.y();
        p[2 * kSimdLanes] = h.normal.x();
        p[3 * kSimdLanes] = h.normal.y();
      }
    }
  }
  data.batch.pieces = static_cast<int>(n);
  data.batch.planes = data.planes.data();
  data.batch.plane_count = data.plane_count.data();
  data.batch.lane_planes = data.lane_planes.data();
}

// Each lane's target and limits.
void gather_limits(std::span<const LaneProblem> problems, const Lanes& lanes, LaneBatch& batch) {
  for (std::size_t l = 0; l < kSimdLanes; ++l) {
    const LaneProblem& problem = problems[lanes[l]];
    batch.target_x[l] = problem.target.x();
    batch.target_y[l] = problem.target.y();
    batch.max_speed[l] = problem.limits.max_speed;
    batch.current_x[l] = problem.limits.current.x();
    batch.current_y[l] = problem.limits.current.y();
    batch.max_change[l] = problem.limits.max_change;
    batch.limit_change[l] = problem.limits.limit_change;
  }
}

// The pack (§4): each problem's reachable velocity nearest its target,
// and the problems where it is forbidden listed for the search lanes. The
// test runs problem by problem: with its early exits it costs less than
// the gather that four lanes would need.
void test_starts(std::span<const LaneProblem> problems, std::span<std::optional<Vec2>> out, LaneData& data) {
  data.to_search.clear();
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Vec2 start = clamp_to_limits(problems[i].target, problems[i].limits);
    out[i] = start;
    if (forbidden(problems[i].pieces, start)) data.to_search.push_back(i);
  }
}

void search(std::span<const LaneProblem> problems, std::span<std::optional<Vec2>> out, LaneData& data) {
  const std::vector<std::size_t>& picked = data.to_search;
  for (std::size_t first = 0; first < picked.size(); first += kSimdLanes) {
    const Lanes lanes = lanes_from(picked, first);
    gather_pieces(problems, lanes, data);
    gather_limits(problems, lanes, data.batch);
    double x[kSimdLanes], y[kSimdLanes];
    bool found[kSimdLanes];
    simd_search(data.batch, x, y, found);
    for (std::size_t l = 0; l < kSimdLanes && first + l < picked.size(); ++l)
      out[lanes[l]] = found[l] ? std::optional<Vec2>(Vec2(x[l], y[l])) : std::nullopt;
  }
}

// --- One task: every agent's AgentSolver, answered in rounds. ---

struct Workspace {
  ProblemScratch problem;
  std::vector<AgentSolver> solvers;  // [task agent]; kept between tasks for their buffers
  std::vector<std::size_t> pending;  // solvers with a problem to answer
  std::vector<LaneProblem> problems;
  std::vector<std::optional<Vec2>> answers;
};

// Problems the lanes can take: a piece count shared by the batch, each
// piece with 1 to 3 planes (always, for pieces of agents and walls).
bool fits_lanes(std::span<const Piece> pieces) {
  return pieces.size() <= static_cast<std::size_t>(kMaxSimdPieces) &&
         std::all_of(pieces.begin(), pieces.end(), [](const Piece& p) { return p.count >= 1 && p.count <= 3; });
}

// Answers the pending solvers' problems [first, last) (same piece count).
void answer_group(Workspace& ws, std::size_t first, std::size_t last) {
  ws.problems.clear();
  for (std::size_t p = first; p < last; ++p) {
    const AgentSolver& solver = ws.solvers[ws.pending[p]];
    ws.problems.push_back({solver.pieces(), solver.limits(), solver.query()});
  }
  ws.answers.resize(ws.problems.size());
  if (std::all_of(ws.problems.begin(), ws.problems.end(), [](const LaneProblem& p) { return fits_lanes(p.pieces); })) {
    closest_allowed_batch(ws.problems, ws.answers);
  } else {
    for (std::size_t i = 0; i < ws.problems.size(); ++i)
      ws.answers[i] = closest_allowed(ws.problems[i].pieces, ws.problems[i].limits, ws.problems[i].target);
  }
  for (std::size_t p = first; p < last; ++p) ws.solvers[ws.pending[p]].answer(ws.answers[p - first]);
}

// One round: every unfinished agent's next problem (the first attempt,
// a relaxation, a sidestep), batched by piece count.
bool answer_round(Workspace& ws, std::size_t agents) {
  ws.pending.clear();
  for (std::size_t s = 0; s < agents; ++s)
    if (!ws.solvers[s].done()) ws.pending.push_back(s);
  if (ws.pending.empty()) return false;
  const auto count = [&](std::size_t s) { return ws.solvers[s].pieces().size(); };
  const auto fewer = [&](std::size_t x, std::size_t y) { return count(x) < count(y); };
  if (!std::is_sorted(ws.pending.begin(), ws.pending.end(), fewer))  // usually sorted: one count per task
    std::stable_sort(ws.pending.begin(), ws.pending.end(), fewer);
  for (std::size_t first = 0; first < ws.pending.size();) {
    std::size_t last = first + 1;
    while (last < ws.pending.size() && count(ws.pending[last]) == count(ws.pending[first])) ++last;
    answer_group(ws, first, last);
    first = last;
  }
  return true;
}

Workspace& workspace(std::size_t agents) {
  thread_local Workspace ws;
  if (ws.solvers.size() < agents) ws.solvers.resize(agents);
  return ws;
}

void solve_task(const Crowd& crowd, bool consistent_side, const std::vector<std::uint32_t>& order, const Task& task,
                std::vector<Vec2>& new_velocity, std::vector<LocalResult>* results) {
  const std::size_t agents = task.end - task.begin;
  Workspace& ws = workspace(agents);
  for (std::size_t s = 0; s < agents; ++s)
    ws.solvers[s].start(problem_of(crowd, order[task.begin + s], ws.problem), crowd.params, consistent_side);
  while (answer_round(ws, agents)) {
  }
  for (std::size_t s = 0; s < agents; ++s) {
    LocalResult result = ws.solvers[s].result();
    if (!result.velocity.allFinite()) result = {Vec2::Zero(), false, result.halvings, result.dropped};
    const std::size_t agent = order[task.begin + s];
    new_velocity[agent] = result.velocity;
    if (results) (*results)[agent] = result;
  }
}

}  // namespace

bool simd_available() { return __builtin_cpu_supports("avx2"); }

void clearpath_batch(std::span<const LocalProblem> problems, const AvoidanceParams& params, bool consistent_side,
                     std::span<LocalResult> out) {
  Workspace& ws = workspace(problems.size());
  for (std::size_t s = 0; s < problems.size(); ++s) ws.solvers[s].start(problems[s], params, consistent_side);
  while (answer_round(ws, problems.size())) {
  }
  for (std::size_t s = 0; s < problems.size(); ++s) out[s] = ws.solvers[s].result();
}

void closest_allowed_batch(std::span<const LaneProblem> problems, std::span<std::optional<Vec2>> out) {
  thread_local LaneData data;
  test_starts(problems, out, data);
  search(problems, out, data);
}

void solve_batched(bool consistent_side, const AgentState& agents, const NeighbourLists& neighbours,
                   const WallIndex* walls, const AvoidanceParams& params, std::vector<Vec2>& new_velocity,
                   std::vector<LocalResult>* results) {
  const std::size_t n = agents.size();
  Crowd crowd{agents, neighbours, walls, params, std::vector<char>(n)};
  new_velocity.assign(n, Vec2::Zero());
  std::vector<int> counts(n);
  const auto each_agent = [n](const auto& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& range) {
      std::vector<std::uint32_t> wall_ids;
      for (std::size_t i = range.begin(); i != range.end(); ++i) body(i, wall_ids);
    });
  };
  each_agent([&](std::size_t i, std::vector<std::uint32_t>&) { crowd.finite[i] = detail::finite_agent(agents, i); });
  each_agent([&](std::size_t i, std::vector<std::uint32_t>& wall_ids) { counts[i] = piece_count(crowd, i, wall_ids); });
  std::vector<std::uint32_t> order;
  std::vector<Task> tasks;
  group_by_pieces(counts, order, tasks);
  // One task per chunk, stolen by idle threads: dynamic partitioning
  // (§4; the paper measured it > 2× static partitioning at 16 threads).
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, tasks.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t t = range.begin(); t != range.end(); ++t)
          solve_task(crowd, consistent_side, order, tasks[t], new_velocity, results);
      },
      tbb::simple_partitioner());
}

}  // namespace throng::crowd::clearpath
