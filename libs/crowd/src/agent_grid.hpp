#pragma once
// Agents bucketed into square cells (a counting sort: O(N), the same buckets
// whatever the thread count), for the questions "who is within R of me"
// that the speed-density cap and keeping right ask of every agent.

#include "throng/crowd/agent_state.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace throng::crowd {

class AgentGrid {
 public:
  // Cells of side `cell` over the agents' bounding box.
  AgentGrid(const AgentState& agents, double cell) : cell_(cell) {
    const std::size_t n = agents.size();
    min_x_ = max_x_ = n ? agents.px[0] : 0;
    min_y_ = max_y_ = n ? agents.py[0] : 0;
    for (std::size_t i = 1; i < n; ++i) {
      min_x_ = std::min(min_x_, agents.px[i]), max_x_ = std::max(max_x_, agents.px[i]);
      min_y_ = std::min(min_y_, agents.py[i]), max_y_ = std::max(max_y_, agents.py[i]);
    }
    columns_ = static_cast<std::size_t>((max_x_ - min_x_) / cell_) + 1;
    rows_ = static_cast<std::size_t>((max_y_ - min_y_) / cell_) + 1;
    start_.assign(columns_ * rows_ + 1, 0);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) ++start_[cell_of(agents.px[i], agents.py[i]) + 1];
    for (std::size_t c = 0; c < columns_ * rows_; ++c) start_[c + 1] += start_[c];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of(agents.px[i], agents.py[i])]++] = static_cast<std::uint32_t>(i);
  }

  // Calls visit(j) for every agent in the 3 × 3 cells around (x, y): all
  // those within one cell side, and some farther.
  template <class Visit>
  void for_each_near(double x, double y, const Visit& visit) const {
    const auto cx = static_cast<std::ptrdiff_t>((x - min_x_) / cell_);
    const auto cy = static_cast<std::ptrdiff_t>((y - min_y_) / cell_);
    const auto last_row = static_cast<std::ptrdiff_t>(rows_) - 1, last_column = static_cast<std::ptrdiff_t>(columns_) - 1;
    for (std::ptrdiff_t gy = std::max<std::ptrdiff_t>(cy - 1, 0); gy <= std::min(cy + 1, last_row); ++gy)
      for (std::ptrdiff_t gx = std::max<std::ptrdiff_t>(cx - 1, 0); gx <= std::min(cx + 1, last_column); ++gx) {
        const std::size_t c = static_cast<std::size_t>(gy) * columns_ + static_cast<std::size_t>(gx);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) visit(order_[k]);
      }
  }

 private:
  std::size_t cell_of(double x, double y) const {
    return static_cast<std::size_t>((y - min_y_) / cell_) * columns_ + static_cast<std::size_t>((x - min_x_) / cell_);
  }

  double cell_;
  double min_x_ = 0, min_y_ = 0, max_x_ = 0, max_y_ = 0;
  std::size_t columns_ = 1, rows_ = 1;
  std::vector<std::uint32_t> start_, order_;
};

}  // namespace throng::crowd
