#include "throng/crowd/walls.hpp"

#include "throng/core/predicates.hpp"

#include <algorithm>
#include <cmath>

namespace throng::crowd {
namespace {

}  // namespace

WallIndex::WallIndex(std::vector<Segment2> walls, double cell_size) : walls_(std::move(walls)), cell_(cell_size) {
  std::erase_if(walls_, [](const Segment2& s) { return !s.a.allFinite() || !s.b.allFinite(); });
  if (walls_.empty()) return;
  for (const Segment2& s : walls_) {
    bounds_.add(s.a);
    bounds_.add(s.b);
  }
  // Keep the grid to a few million cells whatever the extent.
  const Vec2 size = bounds_.size();
  cell_ = std::max({cell_, size.x() / 2048.0, size.y() / 2048.0, 1e-3});
  nx_ = static_cast<int>(size.x() / cell_) + 1;
  ny_ = static_cast<int>(size.y() / cell_) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::vector<std::uint32_t>> lists(cells);
  for (std::uint32_t w = 0; w < walls_.size(); ++w) {
    Aabb2 box;
    box.add(walls_[w].a);
    box.add(walls_[w].b);
    const int x0 = static_cast<int>((box.min.x() - bounds_.min.x()) / cell_);
    const int x1 = std::min(nx_ - 1, static_cast<int>((box.max.x() - bounds_.min.x()) / cell_));
    const int y0 = static_cast<int>((box.min.y() - bounds_.min.y()) / cell_);
    const int y1 = std::min(ny_ - 1, static_cast<int>((box.max.y() - bounds_.min.y()) / cell_));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) lists[static_cast<std::size_t>(y) * nx_ + x].push_back(w);
  }
  cell_start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(lists[c].size());
  cell_walls_.reserve(cell_start_.back());
  for (const auto& list : lists) cell_walls_.insert(cell_walls_.end(), list.begin(), list.end());
}

void WallIndex::near(const Vec2& p, double distance, std::vector<std::uint32_t>& out) const {
  if (walls_.empty() || !p.allFinite() || !(distance >= 0)) return;
  const auto clamp_cell = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  const double fx0 = (p.x() - distance - bounds_.min.x()) / cell_, fx1 = (p.x() + distance - bounds_.min.x()) / cell_;
  const double fy0 = (p.y() - distance - bounds_.min.y()) / cell_, fy1 = (p.y() + distance - bounds_.min.y()) / cell_;
  if (fx1 < 0 || fy1 < 0 || fx0 >= nx_ || fy0 >= ny_) return;
  const std::size_t first = out.size();
  for (int y = clamp_cell(fy0, ny_); y <= clamp_cell(fy1, ny_); ++y)
    for (int x = clamp_cell(fx0, nx_); x <= clamp_cell(fx1, nx_); ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const std::uint32_t w = cell_walls_[k];
        if (walls_[w].distance(p) <= distance) out.push_back(w);
      }
    }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

bool WallIndex::blocks(const Vec2& a, const Vec2& b) const {
  if (walls_.empty()) return false;
  const Vec2 mid = (a + b) / 2;
  thread_local std::vector<std::uint32_t> candidates;
  candidates.clear();
  near(mid, (b - a).norm() / 2, candidates);
  const Segment2 s{a, b};
  return std::any_of(candidates.begin(), candidates.end(),
                     [&](std::uint32_t w) { return segments_intersect(s, walls_[w]); });
}

bool WallIndex::blocks_among(const Vec2& a, const Vec2& b, std::span<const std::uint32_t> ids) const {
  const Segment2 s{a, b};
  const double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
  const double y0 = std::min(a.y(), b.y()), y1 = std::max(a.y(), b.y());
  for (const std::uint32_t id : ids) {
    if (id >= walls_.size()) continue;
    const Segment2& w = walls_[id];
    // Boxes first: most walls of a cell are nowhere near a short sight line.
    if (std::max(w.a.x(), w.b.x()) < x0 || std::min(w.a.x(), w.b.x()) > x1 || std::max(w.a.y(), w.b.y()) < y0 ||
        std::min(w.a.y(), w.b.y()) > y1)
      continue;
    if (segments_intersect(s, w)) return true;
  }
  return false;
}

}  // namespace throng::crowd
