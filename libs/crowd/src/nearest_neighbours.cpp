#include "throng/crowd/agent_state.hpp"
#include "throng/crowd/neighbours.hpp"
#include "throng/crowd/walls.hpp"

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace throng::crowd {
namespace {

// The finite agents' positions, as nanoflann's dataset adaptor wants them.
struct PointCloud {
  std::vector<std::array<double, 2>> points;
  std::vector<std::uint32_t> slots;  // agent slot of each point

  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 2,
                                                   std::uint32_t>;

struct Candidate {
  double distance2;
  std::uint32_t slot;
  bool operator<(const Candidate& o) const { return distance2 < o.distance2 || (distance2 == o.distance2 && slot < o.slot); }
};

// Turns per-agent candidate lists into the compressed rows.
void pack(const std::vector<std::vector<std::uint32_t>>& lists, NeighbourLists& out) {
  out.offsets.assign(lists.size() + 1, 0);
  for (std::size_t i = 0; i < lists.size(); ++i)
    out.offsets[i + 1] = out.offsets[i] + static_cast<std::uint32_t>(lists[i].size());
  out.slots.resize(out.offsets.back());
  for (std::size_t i = 0; i < lists.size(); ++i)
    std::copy(lists[i].begin(), lists[i].end(), out.slots.begin() + out.offsets[i]);
}

}  // namespace

void nearest_neighbours(const AgentState& agents, const NeighbourQuery& query, NeighbourLists& out) {
  const std::size_t n = agents.size();
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(agents.px[i]) && std::isfinite(agents.py[i])) {
      cloud.points.push_back({agents.px[i], agents.py[i]});
      cloud.slots.push_back(static_cast<std::uint32_t>(i));
    }
  std::vector<std::vector<std::uint32_t>> lists(n);
  if (cloud.points.size() > 1 && query.max_neighbours > 0) {
    KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    const double max_d2 = query.max_distance * query.max_distance;
    // One extra for the agent itself, and a margin so that ties at the k-th
    // distance are broken by slot rather than by the tree's visiting order.
    const std::size_t k = std::min(cloud.points.size(), query.max_neighbours + 3);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.points.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::vector<std::uint32_t> index(k);
                        std::vector<double> d2(k);
                        std::vector<Candidate> found;
                        for (std::size_t p = range.begin(); p != range.end(); ++p) {
                          const std::size_t count = tree.knnSearch(cloud.points[p].data(), k, index.data(), d2.data());
                          found.clear();
                          for (std::size_t j = 0; j < count; ++j)
                            if (index[j] != p && d2[j] <= max_d2) found.push_back({d2[j], cloud.slots[index[j]]});
                          std::sort(found.begin(), found.end());
                          if (found.size() > query.max_neighbours) found.resize(query.max_neighbours);
                          auto& list = lists[cloud.slots[p]];
                          for (const Candidate& c : found) list.push_back(c.slot);
                        }
                      });
  }
  pack(lists, out);
}

void filter_neighbours(const AgentState& agents, const WallIndex& walls, const NeighbourQuery& query,
                       NeighbourLists& lists, const WallCandidates* candidates) {
  const std::size_t n = lists.agent_count();
  std::vector<std::vector<std::uint32_t>> kept(n);
  const double max_d2 = query.max_distance * query.max_distance;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const Vec2 p{agents.px[i], agents.py[i]};
      for (std::uint32_t j : lists.of(i)) {
        if (kept[i].size() >= query.max_neighbours) break;
        const Vec2 q{agents.px[j], agents.py[j]};
        if ((q - p).squaredNorm() > max_d2) continue;
        // Agents of one group (one navmesh cell) share their walls: test them once.
        const bool blocked = candidates ? walls.blocks_among(p, q, candidates->of_agent(i)) ||
                                              (!candidates->same_group(i, j) &&
                                               walls.blocks_among(p, q, candidates->of_agent(j)))
                                        : walls.blocks(p, q);
        if (!blocked) kept[i].push_back(j);
      }
    }
  });
  pack(kept, lists);
}

}  // namespace throng::crowd
