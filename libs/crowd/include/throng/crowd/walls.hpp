#pragma once
// Static wall segments and a uniform grid over them, so each agent sees only
// the walls near it.

#include "throng/core/geometry.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace throng::crowd {

class AgentState;

// The walls worth looking at per agent, shared by groups of agents (the
// runtime groups them by navmesh cell: the walls of the cell and of the
// cells next to it). Indices into a WallIndex's walls().
struct WallCandidates {
  static constexpr std::uint32_t kNoGroup = 0xffffffffu;
  std::span<const std::uint32_t> group_of_agent;  // per slot
  std::span<const std::uint32_t> group_begin;     // groups + 1 offsets into walls
  std::span<const std::uint32_t> walls;
  bool same_group(std::size_t a, std::size_t b) const {
    return a < group_of_agent.size() && b < group_of_agent.size() && group_of_agent[a] == group_of_agent[b];
  }
  std::span<const std::uint32_t> of_agent(std::size_t slot) const {
    if (slot >= group_of_agent.size() || group_of_agent[slot] == kNoGroup) return {};
    const std::uint32_t g = group_of_agent[slot];
    return walls.subspan(group_begin[g], group_begin[g + 1] - group_begin[g]);
  }
};

class WallIndex {
 public:
  WallIndex() = default;
  explicit WallIndex(std::vector<Segment2> walls, double cell_size = 4.0);

  std::span<const Segment2> walls() const { return walls_; }
  bool empty() const { return walls_.empty(); }

  // Appends to `out` the walls within `distance` of `p` (each once, in index order).
  void near(const Vec2& p, double distance, std::vector<std::uint32_t>& out) const;
  // True when the open segment a-b crosses or touches a wall.
  bool blocks(const Vec2& a, const Vec2& b) const;
  // The same, among the listed walls only.
  bool blocks_among(const Vec2& a, const Vec2& b, std::span<const std::uint32_t> ids) const;

 private:
  std::vector<Segment2> walls_;
  Aabb2 bounds_;
  double cell_ = 4.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_walls_;
};

}  // namespace throng::crowd
