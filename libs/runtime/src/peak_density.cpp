#include "throng/runtime/peak_density.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace throng::runtime {

namespace {

// floor() of a grid coordinate, clamped far outside any grid: truncation
// of a shifted value, as the baseline x86-64 target calls a library floor.
int floor_index(double v) {
  constexpr double kShift = 1 << 24;
  return static_cast<int>(std::clamp(v, -1e7, 1e7) + kShift) - static_cast<int>(kShift);
}

int ceil_index(double v) { return -floor_index(-v); }

}  // namespace

PeakDensityGrid::PeakDensityGrid(const Aabb2& box_in, double cell_m, std::size_t max_cells) : cell_(cell_m) {
  Aabb2 box = box_in;
  if (box.empty()) box.add(Vec2::Zero());
  const auto cells_along = [&](double extent) { return std::max(1, static_cast<int>(std::ceil(extent / cell_ - 1e-9))); };
  while (true) {
    columns_ = cells_along(box.size().x()), rows_ = cells_along(box.size().y());
    if (static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_) <= max_cells) break;
    cell_ *= 2;
  }
  origin_ = box.min;
  const std::size_t cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
  peak_.assign(cells, 0);
  now_.assign(cells, 0);
}

Aabb2 PeakDensityGrid::box() const {
  Aabb2 b;
  b.add(origin_);
  b.add(origin_ + Vec2(columns_ * cell_, rows_ * cell_));
  return b;
}

void PeakDensityGrid::count(double px, double py) {
  // In cell units, with cell centres at whole numbers.
  const double inv = 1 / cell_;
  const double x = (px - origin_.x()) * inv - 0.5, y = (py - origin_.y()) * inv - 0.5;
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const double reach = kCountRadiusM * inv, reach2 = reach * reach;
  const auto columns = static_cast<std::size_t>(columns_);
  const int r0 = std::max(0, ceil_index(y - reach)), r1 = std::min(rows_ - 1, floor_index(y + reach));
  for (int r = r0; r <= r1; ++r) {
    const double dy = r - y;
    // The columns whose centre is within the disc's chord on this row.
    const double chord = std::sqrt(std::max(0.0, reach2 - dy * dy));
    const int c0 = std::max(0, ceil_index(x - chord)), c1 = std::min(columns_ - 1, floor_index(x + chord));
    std::uint32_t* row = now_.data() + static_cast<std::size_t>(r) * columns;
    for (int c = c0; c <= c1; ++c)
      if (row[c]++ == 0) touched_.push_back(static_cast<std::size_t>(r) * columns + static_cast<std::size_t>(c));
  }
}

void PeakDensityGrid::end_frame() {
  for (const std::size_t k : touched_) {
    peak_[k] = std::max(peak_[k], now_[k]);
    now_[k] = 0;
  }
  touched_.clear();
}

double PeakDensityGrid::density_of(std::uint32_t count) {
  return count / (std::numbers::pi * kCountRadiusM * kCountRadiusM);
}

double PeakDensityGrid::peak_per_m2() const {
  return peak_.empty() ? 0.0 : density_of(*std::max_element(peak_.begin(), peak_.end()));
}

double PeakDensityGrid::area_above_m2(double density) const {
  std::size_t above = 0;
  for (const std::uint32_t p : peak_) above += density_of(p) > density ? 1 : 0;
  return static_cast<double>(above) * cell_ * cell_;
}

}  // namespace throng::runtime
