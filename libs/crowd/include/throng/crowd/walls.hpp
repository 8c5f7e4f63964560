#pragma once
// Static wall segments and a uniform grid over them, so each agent sees only
// the walls near it.

#include "throng/core/geometry.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace throng::crowd {

class AgentState;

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

 private:
  std::vector<Segment2> walls_;
  Aabb2 bounds_;
  double cell_ = 4.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_walls_;
};

}  // namespace throng::crowd
